"""The baseline of bench_hydrostatics.py: the package's former NumPy kernel of the
clipped-mesh integrals (vectorised, prefix sums over the triangles sorted by their
highest corner, as lol_core::hull), kept here only to measure the core against a plain,
efficient implementation. Not used by the package."""
import numpy as np


# Clipping table: for the 3-bit code of which corners are submerged (bit i: corner i has
# z <= 0) the submerged polygon as up to 4 ids among 6 candidates: corners 0, 1, 2 and the
# crossing points on edges (0,1) -> 3, (1,2) -> 4, (2,0) -> 5. Padding repeats the last id
# (a repeated point spans a zero-area triangle, which contributes exactly zero).
def _clip_table() -> np.ndarray:
    table = np.zeros((8, 4), np.int64)
    for code in range(8):
        inside = [(code >> i) & 1 for i in range(3)]
        ids = []
        for i in range(3):
            if inside[i]:
                ids.append(i)
            if inside[i] != inside[(i + 1) % 3]:
                ids.append(3 + i)
        ids = ids or [0]
        ids += [ids[-1]] * (4 - len(ids))
        table[code] = ids
    return table


_CLIP = _clip_table()

# names of the integrals returned by the kernel, in order
_FIELDS = ("volume", "vx", "vy", "vz", "waterplane_area", "wx", "wy", "wxx", "wyy", "wxy",
           "wetted_area")


def _tri_terms(a, b, c) -> np.ndarray:
    """Exact integrals of triangles with corners a, b, c (each (3, k): x, y, z rows),
    returned as (len(_FIELDS), k)."""
    ax, ay, az = a
    bx, by, bz = b
    cx, cy, cz = c
    ux, uy, uz = bx - ax, by - ay, bz - az
    vx, vy, vz = cx - ax, cy - ay, cz - az
    nx = 0.5 * (uy * vz - uz * vy)
    ny = 0.5 * (uz * vx - ux * vz)
    nz = 0.5 * (ux * vy - uy * vx)
    sx, sy, sz = ax + bx + cx, ay + by + cy, az + bz + cz
    xz = ax * az + bx * bz + cx * cz
    yz = ay * az + by * bz + cy * cz
    zz = az * az + bz * bz + cz * cz
    xx = ax * ax + bx * bx + cx * cx
    yy = ay * ay + by * by + cy * cy
    xy = ax * ay + bx * by + cx * cy
    out = np.empty((len(_FIELDS),) + np.shape(ax))
    out[0] = nz * sz / 3.0                  # volume: F = (0, 0, z)
    out[1] = nz * (xz + sx * sz) / 12.0     # int x dV: F = (0, 0, x z)
    out[2] = nz * (yz + sy * sz) / 12.0     # int y dV
    out[3] = nz * (zz + sz * sz) / 24.0     # int z dV: F = (0, 0, z^2 / 2)
    out[4] = -nz                            # waterplane area (lid closure, F = (0, 0, 1))
    out[5] = -nz * sx / 3.0                 # int_wp x dA
    out[6] = -nz * sy / 3.0                 # int_wp y dA
    out[7] = -nz * (xx + sx * sx) / 12.0    # int_wp x^2 dA
    out[8] = -nz * (yy + sy * sy) / 12.0    # int_wp y^2 dA
    out[9] = -nz * (xy + sx * sy) / 12.0    # int_wp x y dA
    out[10] = np.sqrt(nx * nx + ny * ny + nz * nz)  # wetted area
    return out


def _clipped_sums(corners: np.ndarray, owner: np.ndarray, n_owner: int) -> np.ndarray:
    """Integrals of the submerged parts of triangles that cross z = 0.

    ``corners`` (k, 3, 3) in the pose frame, ``owner`` (k,) index of the pose each belongs
    to; returns (len(_FIELDS), n_owner)."""
    z = corners[..., 2]
    inside = z <= 0.0
    code = inside[:, 0] + 2 * inside[:, 1] + 4 * inside[:, 2]
    nxt = corners[:, [1, 2, 0]]
    cross = inside != inside[:, [1, 2, 0]]
    # crossing edges have one end <= 0 and the other > 0, so the denominator is nonzero
    t = np.where(cross, z / np.where(cross, z - nxt[..., 2], 1.0), 0.0)
    cand = np.concatenate([corners, corners + t[..., None] * (nxt - corners)], axis=1)
    poly = np.take_along_axis(cand, _CLIP[code][..., None], axis=1)  # (k, 4, 3)
    p = np.ascontiguousarray(poly.transpose(1, 2, 0))  # (4 points, 3 coords, k)
    local = _tri_terms(p[0], p[1], p[2]) + _tri_terms(p[0], p[2], p[3])
    return np.stack([np.bincount(owner, weights=w, minlength=n_owner) for w in local])


def _full_coefficients(corners_t: np.ndarray):
    """Per-triangle integrals of whole triangles as polynomials in a vertical shift dz:
    value(dz) = c0 + dz c1 + dz^2 c2, each (len(_FIELDS), m). ``corners_t`` is
    (3 corners, 3 coords, m). Derived from _tri_terms with z -> z + dz: only the volume
    integrals depend on dz."""
    a, b, c = corners_t
    c0 = _tri_terms(a, b, c)
    nz = -c0[4]
    m = nz.shape[0]
    c1 = np.zeros((len(_FIELDS), m))  # only rows 0..3 are non-zero
    c1[0] = nz                                   # volume
    c1[1] = nz * (a[0] + b[0] + c[0]) / 3.0      # int x dV
    c1[2] = nz * (a[1] + b[1] + c[1]) / 3.0      # int y dV
    c1[3] = nz * (a[2] + b[2] + c[2]) / 3.0      # int z dV
    c2 = np.zeros((len(_FIELDS), m))  # only row 3 is non-zero
    c2[3] = nz / 2.0
    return c0, c1, c2


def integrate(points: np.ndarray, faces: np.ndarray, rotation: np.ndarray,
               translation: np.ndarray) -> np.ndarray:
    """Kernel. ``points`` (n, 3) hull vertices relative to the rotation centre,
    ``rotation`` (P, 3, 3), ``translation`` (P, 3). Returns (len(_FIELDS), P) integrals in
    the frame of the pose (z = 0 the water plane).

    Poses are grouped by rotation. For one rotation the whole triangles' integrals are
    polynomials of degree <= 2 in the vertical shift, so the fully submerged triangles of
    every height come from prefix sums over the triangles sorted by their highest corner;
    only the few triangles that cross the water plane are clipped. A horizontal shift is applied to
    the results afterwards (it moves first and second moments only).
    """
    n_pose = rotation.shape[0]
    out = np.zeros((len(_FIELDS), n_pose))
    flat = np.ascontiguousarray(rotation.reshape(n_pose, 9))
    group = np.unique(flat, axis=0, return_inverse=True)[1].reshape(-1)
    order = np.argsort(group, kind="stable")
    bounds = np.flatnonzero(np.diff(group[order])) + 1
    faces_t = np.ascontiguousarray(faces.T)  # (3 corners, m)
    for members in np.split(order, bounds):
        rot = rotation[members[0]]
        pts_t = np.einsum("ij,nj->in", rot, points)  # (3 coords, n); einsum: no BLAS threads
        zc = pts_t[2][faces_t]  # (3 corners, m)
        zmin, zmax = zc.min(0), zc.max(0)
        dz = translation[members, 2]
        res = np.zeros((len(_FIELDS), len(members)))
        used = np.flatnonzero(zmax + dz.min() <= 0.0)
        if len(used) and len(members) == 1:
            # one heave: the submerged whole triangles are exactly ``used``
            corners_t = pts_t[:, faces_t[:, used]].transpose(1, 0, 2)
            c0, c1, c2 = _full_coefficients(corners_t)
            res[:, 0] += c0.sum(1) + dz[0] * c1.sum(1) + dz[0] ** 2 * c2.sum(1)
        elif len(used):
            # prefix sums over the triangles sorted by their highest corner: the whole
            # triangles submerged at shift dz are the first searchsorted(-dz) of them
            used = used[np.argsort(zmax[used], kind="stable")]
            corners_t = pts_t[:, faces_t[:, used]].transpose(1, 0, 2)  # (3 corners, 3 coords, m_used)
            count = np.searchsorted(zmax[used], -dz, side="right")
            c0, c1, c2 = _full_coefficients(corners_t)
            for power, coef, rows in ((0, c0, slice(None)), (1, c1, slice(0, 4)), (2, c2, slice(3, 4))):
                part = coef[rows]
                cum = np.zeros((part.shape[0], len(used) + 1))
                np.cumsum(part, axis=1, out=cum[:, 1:])
                res[rows] += cum[:, count] * dz ** power
        # triangles cut by the water plane at shift dz: zmin + dz <= 0 < zmax + dz, i.e.
        # dz in (-zmax, -zmin]: an index range in the sorted shifts for every triangle
        by_dz = np.argsort(dz, kind="stable")
        dz_sorted = dz[by_dz]
        first = np.searchsorted(dz_sorted, -zmax, side="right")
        count = np.maximum(np.searchsorted(dz_sorted, -zmin, side="right") - first, 0)
        n_cut = int(count.sum())
        if n_cut:
            ti = np.repeat(np.arange(len(zmax)), count)
            start = np.cumsum(count) - count
            ki = by_dz[first[ti] + np.arange(n_cut) - np.repeat(start, count)]
            shifted = pts_t[:, faces_t[:, ti]].transpose(2, 1, 0)  # (k, 3 corners, 3 coords)
            shifted[..., 2] += dz[ki, None]
            res += _clipped_sums(shifted, ki, len(members))
        out[:, members] = res
    # horizontal shift (tx, ty) of every point: moments change, areas and volume do not
    tx, ty = translation[:, 0], translation[:, 1]
    if np.any(tx) or np.any(ty):
        v, vx, vy, vz, a, wx, wy, wxx, wyy, wxy, wet = out
        out = np.stack([v, vx + tx * v, vy + ty * v, vz, a, wx + tx * a, wy + ty * a,
                        wxx + 2 * tx * wx + tx * tx * a, wyy + 2 * ty * wy + ty * ty * a,
                        wxy + tx * wy + ty * wx + tx * ty * a, wet])
    return out

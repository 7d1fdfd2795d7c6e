"""Passivity of the radiation model: its enforcement (`enforce_passivity`: the one-DOF
policy of Section 2.5.4, eqs. 2.96-2.113, then the least change of the residues that
makes the coupled system passive, `_perturb_residues`) on the check grid, each
round's result proven by the exact test (:mod:`lossofload.radiation.certificate`) and
the bands it finds added to the grid, and `PassivityError` when it fails.
"""
from __future__ import annotations

import math
from dataclasses import replace

import numpy as np

from ..errors import InputError, PassivityError
from .certificate import PassivityCertificate, true_runs
from .model import ElementFit, RadiationModel


def _lorentz_pair(sigma: float, omega0: float, omega: np.ndarray) -> np.ndarray:
    """Re H of a pair with poles -sigma +- i omega0 and unit real residue."""
    return sigma / (sigma ** 2 + (omega - omega0) ** 2) + sigma / (sigma ** 2 + (omega + omega0) ** 2)


def _diagonal_corrections(fit: ElementFit, omega: np.ndarray, shift: float, margin: float,
                          band_max: float):
    """One-DOF enforcement of b_ii(w) - shift >= 0 (eqs. 2.96-2.113), 'subsequent' variant:
    high-frequency correction first, then low-frequency on the corrected curve.

    Low frequency (eqs. 2.97, 2.99-2.102): w_l the last zero of b below the peak,
    b_l = min b below w_l; a real pole a_l = -sqrt(3) w_l with residue
    c_l = -4 w_l b_l / sqrt(3) > 0, whose real part 4/3 |b_l| ... |b_l| at w_l is
    decreasing, so it covers the whole band [0, w_l].

    High frequency (eqs. 2.98, 2.108, 2.110-2.112): w_min, b_h the minimum of b above
    the peak, s = sum Re(a c). The pole pair is the text's a_h = -sqrt(s / -b_h) +-
    i w_min (with s <= 0, step 4 of the policy: sigma = -min Re a_k), unless a pair
    of another centre and width (searched on a small grid, |a| at most 3 x the BEM
    range or the fastest fitted pole) covers the violation at a smaller cost: the
    larger of the damping added inside the BEM band (up to `band_max`, relative to
    the peak of b) and the pair's contribution 2 c_r to K(0) (relative to K(0)).
    The residue is taken real here -- the text's complex residue (2.109) is not
    legible in our copy, and an imaginary part can make the correction negative
    somewhere -- so the correction's real part is a sum of two Lorentzians, positive
    everywhere: it can create no new violation. It is scaled to cover every negative
    value of b above the peak on the check grid, and so that the corrected s is
    negative (the asymptote -s / w^2 then positive).

    `shift` (a number or one value per grid frequency) is kept for the text's variant
    of step 6; `enforce_passivity` calls this with shift = 0.
    """
    b = fit.transfer(omega).real - shift
    s_total = fit.high_frequency_slope()
    peak = int(np.argmax(b))
    states: tuple[list[complex], list[float], list[bool], list[str]] = ([], [], [], [])

    def add(pole: complex, residue: float, is_pair: bool, origin: str) -> None:
        states[0].append(pole)
        states[1].append(residue)
        states[2].append(is_pair)
        states[3].append(origin)

    above = np.arange(omega.size) > peak
    neg_above = above & (b < margin)
    if np.any(neg_above) or s_total > 0:
        if np.any(neg_above):
            k_min = int(np.argmin(np.where(above, b, np.inf)))
        else:
            k_min = omega.size - 1
        omega_min, b_h = float(omega[k_min]), float(min(b[k_min], -margin))
        if s_total > 0:
            sigma_text = math.sqrt(s_total / -b_h)  # eq. (2.108)
        else:
            sigma_text = float(-np.min(fit.poles.real))  # step 4 of the policy
        pole_cap = max(3.0 * band_max, float(np.max(np.abs(fit.poles))))
        in_band = omega <= band_max
        b_band = max(float(np.max((b + shift)[in_band])) if np.any(in_band) else 0.0, margin)
        k0 = max(abs(float(fit.impulse_response(np.zeros(1))[0])), margin * band_max)  # K(0) ~ B w
        best: tuple[float, float, float, float, np.ndarray] | None = None
        # The text's pole first; then a small search over centre and width for the pair
        # that covers the violation with the least damping added inside the BEM band
        # (a narrow pair must be scaled up enormously to reach a wide violation band).
        centres = np.unique(np.concatenate([[omega_min], np.geomspace(max(omega[peak], omega[1]), pole_cap, 8)]))
        for omega0 in centres:
            for sigma in np.concatenate([[sigma_text], np.geomspace(1e-2 * omega0, pole_cap, 24)]):
                if not (0 < sigma and math.hypot(sigma, omega0) <= pole_cap * (1 + 1e-12)) and sigma != sigma_text:
                    continue
                phi = _lorentz_pair(sigma, omega0, omega)
                need = np.where(neg_above, (margin - b) / phi, 0.0)
                c_r = max(float(np.max(need)),
                          (s_total * (1.0 + 1e-3) + margin) / (2.0 * sigma) if s_total > 0 else 0.0)
                # relative damping added in the band, and the pair's share 2 c_r of K(0)
                added = float(np.max(c_r * phi[in_band])) if np.any(in_band) else c_r / sigma
                cost = max(added / b_band, 2.0 * c_r / k0)
                if best is None or cost < best[0]:
                    best = (cost, sigma, omega0, c_r, phi)
        assert best is not None  # the text's pole (sigma_text) is always a candidate
        _, sigma, omega0, c_r, phi = best
        if c_r > 0:
            add(-sigma + 1j * omega0, c_r, True, "high-frequency")
            b = b + c_r * phi
    below = np.arange(omega.size) < peak
    neg_below = below & (b < margin)
    if np.any(neg_below):
        k_l = int(np.nonzero(neg_below)[0][-1])
        omega_l = float(max(omega[k_l], np.min(omega[omega > 0])))  # w = 0 itself needs a pole off 0
        b_l = float(np.min(b[:k_l + 1]) - margin)
        p = math.sqrt(3.0) * omega_l
        c_l = -4.0 * omega_l * b_l / math.sqrt(3.0)
        psi = p / (omega ** 2 + p ** 2)
        cover = float(np.max(np.where(neg_below, (margin - b) / psi, 0.0)))
        add(-p + 0j, max(c_l, cover), False, "low-frequency")
    return states


def _coupled_bumps(deficit: np.ndarray, omega: np.ndarray):
    """Pole pairs with real residues whose (positive) real parts cover `deficit` >= 0, one
    per contiguous band where it is positive: centred at the band's largest deficit,
    half-width that of the band (at least 10 % of the centre frequency, and at least
    the first positive grid frequency), scaled to cover the band."""
    first = float(np.min(omega[omega > 0]))
    bumps = []
    for lo, hi in true_runs(deficit > 0):
        band = slice(lo, hi + 1)
        centre = lo + int(np.argmax(deficit[band]))
        omega0 = float(omega[centre])
        sigma = max(0.5 * float(omega[hi] - omega[lo]), 0.1 * omega0, first)
        phi = _lorentz_pair(sigma, omega0, omega)
        c_r = float(np.max(deficit[band] / phi[band]))
        bumps.append((-sigma + 1j * omega0, c_r, c_r * phi))
    return bumps


def _ldp(g: np.ndarray, h: np.ndarray) -> np.ndarray | None:
    """Least-distance programming: min |y| subject to g y >= h, by non-negative least
    squares (Lawson and Hanson, Solving Least Squares Problems, ch. 23). None if the
    constraints are inconsistent."""
    from scipy.optimize import nnls

    n = g.shape[1]
    e = np.vstack([g.T, h[None, :]])
    f = np.zeros(n + 1)
    f[-1] = 1.0
    u, _ = nnls(e, f, maxiter=50 * e.shape[1])
    r = e @ u - f
    if abs(r[-1]) < 1e-12:
        return None
    return -r[:n] / r[-1]


_FITTED = ("prony", "flipped")


class _Perturbation:
    """The residues of one element (i <= j) as the unknowns of the passivity correction.

    The distance from the fit is measured as the fit's accuracy is: dB / max|B| and
    dA / max|A - A_inf| of the element at the BEM frequencies, dB / max|B| on the rest
    of the check grid above them, and dK / max|K| over the memory the BEM frequency
    step resolves (pi / dw), each a root mean square. The reference is the fit itself:
    its fitted states' residues, and zero for the corrections of the one-DOF stage, so
    that a correction is kept only as far as passivity needs it. K'(0) is kept (zero
    for a zero-slope fit), except on a diagonal where the one-DOF stage made it
    negative: there it may rise to half that value (`slope_rows`), so the asymptote
    -S / w^2 stays positive definite. theta = theta_0 + N z (N = I where the slope is
    free, else the null space of the slope row), the cost is |y|^2, y = R (z - z_ref), R
    from the QR factorization of the cost with a small ridge: a least-distance problem.
    """

    def __init__(self, fit: ElementFit, w_data: np.ndarray, omega: np.ndarray):
        from scipy.linalg import null_space

        from .prony import pack, time_columns
        from .refine import transfer_columns

        cols = transfer_columns(fit.poles, fit.pair, w_data)
        h = fit.transfer(w_data)
        b_peak = max(float(np.max(np.abs(h.real))), 1e-300)
        a_peak = max(float(np.max(np.abs(h.imag / w_data))), 1e-300)
        w_high = np.geomspace(w_data[-1], max(float(omega[-1]), 1.001 * w_data[-1]), w_data.size)
        high = transfer_columns(fit.poles, fit.pair, w_high).real / b_peak
        t = np.linspace(0.0, math.pi / float(np.median(np.diff(w_data))) if w_data.size > 1 else 10.0, 200)
        k_cols, slope = time_columns(fit.poles, fit.pair, t)
        k_peak = max(float(np.max(np.abs(fit.impulse_response(t)))), 1e-300)
        cost = np.vstack([cols.real / b_peak, cols.imag / w_data[:, None] / a_peak, high,
                          k_cols * math.sqrt(w_data.size / t.size) / k_peak]) / math.sqrt(w_data.size)
        self.theta0 = pack(fit.residues, fit.pair)
        s0 = fit.high_frequency_slope()  # slope @ theta0, 0 where it is rounding
        # a free slope only where the one-DOF stage made it negative, bounded by half that
        self.slope_bound = 0.5 * s0 if (fit.influenced == fit.radiating and s0 < 0) else None
        self.null = np.eye(slope.size) if self.slope_bound is not None else null_space(slope[None, :])
        self.slope = slope
        fitted = np.concatenate([[o in _FITTED] * (2 if p else 1) for o, p in zip(fit.origin, fit.pair)]).astype(bool)
        self.z_ref = self.null.T @ np.where(fitted, 0.0, -self.theta0)
        self.z = np.zeros(self.null.shape[1])
        cn = cost @ self.null
        ridge = 1e-3 * float(np.linalg.norm(cn, 2))
        _, r = np.linalg.qr(np.vstack([cn, ridge * np.eye(cn.shape[1])]))
        self.r_inv = np.linalg.inv(r)
        self.on_grid = transfer_columns(fit.poles, fit.pair, omega).real @ self.null  # d Re H / d z
        self.size = self.r_inv.shape[0]

    def at_reference(self) -> bool:
        # relative to the residues' own scale (their units are the data's)
        scale = float(np.max(np.abs(self.theta0), initial=0.0))
        return bool(np.max(np.abs(self.z - self.z_ref), initial=0.0) <= 1e-12 * scale)

    def _base(self, absolute: bool) -> np.ndarray:
        return self.z_ref if absolute else self.z

    def constraint(self, idx: np.ndarray, coef: np.ndarray, absolute: bool) -> tuple[np.ndarray, np.ndarray]:
        """Rows in y and their offset: coef * d Re H(w_idx) = G_z dz, dz = R^-1 y + base - z,
        base the reference (`absolute`) or the current point (y is then the step)."""
        g_z = coef[:, None] * self.on_grid[idx]
        return g_z @ self.r_inv, g_z @ (self._base(absolute) - self.z)

    def slope_rows(self, absolute: bool) -> tuple[np.ndarray, np.ndarray]:
        """K'(0) <= slope_bound as rows g y >= h where the slope is free (else none)."""
        if self.slope_bound is None:
            return np.zeros((0, self.size)), np.zeros(0)
        s = self.slope @ self.null
        return -(s @ self.r_inv)[None, :], np.array([float(self.slope @ self.theta0 + s @ self._base(absolute))
                                                     - self.slope_bound])

    def move(self, y: np.ndarray, absolute: bool) -> np.ndarray:
        """Take the point y; return the change of Re H on the check grid."""
        z_new = self.r_inv @ y + self._base(absolute)
        step = self.on_grid @ (z_new - self.z)
        self.z = z_new
        return step

    def apply(self, fit: ElementFit) -> ElementFit:
        """`fit` (the poles this was made for) with the residues of the current point."""
        from .prony import unpack

        residues = unpack(self.theta0 + self.null @ self.z, fit.pair)
        return replace(fit, residues=residues)


def _constraint_points(lam: np.ndarray, threshold: float, limit: int = 400) -> np.ndarray:
    """Grid points where the smallest eigenvalue is below `threshold`: all of them, or
    (more than `limit`) every k-th plus the local minima among them."""
    near = np.nonzero(lam < threshold)[0]
    if near.size <= limit:
        return near
    step = int(math.ceil(near.size / limit))
    inner = (lam[1:-1] <= lam[:-2]) & (lam[1:-1] <= lam[2:])
    minima = np.nonzero(np.concatenate([[lam[0] <= lam[1]], inner, [lam[-1] <= lam[-2]]]))[0]
    return np.union1d(near[::step], np.intersect1d(minima, near))


def _perturb_residues(model: RadiationModel, elements: dict, max_iter: int, tol: float,
                      clearance: float) -> tuple[RadiationModel | None, RadiationModel]:
    """Step 6 by the least change of the residues (`_Perturbation`): at the grid points
    where the smallest eigenvalue lambda of D Re H D is below 2 x `clearance` (those of
    every earlier iteration kept), linearise it (d lambda = v^T D dRe H D v, v its
    eigenvector) and take the residues nearest the fit that lift it to `clearance`
    there (`_ldp`); repeat until passive. Poles and states are kept. Returns (the
    passive model or None, the last candidate)."""
    d = 1.0 / model.damping_scale
    omega = model.omega_check
    w_data = model.omega_data[model.omega_data > 0] if model.omega_data.size else omega[omega > 0]
    first = _candidate(model, elements, 0)
    if first.asymptotic_margin() < -tol:
        return None, first  # a positive slope is the one-DOF stage's to repair
    keys = sorted(k for k in elements if k[0] <= k[1])
    parts = {k: _Perturbation(elements[k], w_data, omega) for k in keys}
    re_h = first.damping(omega)  # updated in place: Re H is linear in the residues
    active = np.zeros(0, dtype=int)
    for it in range(max_iter + 1):
        m = re_h * d[None, :, None] * d[None, None, :]
        vals, vecs = np.linalg.eigh(0.5 * (m + np.swapaxes(m, 1, 2)))
        done = np.min(vals[:, 0]) >= -tol and (it > 0 or all(p.at_reference() for p in parts.values()))
        if done or it == max_iter:
            for k, part in parts.items():
                for key in {k, k[::-1]}:
                    if key in elements:
                        elements[key] = part.apply(elements[key])
            candidate = _candidate(model, elements, it)
            return (candidate if _grid_passive(candidate, tol) else None), candidate
        active = np.union1d(active, _constraint_points(vals[:, 0], 2.0 * clearance))
        absolute = it == 0  # the first step from the fit itself, then the least further steps
        # the two smallest eigenvalues: where they are close, the smallest one's
        # eigenvector turns from one step to the next and one alone would cycle
        n_eig = min(2, vals.shape[1])
        at = np.repeat(active, n_eig)
        v = vecs[active][:, :, :n_eig].transpose(0, 2, 1).reshape(-1, vals.shape[1])
        rows, rhs = [], clearance - vals[active, :n_eig].reshape(-1)
        for i, j in keys:
            g, offset = parts[(i, j)].constraint(at, (1.0 if i == j else 2.0) * d[i] * d[j] * v[:, i] * v[:, j],
                                                 absolute)
            rows.append(g)
            rhs = rhs - offset
        g_all = np.hstack(rows)
        extra_g, extra_h = [], []
        k0 = 0
        for key in keys:
            sg, sh = parts[key].slope_rows(absolute)
            if sg.shape[0]:
                block = np.zeros((1, g_all.shape[1]))
                block[:, k0:k0 + parts[key].size] = sg
                extra_g.append(block)
                extra_h.append(sh)
            k0 += parts[key].size
        y = _ldp(np.vstack([g_all] + extra_g), np.concatenate([rhs] + extra_h))
        if y is None:
            return None, _candidate(model, elements, it)
        k0 = 0
        for i, j in keys:
            part = parts[(i, j)]
            step = part.move(y[k0:k0 + part.size], absolute)
            for key in {(i, j), (j, i)}:
                if key in elements:
                    re_h[:, key[0], key[1]] += step
            k0 += part.size
    raise AssertionError("unreachable")


def _grid_passive(model: RadiationModel, tol: float) -> bool:
    """Passive on the check grid: stable poles, `min_eigenvalue` >= -tol on `omega_check`
    and the asymptote likewise (what the iterations of one round aim at; the proof of a
    round's result is `RadiationModel.passivity`)."""
    stable = all(np.all(e.poles.real < 0) for e in model.elements)
    return bool(stable and np.min(model.min_eigenvalue()) >= -tol and model.asymptotic_margin() >= -tol)


def _candidate(model: RadiationModel, elements: dict, it: int, shift: np.ndarray | None = None) -> RadiationModel:
    candidate = RadiationModel(
        dofs=model.dofs, elements=list(elements.values()), added_mass_inf=model.added_mass_inf,
        reference_point=model.reference_point, omega_check=model.omega_check, damping_scale=model.damping_scale,
        passivity_iterations=it, diagonal_shift=np.zeros(model.n_dofs) if shift is None else shift,
        omega_data=model.omega_data, source=model.source)
    candidate.passivity_margin = float(min(np.min(candidate.min_eigenvalue()), candidate.asymptotic_margin()))
    return candidate


def _raise_diagonals(model: RadiationModel, elements: dict, max_iter: int, tol: float, margin: float,
                     cover: float, clearance: float) -> tuple[RadiationModel | None, RadiationModel]:
    """Step 6 by added damping on the diagonals (the fallback of `enforce_passivity`):
    while the smallest eigenvalue of D Re H D on the check grid, or of its asymptote, is
    negative, raise the diagonal damping where it is negative -- by `cover` times the
    shortfall from `clearance` times the DOF's share of the violating eigenvector, on the
    violating band widened by +-10 % in frequency -- by pole pairs with real residues
    (`_coupled_bumps`), positive at every frequency. Returns (the passive model or None,
    the last candidate)."""
    n = model.n_dofs
    scale2 = model.damping_scale ** 2
    omega = model.omega_check
    band_max = float(model.omega_data[-1]) if model.omega_data.size else float(omega[-1]) / 10.0
    added = np.zeros(n)
    d = 1.0 / model.damping_scale
    log_step = float(np.median(np.diff(np.log(omega[omega > 0]))))
    spread = max(1, int(round(math.log(1.1) / log_step)))
    for it in range(max_iter + 1):
        candidate = _candidate(model, elements, it, added * scale2)
        if _grid_passive(candidate, tol):
            return candidate, candidate
        if it == max_iter:
            break
        m = candidate.damping(omega) * d[None, :, None] * d[None, None, :]
        vals, vecs = np.linalg.eigh(0.5 * (m + np.swapaxes(m, 1, 2)))
        # aim at a clearance of `clearance` where the eigenvalue is short of it, so that
        # the dips between grid points stay positive too
        violation = np.where(vals[:, 0] < -tol, np.maximum(clearance - vals[:, 0], 0.0), 0.0)
        if not np.any(violation > 0):  # only the asymptote: cover the top of the grid
            violation[-1] = -candidate.asymptotic_margin() + clearance
            vecs[-1, :, 0] = 1.0 / math.sqrt(n)
        deficit = cover * violation[None, :] * vecs[:, :, 0].T ** 2
        # widen each band by +-10 % in frequency: fewer, broader corrections
        widened = deficit.copy()
        for k in range(1, spread + 1):
            widened[:, k:] = np.maximum(widened[:, k:], deficit[:, :-k])
            widened[:, :-k] = np.maximum(widened[:, :-k], deficit[:, k:])
        deficit = widened
        in_band = omega <= band_max
        for i in range(n):
            bumps = _coupled_bumps(np.where(deficit[i] > margin * 1e-3, deficit[i], 0.0), omega)
            if not bumps:
                continue
            total = sum((b[2] for b in bumps), np.zeros(omega.size))
            added[i] += float(np.max(total[in_band])) if np.any(in_band) else 0.0
            elements[(i, i)] = elements[(i, i)].with_states(
                [b[0] for b in bumps], [b[1] * scale2[i] for b in bumps], [True] * len(bumps),
                ["coupled"] * len(bumps))
    return None, candidate


def _change(model: RadiationModel, candidate: RadiationModel) -> tuple[np.ndarray, np.ndarray]:
    """max over the BEM frequencies of |B_fit change| per element, over sqrt(peak B_ii peak B_jj)
    of the data (damping_scale^2 on the diagonal): (diagonal (n,), full (n, n))."""
    w_data = model.omega_data if model.omega_data.size else model.omega_check
    scale = np.outer(model.damping_scale, model.damping_scale)
    change = np.max(np.abs(candidate.damping(w_data) - model.damping(w_data)), axis=0) / scale
    return np.diagonal(change).copy(), change


def _enforce_on_grid(model: RadiationModel, max_iter: int, tol: float, margin: float,
                     max_damping_change: float, cover: float, clearance: float) -> RadiationModel:
    """One round of `enforce_passivity`: passive on the model's check grid `omega_check`
    (`_grid_passive`), or PassivityError."""
    scale2 = model.damping_scale ** 2
    omega = model.omega_check
    band_max = float(model.omega_data[-1]) if model.omega_data.size else float(omega[-1]) / 10.0
    elements = {}
    for e in model.elements:
        if e.influenced == e.radiating:
            i = e.influenced
            poles, residues, pair, origin = _diagonal_corrections(e, omega, 0.0, margin * scale2[i], band_max)
            e = e.with_states(poles, residues, pair, origin) if poles else e
        elements[(e.influenced, e.radiating)] = e
    refused = None
    last = None
    for method in (_perturb_residues, _raise_diagonals):
        args = (max_iter, tol, clearance) if method is _perturb_residues else (max_iter, tol, margin, cover, clearance)
        passive, last = method(model, dict(elements), *args)
        if passive is None:
            continue
        diagonal, full = _change(model, passive)
        passive.damping_change = float(np.max(diagonal))
        passive.coupling_change = float(np.max(full))
        if passive.coupling_change <= max_damping_change:
            return passive
        if refused is None:
            i, j = (int(v) for v in np.unravel_index(int(np.argmax(full)), full.shape))
            what = model.dofs[i] if i == j else f"({model.dofs[i]}, {model.dofs[j]})"
            refused = PassivityError(
                f"{model.source}: making the radiation model passive changes the {what} damping "
                f"by {full[i, j]:.1%} of its peak (limit max_damping_change = {max_damping_change:.0%}); "
                "the couplings are too large for the diagonals (check the data, the order, t_max)")
    if refused is not None:
        raise refused
    assert last is not None
    raise PassivityError(
        f"{model.source}: radiation model not passive after {max_iter} iterations of the policy of "
        f"Section 2.5.4 (margin {last.passivity_margin:.3g}); try another order or t_max")


def enforce_passivity(model: RadiationModel, *, max_iter: int = 40, tol: float = 1e-9,
                      margin: float = 1e-6, max_damping_change: float = 0.1,
                      cover: float = 2.0, clearance: float = 1e-5, max_rounds: int = 4) -> RadiationModel:
    """Make `model` passive; raise PassivityError if it fails.

    Steps 1-5 of Section 2.5.4 with Delta b_ii = 0: the one-DOF enforcement of every
    diagonal element, b_ii(w) >= 0 (`_diagonal_corrections`, eqs. 2.96-2.113).

    Step 6, the coupled system, departs from the text: while the smallest eigenvalue of
    D Re H D (D = diag(1 / damping_scale)) on the check grid is negative, the residues of
    all elements (poles and number of states kept) are set nearest the fit, in the
    measure of its accuracy (dB / max|B| and dA / max|A - A_inf| at the BEM frequencies,
    dB above them, dK; `_Perturbation`), such that it is at least `clearance` at the
    frequencies where it was short of that (`_perturb_residues`, iterated on the
    linearised two smallest eigenvalues). The first step is measured from the fit
    without the one-DOF corrections, so these shrink to what passivity needs (their
    states stay). On the full-scale barge of the tests (tests/test_radiation_accuracy.py)
    this changes no B_ij by more than 0.08 % of its scale and adds 6 states to Prony's
    168; the pole pairs of our earlier step 6 changed the surge damping by 4.4 % and the
    enforcement added 47 states. The text raises a
    constant Delta b_ii and re-runs the one-DOF enforcement on b_ii - Delta b_ii, which
    piles damping onto every diagonal up to the end of the grid; an earlier version of
    ours added pole pairs on the diagonals over the violating bands, which cost up to
    7 % of the roll damping on a 6-DOF barge and added states. That remains the
    fallback (`_raise_diagonals`) where the least change fails: when the asymptote is
    not passive, or the linearised constraints are inconsistent.

    A result that changes some B_ij by more than `max_damping_change` of
    sqrt(max B_ii max B_jj) over the BEM frequencies (`omega_data`) is refused with
    PassivityError: the correction would then be the model rather than a repair of it.
    `damping_change` records the largest change of a diagonal, `coupling_change` that
    of any element. `margin` is the clearance the one-DOF stage aims at, in the scaled
    units.

    The iterations above make the model passive at the frequencies of its check grid
    only; the result is then proven (`RadiationModel.passivity` with eps = `tol`, the
    exact test of :mod:`lossofload.radiation.certificate`). Where the test finds bands
    between the grid points (narrow features of slow poles), their frequencies are
    added to the check grid (`_band_points`) and the enforcement runs again from
    `model` on the finer grid, at most `max_rounds` times; PassivityError names the
    bands if they remain. The result's `omega_check` is the grid it was proven on.
    """
    if max_iter < 0:
        raise InputError(f"max_iter must be >= 0, got {max_iter}")
    if max_rounds < 0:
        raise InputError(f"max_rounds must be >= 0, got {max_rounds}")
    grid = model
    for done in range(max_rounds + 1):
        passive = _enforce_on_grid(grid, max_iter, tol, margin, max_damping_change, cover, clearance)
        certificate = passive.passivity(tol)
        if certificate.passive:
            return passive
        if not certificate.bands or done == max_rounds:
            break
        grid = replace(model, omega_check=np.union1d(grid.omega_check, _band_points(certificate)))
    raise PassivityError(
        f"{model.source}: radiation model passive on its check grid but, by the exact test, "
        f"{certificate.describe()}, after {done + 1} round{'s' if done else ''} of enforcement (the check grid "
        f"refined on the bands found, max_rounds = {max_rounds}); try another order or t_max")


def _band_points(certificate: PassivityCertificate) -> np.ndarray:
    """Frequencies that cover the bands of a certificate for the check grid: 33 across each
    band widened by half its width on either side, and its worst point."""
    points: list[np.ndarray] = []
    for band in certificate.bands:
        half = 0.5 * max(band.hi - band.lo, 1e-6 * band.hi)
        points += [np.linspace(max(band.lo - half, 0.0), band.hi + half, 33), np.array([band.omega_worst])]
    return np.concatenate(points) if points else np.zeros(0)

"""Radiation and first-order wave excitation of a hull by Capytaine (docs/bem.md).

`capytaine` meshes the hull (a `HullParticulars` at a panel size that follows the ship's
size, or a user's closed `Hull` as it is), clips it at the waterline, adds a lid on the
waterplane against irregular frequencies, solves the radiation of the six rigid-body DOFs
at every frequency and at infinite frequency and the diffraction at every frequency and
heading in one pass (Capytaine factorises the BEM matrix once per frequency and solves
every problem of that frequency with it), writes Capytaine's dataset as a NetCDF file in
the user's cache and reads it back with `lossofload.io.bem.read_capytaine`, the reader of
a user's file: the same checks, the same conversion of the excitation to the package's
phase convention (docs/conventions.md, "Waves and excitation").
"""
from __future__ import annotations

import contextlib
import json
import math
import os
import tempfile
import time
import warnings
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

from .. import _cache
from .._validate import finite_number, whole_number
from ..constants import GRAVITY, RHO_SEAWATER
from ..errors import InputError
from ..hulls.parametric import HullParticulars
from ..hydrostatics.hull import Hull
from ..radiation.hydrodata import HydroData

__all__ = ["capytaine", "capytaine_body", "capytaine_dataset", "mesh_change", "default_frequencies", "BEMWarning",
           "DEFAULT_HEADINGS", "DEMO_OMEGA", "DEMO_LENGTH", "COARSENING"]

#: the demo ship's frequencies [rad/s], 0.05 .. 3.00 step 0.05, for its Lpp of 149.38 m
DEMO_OMEGA = np.round(np.arange(1, 61) * 0.05, 10)
DEMO_LENGTH = 149.38
#: the default wave headings [rad]: the full circle every 45 deg (a pontoon on one side
#: breaks the port-starboard symmetry; the Haskind relation integrates over the circle)
DEFAULT_HEADINGS = np.radians(np.arange(0.0, 360.0, 45.0))
#: convergence=True: the coarser mesh's panels are this many times larger
COARSENING = 5.0 / 3.0
#: the name of the BEM results in the user's cache
CACHE_NAME = "bem-capytaine"
#: Capytaine's rule for the panels (its own check): the largest panel's radius at most a
#: wavelength over this
PANELS_PER_WAVELENGTH = 8.0
#: vertices this close to the waterline, relative to the mesh's size, are put on it
WATERLINE_SNAP = 1e-9


class BEMWarning(UserWarning):
    """Something about a BEM solve a user must know: a coarse mesh for the highest
    frequencies, a natural frequency outside the frequencies."""


def default_frequencies(length: float) -> np.ndarray:
    """The default frequencies [rad/s] of a ship of waterline length ``length`` [m]: the
    demo's grid (0.05 .. 3.00 rad/s step 0.05 for 149.38 m) Froude-scaled,
    ``omega x sqrt(149.38 / length)``: a ship ``lam`` times the demo gets the demo's grid
    over ``sqrt(lam)``. Infinite frequency is added by `capytaine` itself."""
    return DEMO_OMEGA * math.sqrt(DEMO_LENGTH / length)


def _import_capytaine():
    try:
        import capytaine as cpt
    except ImportError as exc:
        raise ImportError(_MISSING + f" ({type(exc).__name__}: {exc})") from exc
    return cpt


_MISSING = 'lossofload.bem.capytaine needs Capytaine: pip install "lossofload[bem]"'


def _capytaine_version() -> str:
    """The installed Capytaine's version, from its metadata (a cache hit imports nothing)."""
    import importlib.metadata
    import importlib.util

    if importlib.util.find_spec("capytaine") is None:
        raise ImportError(_MISSING)
    try:
        return importlib.metadata.version("capytaine")
    except importlib.metadata.PackageNotFoundError:  # importable without metadata: ask the module
        return str(_import_capytaine().__version__)


def _waterline_length(vertices: np.ndarray, faces: np.ndarray, z: float) -> float:
    """The length over x of the hull's section by the plane z (the waterline's length)."""
    tri = vertices[faces]
    xs = []
    for a, b in ((0, 1), (1, 2), (2, 0)):
        za, zb = tri[:, a, 2] - z, tri[:, b, 2] - z
        cross = (za * zb <= 0) & (za != zb)
        t = za[cross] / (za[cross] - zb[cross])
        xs.append(tri[cross, a, 0] + t * (tri[cross, b, 0] - tri[cross, a, 0]))
    x = np.concatenate(xs)
    if x.size == 0:
        raise InputError(f"the hull does not cross its waterline z = {z} m: give the waterline= (hull coordinates) "
                         "at which it floats")
    return float(x.max() - x.min())


def _frequencies(frequencies, length: float) -> np.ndarray:
    if frequencies is None:
        return default_frequencies(length)
    try:
        omega = np.asarray(frequencies, dtype=float).reshape(-1)
    except (TypeError, ValueError):
        raise InputError(f"frequencies must be numbers [rad/s], got {frequencies!r}") from None
    omega = omega[~np.isinf(omega)]  # omega = inf is always solved
    if omega.size < 2 or not np.all(np.isfinite(omega)) or np.any(omega <= 0) or np.any(np.diff(omega) <= 0):
        raise InputError(f"frequencies must be at least two finite, positive, strictly increasing values [rad/s] "
                         f"(omega = inf is added), got {np.asarray(frequencies).tolist()}")
    return omega


def _headings(headings) -> np.ndarray:
    if headings is None:
        return DEFAULT_HEADINGS
    try:
        beta = np.asarray(headings, dtype=float).reshape(-1)
    except (TypeError, ValueError):
        raise InputError(f"headings must be numbers [rad], got {headings!r}") from None
    if not np.all(np.isfinite(beta)) or np.unique(beta).size != beta.size:
        raise InputError(f"headings must be finite and distinct [rad], got {beta.tolist()}")
    return beta


def _point(name: str, value) -> np.ndarray:
    try:
        p = np.asarray(value, dtype=float).reshape(-1)
    except (TypeError, ValueError):
        raise InputError(f"{name} must be a point (x, y, z) [m], got {value!r}") from None
    if p.shape != (3,) or not np.all(np.isfinite(p)):
        raise InputError(f"{name} must be a finite point (x, y, z) [m], got {np.asarray(value).tolist()}")
    return p


def capytaine(hull: Hull | HullParticulars, *, waterline: float | None = None, frequencies=None, headings=None,
              rho: float = RHO_SEAWATER, g: float = GRAVITY, reference_point: Sequence[float] | None = None,
              water_depth: float = math.inf, lid: bool = True, panel_size: float | None = None,
              convergence: bool | Hull = False, gm: float | None = None, roll_radius: float | None = None,
              n_jobs: int = 1, n_threads: int | None = None, cache: bool = True) -> HydroData:
    """Added mass, radiation damping (6 DOF, with A_inf) and first-order wave excitation
    (Froude-Krylov plus diffraction) of ``hull`` floating upright at ``waterline``, by
    Capytaine (docs/bem.md).

    Parameters
    ----------
    hull : HullParticulars or Hull
        A parametric hull (meshed by `HullParticulars.bem_hull` at ``panel_size``) or a
        closed hull mesh in hull coordinates, used as it is.
    waterline : float, optional
        z of the still waterline in hull coordinates (the draught for z from the base
        line); default: the particulars' draught, or the Hull's ``waterline``.
    frequencies : array_like, optional
        [rad/s]; default `default_frequencies` of the waterline length. omega = inf is
        always added (A_inf; the excitation is not solved there).
    headings : array_like, optional
        Wave headings of the excitation [rad], the direction the waves travel to (0
        towards +x, pi/2 towards +y); default `DEFAULT_HEADINGS` (0, 45, .., 315 deg);
        ``()``: radiation only.
    rho, g : float
        Water density [kg/m^3] and gravity [m/s^2]; written into the result.
    reference_point : (3,) float, optional
        The point the rotations and moments are about, hull coordinates; default the
        hull's reference point.
    water_depth : float
        [m], ``inf`` for deep water.
    lid : bool
        A lid on the waterplane inside the hull (Capytaine's ``generate_lid``) against
        irregular frequencies.
    panel_size : float, optional
        A parametric hull's BEM panel size [m]; default Lpp / 33.2. Not for a Hull
        (remesh it yourself); its panels are checked against the highest frequency.
    convergence : bool or Hull
        Also solve the radiation on a coarser mesh (True: a parametric hull at
        `COARSENING` times the panel size; a Hull: that mesh) and store the change of
        A, B (per element, over the element's scale's maximum over frequency) and of
        A_inf in ``attrs["convergence"]``.
    gm, roll_radius : float, optional
        Metacentric height and roll radius of gyration [m]: the roll natural frequency
        is checked to lie inside the frequencies (BEMWarning otherwise); the heave one is
        always checked, from the hydrostatics.
    n_jobs, n_threads : int
        Capytaine's parallelism: ``n_jobs`` processes (joblib) over the frequencies, each
        solve on ``n_threads`` OpenMP threads (None: as many as OpenMP takes, all cores
        unless ``OMP_NUM_THREADS`` says otherwise; set through ``threadpoolctl``, in the ``[bem]`` extra).
        A fleet of ships run as parallel tasks wants ``n_jobs=1, n_threads=1``.
    cache : bool
        Keep the result in the user's cache (lossofload._cache), keyed by the SHA-256 of
        the mesh arrays, every setting, Capytaine's version and this module's code, and
        return it from there when asked again. False: solve, and keep nothing.

    Returns
    -------
    HydroData
        About ``reference_point`` in hull coordinates, rho, g and water depth as given,
        read by `read_capytaine`; ``attrs``: the mesh's panels, the settings, Capytaine's
        version, the solve's seconds, the cache file and, with ``convergence``, the change.
    """
    if isinstance(hull, HullParticulars):
        if waterline is None:
            waterline = hull.draught
        if convergence is True:
            coarse = hull.bem_hull(hull.bem_resolution(panel_size).dx_mid * COARSENING)
        elif isinstance(convergence, Hull):
            coarse = convergence
        elif convergence is False:
            coarse = None
        else:
            raise InputError(f"convergence must be True, False or a coarser Hull of the same ship, got {convergence!r}")
        length: float | None = hull.lpp
        mesh = hull.bem_hull(panel_size)
        user_mesh = False
    elif isinstance(hull, Hull):
        if panel_size is not None:
            raise InputError("panel_size is for a parametric hull (HullParticulars); a Hull's mesh is used as it is: "
                             "remesh it for other panels")
        if waterline is None:
            waterline = hull.waterline
        if waterline is None:
            raise InputError(f"{hull.name}: give waterline= (z of the still waterline in hull coordinates)")
        if convergence is True:
            raise InputError("convergence=True coarsens a parametric hull; for a Hull pass convergence= a coarser "
                             "Hull of the same ship")
        if convergence is not False and not isinstance(convergence, Hull):
            raise InputError(f"convergence must be False or a coarser Hull of the same ship, got {convergence!r}")
        coarse = convergence if isinstance(convergence, Hull) else None
        length = None
        mesh = hull
        user_mesh = True
    else:
        raise InputError(f"hull must be a lossofload Hull or HullParticulars, got {type(hull).__name__}")
    z_wl = finite_number("waterline", waterline, units="m")
    if length is None:
        length = _waterline_length(mesh.vertices, mesh.faces, z_wl)
    rho = finite_number("rho", rho, positive=True, units="kg/m^3")
    g = finite_number("g", g, positive=True, units="m/s^2")
    depth = math.inf if water_depth == math.inf else finite_number("water_depth", water_depth, positive=True,
                                                                  units="m", alternative="inf")
    if math.isfinite(depth) and depth <= z_wl - float(mesh.vertices[:, 2].min()):
        raise InputError(f"water_depth {depth} m is not below the hull's keel ({z_wl - mesh.vertices[:, 2].min():.4g} "
                         "m below the waterline): give the depth of the sea bed, or inf for deep water")
    omega = _frequencies(frequencies, length)
    beta = _headings(headings)
    point = mesh.reference_point if reference_point is None else _point("reference_point", reference_point)
    n_jobs = whole_number("n_jobs", n_jobs, minimum=1)
    if n_threads is not None:
        n_threads = whole_number("n_threads", n_threads, minimum=1)
    if not isinstance(lid, bool):
        raise InputError(f"lid must be True or False, got {lid!r}")
    settings = {"waterline": z_wl, "rho": rho, "g": g, "water_depth": depth, "lid": lid,
                "reference_point": point.tolist(), "omega": omega.tolist(), "headings": beta.tolist()}
    _check_natural_frequencies(mesh, z_wl, omega, g, gm, roll_radius)
    version = _capytaine_version()  # after the inputs' checks: a bad input is refused without Capytaine
    hydro = _solved(version, mesh, settings, n_jobs=n_jobs, n_threads=n_threads, cache=cache,
                    check_panels=user_mesh)
    if coarse is not None:
        rough = _solved(version, coarse, {**settings, "headings": []}, n_jobs=n_jobs, n_threads=n_threads, cache=cache,
                        check_panels=False)
        hydro.attrs["convergence"] = mesh_change(hydro, rough)
    return hydro


def _check_natural_frequencies(mesh: Hull, z_wl: float, omega: np.ndarray, g: float, gm, roll_radius) -> None:
    """BEMWarning when the heave natural frequency, or the roll one (given GM and the roll
    radius), lies outside ``omega``: without added mass and with an added mass (inertia)
    of the displaced mass (a half of the roll inertia), the range a ship's lies in."""
    from ..hydrostatics.exact import hydrostatics

    state = hydrostatics(mesh, mesh.reference_point[2] - z_wl)
    volume, area = float(state.volume), float(state.waterplane_area)
    if not volume > 0:
        raise InputError(f"{mesh.name}: nothing of the hull is below its waterline z = {z_wl} m")
    checks = [("heave", math.sqrt(g * area / volume), math.sqrt(2.0))]
    if (gm is None) != (roll_radius is None):
        raise InputError("give gm= and roll_radius= together (the roll natural frequency's check), or neither")
    if gm is not None:
        k = finite_number("roll_radius", roll_radius, positive=True, units="m")
        checks.append(("roll", math.sqrt(g * finite_number("gm", gm, positive=True, units="m")) / k, math.sqrt(1.5)))
    for dof, dry, factor in checks:
        low = dry / factor
        if low < omega[0] or dry > omega[-1]:
            warnings.warn(f"the {dof} natural frequency (about {low:.3g} .. {dry:.3g} rad/s, with and without "
                          f"added inertia) is not inside the frequencies {omega[0]:.3g} .. {omega[-1]:.3g} rad/s: "
                          "widen frequencies=", BEMWarning, stacklevel=3)


def capytaine_body(hull: Hull, waterline: float, *, reference_point: Sequence[float] | None = None,
                   lid: bool = True):
    """Capytaine's floating body of ``hull`` (hull coordinates) floating upright at
    ``waterline``: the mesh in Capytaine's frame (z = 0 on the waterline, x and y the
    hull's), clipped there, with a lid on the waterplane (``generate_lid`` at z = 0); the
    six rigid-body DOFs about ``reference_point`` (default the hull's), which is also
    the centre of mass. Returns (body, immersed mesh, lid mesh or None)."""
    cpt = _import_capytaine()
    shift = np.array([0.0, 0.0, float(waterline)])
    vertices = hull.vertices - shift
    # vertices within rounding of the waterline are put on it: Capytaine's clipping refuses
    # an edge whose intersection it computes a hair outside the edge
    size = float(np.ptp(vertices, axis=0).max())
    vertices[np.abs(vertices[:, 2]) <= WATERLINE_SNAP * size, 2] = 0.0
    whole = cpt.Mesh(vertices=vertices, faces=np.asarray(hull.faces), name=hull.name)
    immersed = whole.immersed_part()
    lid_mesh = None
    if lid:
        # Capytaine's lid panels are the hull panels' mean radius; a lid of panels wider
        # than an eighth of the waterplane keeps none inside it, so they are capped there
        breadth = float(np.ptp(immersed.vertices[:, 1])) if immersed.nb_faces else 0.0
        radius = min(float(np.mean(immersed.faces_radiuses)), breadth / 8) if immersed.nb_faces else None
        lid_mesh = immersed.generate_lid(z=0.0, faces_max_radius=radius)
        if lid_mesh.nb_faces == 0:
            raise InputError(f"{hull.name}: no lid could be made on its waterplane (Capytaine's generate_lid "
                             "found none of its panels inside the waterline): refine the mesh, or pass lid=False "
                             "and mind the irregular frequencies")
    point = hull.reference_point if reference_point is None else np.asarray(reference_point, dtype=float)
    centre = tuple(float(c) for c in point - shift)
    body = cpt.FloatingBody(mesh=immersed, lid_mesh=lid_mesh, dofs=cpt.rigid_body_dofs(rotation_center=centre),
                            center_of_mass=centre, name=hull.name)
    return body, immersed, lid_mesh


def _body(mesh: Hull, settings: dict[str, Any]):
    return capytaine_body(mesh, settings["waterline"], reference_point=settings["reference_point"],
                          lid=settings["lid"])


def _cache_key(version: str, mesh: Hull, settings: dict[str, Any]) -> str:
    return _cache.key_of(np.ascontiguousarray(mesh.vertices, dtype="<f8").tobytes(),
                         np.ascontiguousarray(mesh.faces, dtype="<i8").tobytes(),
                         json.dumps(settings, sort_keys=True), f"capytaine {version}",
                         Path(__file__).read_bytes())


def _solved(version: str, mesh: Hull, settings: dict[str, Any], *, n_jobs: int, n_threads: int | None, cache: bool,
            check_panels: bool) -> HydroData:
    """The data of ``mesh`` at ``settings``, from the cache or solved and written there."""
    from ..io.netcdf import open_netcdf

    key = _cache_key(version, mesh, settings)
    path = _cache.file_path(CACHE_NAME, key, ".nc")
    omega = np.asarray(settings["omega"])
    hit = cache and path.is_file()
    if check_panels or not hit:
        body, immersed, lid = _body(mesh, settings)
    if check_panels:
        _check_panels(body, omega, settings["g"], settings["water_depth"])
    if hit:
        try:
            return _read(open_netcdf(path), settings, path)
        except (OSError, InputError, ValueError) as exc:  # a damaged entry: solved again and replaced
            warnings.warn(f"cache entry {path} could not be read ({exc}): solved again", _cache.CacheWarning,
                          stacklevel=3)
    ds = _solve(body, settings, n_jobs=n_jobs, n_threads=n_threads)
    ds.attrs.update({"mesh_hull_panels": int(immersed.nb_faces),
                     "mesh_lid_panels": 0 if lid is None else int(lid.nb_faces),
                     "mesh_name": mesh.name, "settings": json.dumps(settings), "cache_key": key})
    if cache:
        stored = _write(ds, path)
        if stored is not None:
            return _read(open_netcdf(stored), settings, stored)
    with tempfile.TemporaryDirectory() as folder:
        tmp = _write(ds, Path(folder) / "bem.nc", cache_dir=False)
        assert tmp is not None
        return _read(open_netcdf(tmp), settings, None)


def _check_panels(body, omega: np.ndarray, g: float, depth: float) -> None:
    """BEMWarning when the largest panel's radius exceeds the wavelength over
    `PANELS_PER_WAVELENGTH` (Capytaine's rule) at the highest frequencies."""
    from ..waves.dispersion import wave_number

    radius = float(body.mesh_including_lid.faces_radiuses.max())
    wavelength = 2 * np.pi / np.asarray(wave_number(omega, None if math.isinf(depth) else depth, gravity=g),
                                        dtype=float)
    coarse = wavelength < PANELS_PER_WAVELENGTH * radius
    if np.any(coarse):
        warnings.warn(f"the mesh's largest panel (radius {radius:.3g} m) is coarse for omega >= "
                      f"{omega[coarse][0]:.3g} rad/s (more than 1/{PANELS_PER_WAVELENGTH:g} of the wavelength, "
                      f"{wavelength[coarse][0]:.3g} m there): the data there are less accurate; refine the mesh or "
                      "lower the frequencies", BEMWarning, stacklevel=4)


def _solve(body, settings: dict[str, Any], *, n_jobs: int, n_threads: int | None):
    return capytaine_dataset(body, settings["omega"], settings["headings"], rho=settings["rho"], g=settings["g"],
                             water_depth=settings["water_depth"], n_jobs=n_jobs, n_threads=n_threads)


def capytaine_dataset(body, omega, headings, *, rho: float, g: float, water_depth: float = math.inf,
                      with_inf: bool = True, method: str = "indirect", n_jobs: int = 1, n_threads: int | None = None):
    """Capytaine's dataset (``assemble_dataset``) of ``body``: the radiation of every DOF
    at ``omega`` and, with ``with_inf``, at omega = inf, and the diffraction
    at ``omega`` x ``headings`` [rad], by Capytaine's ``method`` (``indirect``, its
    default: source distribution; ``direct``: Green's identity for the potential);
    ``attrs["solve_seconds"]``. Capytaine factorises the BEM matrix once per frequency
    (LU, cached) and solves every problem of that frequency with it, so the diffraction
    at several headings adds little to the radiation's cost."""
    cpt = _import_capytaine()
    omega = np.asarray(omega, dtype=float)
    kw = {"water_depth": water_depth, "rho": rho, "g": g}
    rad_omega = np.append(omega, np.inf) if with_inf else omega
    problems = [cpt.RadiationProblem(body=body, omega=float(w), radiating_dof=dof, **kw)
                for w in rad_omega for dof in body.dofs]
    problems += [cpt.DiffractionProblem(body=body, omega=float(w), wave_direction=float(b), **kw)
                 for w in omega for b in headings]
    t0 = time.perf_counter()
    try:
        # sorted: the problems of one frequency follow each other and share the factorised matrix
        results = cpt.BEMSolver().solve_all(sorted(problems), method=method, n_jobs=n_jobs, n_threads=n_threads,
                                            progress_bar=False, _check_wavelength=False)
    except ImportError as exc:
        raise InputError(f"Capytaine's n_jobs={n_jobs}, n_threads={n_threads} need a package that is missing "
                         f"({exc}); install it (joblib for n_jobs > 1, threadpoolctl for n_threads), or set "
                         "OMP_NUM_THREADS before Python starts") from None
    seconds = time.perf_counter() - t0
    failed = [r for r in results if hasattr(r, "exception")]
    if failed:
        from ..errors import SimulationError

        raise SimulationError(f"Capytaine failed on {len(failed)} of {len(results)} problems, e.g. "
                              f"{failed[0].problem}: {failed[0].exception}")
    ds = cpt.assemble_dataset(results)
    ds.attrs["solve_seconds"] = round(seconds, 3)
    return ds


def _write(ds, path: Path, cache_dir: bool = True) -> Path | None:
    """Capytaine's dataset as NetCDF3 (complex values split, DOF names as strings),
    written atomically; None with a CacheWarning when the cache cannot be written."""
    from capytaine.io.xarray import separate_complex_values

    from ..io.netcdf import to_netcdf

    keep = [v for v in ("added_mass", "radiation_damping", "excitation_force") if v in ds]
    plain = separate_complex_values(ds[keep])
    for dim in ("radiating_dof", "influenced_dof"):
        plain[dim] = plain[dim].astype("str")
    plain.attrs = {k: (json.dumps(v) if isinstance(v, (list, dict, tuple)) else v) for k, v in ds.attrs.items()
                   if isinstance(v, (str, int, float, list, dict, tuple))}
    tmp = path.with_name(f"{path.stem}.{os.getpid()}.tmp.nc")
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        to_netcdf(plain, tmp, engine="netcdf3")
        os.replace(tmp, path)
    except OSError as exc:
        with contextlib.suppress(OSError):
            tmp.unlink(missing_ok=True)
        if not cache_dir:
            raise
        warnings.warn(f"the cache {path.parent} cannot be written ({exc.strerror or exc}): the BEM is solved at each "
                      "call (set LOSSOFLOAD_CACHE_DIR to a writable folder)", _cache.CacheWarning, stacklevel=4)
        return None
    return path


def _read(ds, settings: dict[str, Any], path: Path | None) -> HydroData:
    """The data read by `read_capytaine` (the reader of a user's file), about the
    reference point in hull coordinates; ``attrs`` from the file."""
    from ..io.bem import read_capytaine

    shift = settings["waterline"]
    ds.attrs["mesh_z_shift"] = shift
    ds.attrs["source"] = f"Capytaine: {ds.attrs.get('mesh_name', 'hull')}"
    hydro = read_capytaine(ds, reference_point=settings["reference_point"])
    attrs: dict[str, Any] = {k: ds.attrs[k].item() if isinstance(ds.attrs[k], np.generic) else ds.attrs[k]
                             for k in ("mesh_hull_panels", "mesh_lid_panels", "mesh_name", "capytaine_version",
                                       "solve_seconds", "cache_key") if k in ds.attrs}
    attrs["settings"] = json.loads(ds.attrs["settings"])
    attrs.update({"rho": hydro.rho, "g": hydro.g, "reference_point": hydro.reference_point.tolist(),
                  "cache_file": None if path is None else str(path)})
    hydro.attrs = attrs
    return hydro


def mesh_change(fine: HydroData, coarse: HydroData) -> dict[str, Any]:
    """The change of A, B and A_inf from the fine mesh to the coarse one: per element
    ``max_w |X_c - X_f| / sqrt(max_w |X_ii| max_w |X_jj|)`` of the fine mesh's diagonal
    (the element's own maximum on the diagonal), and ``|A_inf,c - A_inf,f|`` over
    ``sqrt(|A_inf,ii A_inf,jj|)``; the diagonal's largest of each, and the coarse mesh's
    panels."""
    out: dict[str, Any] = {"coarse_mesh_hull_panels": coarse.attrs.get("mesh_hull_panels"),
                           "coarse_mesh_lid_panels": coarse.attrs.get("mesh_lid_panels"),
                           "dofs": list(fine.dofs)}
    for name, f, c in (("A", fine.added_mass, coarse.added_mass),
                       ("B", fine.radiation_damping, coarse.radiation_damping)):
        scale = np.max(np.abs(np.diagonal(f, axis1=1, axis2=2)), axis=0)
        norm = np.sqrt(np.outer(scale, scale))
        rel = np.max(np.abs(c - f), axis=0) / np.where(norm > 0, norm, np.inf)
        out[name] = rel.round(6).tolist()
        out[f"{name}_diagonal_max"] = float(np.max(np.diagonal(rel)))
    assert fine.added_mass_inf is not None and coarse.added_mass_inf is not None
    d = np.abs(np.diagonal(fine.added_mass_inf))
    norm = np.sqrt(np.outer(d, d))
    rel = np.abs(coarse.added_mass_inf - fine.added_mass_inf) / np.where(norm > 0, norm, np.inf)
    out["A_inf"] = rel.round(6).tolist()
    out["A_inf_diagonal_max"] = float(np.max(np.diagonal(rel)))
    return out

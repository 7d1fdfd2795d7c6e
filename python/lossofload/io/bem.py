"""Readers and writers of the files BEM codes write, filling `HydroData`
(:mod:`lossofload.radiation.hydrodata`):

- `read_capytaine`: a Capytaine dataset, or a NetCDF file written by
  ``capytaine.export_dataset`` (3.x: complex arrays split along a ``complex``
  dimension, DOF coordinates as strings, NaN rows where the Green function failed,
  a row at ``omega = inf``);
- `read_wamit`: a WAMIT ``.1`` file (+ optional ``.hst``, + the ``.3`` beside it), non-dimensional;
- `read_nemoh`: a Nemoh ``RadiationCoefficients.tec`` file (+ ``ExcitationForce.tec``), dimensional;
- `read_hams`: a HAMS case folder (``Input/ControlFile.in`` and the WAMIT-format ``.1``, ``.3``);
- `write_wamit`: a WAMIT ``.1`` file.

Conventions: those of `HydroData` (docs/conventions.md). Each reader converts the format's
first-order excitation, where the file has it, to the package's: a wave of elevation
``a cos(omega t + p)`` at the reference point exerts ``Re(a e^{ip} X e^{i omega t})``, headings
the direction the waves travel to. A file without excitation reads as before
(``excitation = None``).

Rows where every coefficient is NaN are dropped with a warning (Capytaine returns
them in finite depth for k h below about 0.1).  A NaN or inf among finite values,
an asymmetric matrix or a malformed line raises ``ValueError`` naming the file, the
frequency and the element.  When a file carries no infinite-frequency added mass,
the readers estimate it by Ogilvie's relation and warn (see
`lossofload.radiation.estimate_added_mass_inf`).
"""
from __future__ import annotations

import math
import re
import warnings
from collections.abc import Sequence
from dataclasses import replace
from pathlib import Path

import numpy as np

from .._validate import finite_array, finite_scalar, text_of
from ..constants import GRAVITY
from ..dofs import DOF_INDEX, DOF_NAMES, dof_name
from ..errors import InputError
from ..radiation.hydrodata import HydroData, HydroDataWarning

# -- shared helpers of the readers -------------------------------------------------

def _assemble(source: str, omega: np.ndarray, a: np.ndarray, b: np.ndarray, *,
              a_inf: np.ndarray | None, a_zero: np.ndarray | None, dofs, rho, g, water_depth,
              reference_point, hydrostatic_stiffness=None, estimate_inf: bool = True,
              symmetry_rtol: float | None = None, excitation: np.ndarray | None = None,
              headings: np.ndarray | None = None, wave_point: Sequence[float] | np.ndarray = (0.0, 0.0)) -> HydroData:
    """Sort, drop all-NaN rows (warn), build, and estimate A_inf if missing (warn).

    ``excitation`` (n_omega, n_headings, n), in the package's convention but with its phase
    that of the wave at the plan position ``wave_point`` (the file's phase reference, in the
    reference point's axes): it is moved to the reference point's plan position
    (`HydroData.excitation_phase_shift`)."""
    omega = np.asarray(omega, dtype=float)
    order = np.argsort(omega, kind="stable")
    omega, a, b = omega[order], a[order], b[order]
    if excitation is not None:
        excitation = np.asarray(excitation, dtype=complex)[order]
    if np.any(np.diff(omega) == 0):
        k = int(np.nonzero(np.diff(omega) == 0)[0][0])
        raise InputError(f"{source}: frequency omega = {omega[k]:.6g} rad/s appears twice")
    empty = np.all(np.isnan(a), axis=(1, 2)) & np.all(np.isnan(b), axis=(1, 2))
    if np.any(empty):
        warnings.warn(f"{source}: dropped {int(empty.sum())} frequencies without data (all NaN): "
                      f"omega = {', '.join(f'{w:.4g}' for w in omega[empty])} rad/s",
                      HydroDataWarning, stacklevel=3)
        omega, a, b = omega[~empty], a[~empty], b[~empty]
        if excitation is not None:
            excitation = excitation[~empty]
    hydro = HydroData(omega=omega, added_mass=a, radiation_damping=b, added_mass_inf=a_inf,
                      added_mass_zero=a_zero, dofs=tuple(dofs), rho=float(rho), g=float(g),
                      water_depth=float(water_depth), reference_point=reference_point,
                      hydrostatic_stiffness=hydrostatic_stiffness, source=source,
                      symmetry_rtol=symmetry_rtol, excitation=excitation, headings=headings)
    if hydro.excitation is not None:
        shift = hydro.reference_point[:2] - np.asarray(wave_point, dtype=float)
        if np.any(shift):
            hydro.excitation = hydro.excitation * hydro.excitation_phase_shift(shift)
    if hydro.added_mass_inf is None and estimate_inf:
        from ..radiation.retardation import estimate_added_mass_inf

        estimate = estimate_added_mass_inf(hydro)
        warnings.warn(f"{source}: no infinite-frequency added mass in the data; estimated by "
                      "Ogilvie's relation from A(omega) and B(omega)", HydroDataWarning, stacklevel=3)
        asymmetry = hydro._asymmetry  # of the data as read, before symmetrisation
        hydro = replace(hydro, added_mass_inf=estimate)
        hydro._asymmetry = asymmetry
    return hydro


def _as_float(token: str, source: str, line_no: int) -> float:
    try:
        return float(token.replace("D", "E").replace("d", "e"))
    except ValueError:
        raise InputError(f"{source}, line {line_no}: {token!r} is not a number") from None


# -- Capytaine ---------------------------------------------------------------------

def _body_number(body) -> int:
    """A body of a multi-body file is its number, 1 for the first."""
    if isinstance(body, (bool, np.bool_)) or not isinstance(body, (int, np.integer)) or body < 1:
        raise InputError(f"body must be the number of a body in the file, 1, 2, ..., got {body!r}")
    return int(body)


def _positive(**values) -> list[float]:
    """Each of ``values`` as a finite positive float, or an InputError naming it (a
    negative rho would turn every coefficient's sign)."""
    return [finite_scalar(name, v, positive=True) for name, v in values.items()]


def _density(source: str, in_file: float | None, given: float | None) -> float:
    """The water density: the file's, or the one given where the file has none; never a guess."""
    if in_file is not None and given is not None and abs(in_file - given) > 1e-9 * in_file:
        raise InputError(f"{source}: rho = {given} given, but the dataset states rho = {in_file}")
    chosen = in_file if in_file is not None else given
    if chosen is None:
        raise InputError(f"{source}: the dataset states no water density rho: pass rho= (e.g. 1025 for sea water)")
    value = float(chosen)
    if not (np.isfinite(value) and value > 0):
        raise InputError(f"{source}: rho = {value} is not a positive density")
    return value


def read_capytaine(data, *, body: str | None = None, reference_point: Sequence[float] | None = None,
                   rho: float | None = None, estimate_inf: bool = True,
                   symmetry_rtol: float | None = None) -> HydroData:
    """Read a Capytaine dataset (`xarray.Dataset`) or a NetCDF file it wrote.

    Handles Capytaine 2.x/3.x output: dims ``(omega, influenced_dof, radiating_dof)``;
    complex variables split along a ``complex`` dimension (the excitation, converted to
    the package's convention by `_capytaine_excitation`: X = conj(F)); DOF coordinates as
    strings or bytes; all-NaN rows (dropped
    with a warning); rows at omega = inf (A_inf) and omega = 0 (A_0). The rho, g,
    water depth and rotation centre come from the dataset's coordinates. Only
    rigid-body DOFs of one body are read; when the radiating DOFs are a subset of
    the influenced ones, the square block of the radiating DOFs is kept.

    A multi-body file names its DOFs ``<body>__<dof>`` (Capytaine's joined bodies, e.g.
    ``float__Heave``): ``body`` picks one (the error lists them); its own block is read,
    so the coupling with the other bodies' motions is left out (they are taken as held).
    Wave headings (``wave_direction``) do not enter radiation coefficients: several are
    fine, and a heading dimension of A or B is accepted when the values agree along it.
    ``rho``: only when the dataset has none (Capytaine always writes it); never guessed.
    ``reference_point``: the point the file's moments are about, in body axes; by default
    Capytaine's ``rotation_center`` coordinate (in the mesh's frame). A rotation centre
    only as an attribute is refused, and a dataset without one is read about (0, 0, 0)
    of the mesh with a warning; both messages say what to pass
    (`_capytaine_rotation_center`).

    Reading a NetCDF4 file (Capytaine's default) needs an HDF5 backend of xarray
    (``h5netcdf`` or ``netCDF4``); NetCDF3 files are read by lossofload's own reader. A
    truncated file is refused with its size and the size it should have
    (`lossofload.io.netcdf.open_netcdf`).
    """
    import xarray as xr

    if isinstance(data, (str, Path)):
        source = Path(data).name
        if not Path(data).is_file():
            raise InputError(f"Capytaine file {data} " + ("is a folder" if Path(data).is_dir() else "not found"))
        from .netcdf import open_netcdf

        try:  # NetCDF3 by lossofload's reader, NetCDF4 by the HDF5 backend installed; sizes checked
            ds = open_netcdf(data)
        except InputError:
            raise
        except OSError as exc:  # HDF5 and NetCDF libraries raise OSError on a file that is not theirs
            raise InputError(f"Capytaine file {data} cannot be read as NetCDF ({type(exc).__name__}: {exc}): is it "
                             "the right file?") from None
        except (ValueError, ImportError) as exc:
            raise InputError(f"{source}: xarray cannot open it ({exc}). Capytaine writes NetCDF4 (HDF5) "
                             "by default; reading that needs an HDF5 backend: pip install 'h5netcdf[h5py]' "
                             "(or netCDF4)") from exc
    elif isinstance(data, xr.Dataset):
        source = data.attrs.get("source", "<capytaine dataset>")
        ds = data
    else:
        raise TypeError(f"read_capytaine takes a path or an xarray.Dataset, not {type(data).__name__}")
    for name in ("added_mass", "radiation_damping"):
        if name not in ds:
            raise InputError(f"{source}: no variable {name!r}; is this a Capytaine radiation dataset?")
    if "omega" not in ds.dims:
        if "omega" in ds.coords and ds["omega"].ndim == 1:
            ds = ds.swap_dims({ds["omega"].dims[0]: "omega"})
        else:
            raise InputError(f"{source}: no 'omega' coordinate")
    # Scalar parameters: one value each (select beforehand otherwise).
    extra = {}
    for name in ("rho", "g", "water_depth", "forward_speed"):
        if name in ds.coords or name in ds:
            values = np.atleast_1d(np.asarray(ds[name].values, dtype=float))
            if np.unique(values).size != 1:
                raise InputError(f"{source}: several values of {name} ({values}); select one first, "
                                 f"e.g. ds.sel({name}={values[0]})")
            extra[name] = float(values.ravel()[0])
    if extra.get("forward_speed", 0.0) != 0.0:
        raise InputError(f"{source}: forward speed {extra['forward_speed']} m/s; only zero speed is supported")
    a_da, b_da = ds["added_mass"], ds["radiation_damping"]
    for name, da in (("added_mass", a_da), ("radiation_damping", b_da)):
        if "complex" in da.dims:
            raise InputError(f"{source}: {name} has a 'complex' dimension; radiation coefficients are real")
    keep = {"omega", "influenced_dof", "radiating_dof"}
    headings = {"wave_direction", "theta"}
    for d in [d for d in a_da.dims if d not in keep]:
        if a_da.sizes[d] == 1:
            a_da, b_da = a_da.squeeze(d, drop=True), b_da.squeeze(d, drop=True)
            continue
        if d not in headings:
            raise InputError(f"{source}: dimension {d!r} has {a_da.sizes[d]} values; select one first")
        # radiation does not depend on the heading: the values must agree along it
        for name, da in (("added_mass", a_da), ("radiation_damping", b_da)):
            v = np.asarray(da.transpose(d, ...).values, dtype=float)
            spread = np.nanmax(np.abs(v - v[:1])) if v.size else 0.0
            if spread > 1e-9 * max(np.nanmax(np.abs(v)), 1e-300):
                raise InputError(f"{source}: {name} differs between the values of {d!r} (by {spread:.3g}); "
                                 "radiation coefficients do not depend on the wave heading: check the file")
        a_da, b_da = a_da.isel({d: 0}, drop=True), b_da.isel({d: 0}, drop=True)

    def names(coord):
        return [v.decode() if isinstance(v, bytes) else str(v) for v in np.asarray(ds[coord].values)]

    radiating, influenced = names("radiating_dof"), names("influenced_dof")
    # multi-body files: DOFs named <body>__<dof>
    bodies = sorted({n.split("__", 1)[0] for n in radiating + influenced if "__" in n})
    chosen: str | None = None
    if bodies:
        if body is None and len(bodies) > 1:
            raise InputError(f"{source}: the file holds the bodies {bodies}; pick one with body=")
        chosen = bodies[0] if body is None else body
        if chosen not in bodies:
            raise InputError(f"{source}: no body {chosen!r}; the file holds {bodies}")
        prefix = f"{chosen}__"
        r_keep = [k for k, n in enumerate(radiating) if n.startswith(prefix)]
        i_keep = [k for k, n in enumerate(influenced) if n.startswith(prefix)]
        a_da = a_da.isel(radiating_dof=r_keep, influenced_dof=i_keep)
        b_da = b_da.isel(radiating_dof=r_keep, influenced_dof=i_keep)
        radiating = [radiating[k][len(prefix):] for k in r_keep]
        influenced = [influenced[k][len(prefix):] for k in i_keep]
        source = f"{source} [body {chosen}]"
    elif body is not None:
        raise InputError(f"{source}: body={body!r} given, but the file's DOFs {radiating} name no bodies")
    dofs = sorted({dof_name(d) for d in radiating}, key=lambda d: DOF_INDEX[d.lower()])
    rad_pos = {dof_name(d): k for k, d in enumerate(radiating)}
    inf_pos = {dof_name(d): k for k, d in enumerate(influenced)}
    missing = [d for d in dofs if d not in inf_pos]
    if missing:
        raise InputError(f"{source}: radiating DOFs {missing} are not among the influenced DOFs {influenced}")
    ii = [inf_pos[d] for d in dofs]
    jj = [rad_pos[d] for d in dofs]
    a_da = a_da.transpose("omega", "influenced_dof", "radiating_dof")
    b_da = b_da.transpose("omega", "influenced_dof", "radiating_dof")
    a_all = np.asarray(a_da.values, dtype=float)[:, ii][:, :, jj]
    b_all = np.asarray(b_da.values, dtype=float)[:, ii][:, :, jj]
    omega = np.asarray(ds["omega"].values, dtype=float)

    a_inf = a_zero = None
    is_inf, is_zero = np.isinf(omega), omega == 0
    if np.any(is_inf):
        a_inf = a_all[np.nonzero(is_inf)[0][0]]
    if np.any(is_zero):
        a_zero = a_all[np.nonzero(is_zero)[0][0]]
    finite = ~(is_inf | is_zero)
    point: Sequence[float] | np.ndarray | None = reference_point
    # the excitation's phase is that of the wave at (0, 0) of the mesh (airy_waves.py): in the
    # mesh's frame when the point is its rotation centre, at the mesh shift in body axes otherwise
    wave_point = np.zeros(2)
    if point is None:
        point = _capytaine_rotation_center(ds, source, chosen, any(DOF_INDEX[d.lower()] >= 3 for d in dofs))
    else:
        wave_point = np.array([float(ds.attrs.get(f"mesh_{c}_shift", 0.0)) for c in "xy"])
    excitation, headings = _capytaine_excitation(ds, source, None if chosen is None else f"{chosen}__", dofs)
    return _assemble(source, omega[finite], a_all[finite], b_all[finite], a_inf=a_inf, a_zero=a_zero,
                     dofs=dofs, rho=_density(source, extra.get("rho"), rho), g=extra.get("g", GRAVITY),
                     water_depth=extra.get("water_depth", math.inf), reference_point=point,
                     estimate_inf=estimate_inf, symmetry_rtol=symmetry_rtol,
                     excitation=None if excitation is None else excitation[finite], headings=headings,
                     wave_point=wave_point)


def _capytaine_excitation(ds, source: str, prefix: str | None, dofs: list[str]):
    """The excitation of a Capytaine dataset in the package's convention, (n_omega of the
    dataset, n_headings, n_dofs), and its headings; (None, None) when it has none.

    ``excitation_force``, else ``Froude_Krylov_force + diffraction_force``; complex values, or
    split along a ``complex`` dimension (``re``, ``im``; Capytaine's
    ``separate_complex_values``) wherever it stands. Capytaine's phasors are
    ``x(t) = Re(X e^{-i omega t})`` and its incident wave ``Phi_0 = -i g/omega e^{kz}
    e^{ik(x cos beta + y sin beta)}`` (bem/airy_waves.py), of elevation ``cos(omega t)`` at
    (0, 0) travelling towards ``wave_direction`` (docs/user_manual/conventions.rst): the
    package's X is the complex conjugate."""
    if "excitation_force" in ds:
        name, da = "excitation_force", ds["excitation_force"]
    elif "Froude_Krylov_force" in ds and "diffraction_force" in ds:
        name, da = "Froude_Krylov_force + diffraction_force", ds["Froude_Krylov_force"] + ds["diffraction_force"]
    else:
        return None, None
    if "complex" in da.dims:
        parts = [v.decode() if isinstance(v, bytes) else str(v) for v in np.asarray(da["complex"].values)]
        if sorted(parts) != ["im", "re"]:
            raise InputError(f"{source}: {name} has a 'complex' dimension with {parts}, not ['re', 'im']")
        da = da.isel(complex=parts.index("re"), drop=True) + 1j * da.isel(complex=parts.index("im"), drop=True)
    if "wave_direction" not in da.dims:
        if "wave_direction" not in da.coords:
            raise InputError(f"{source}: {name} has no wave_direction: the headings are unknown")
        da = da.expand_dims("wave_direction")
    keep = ("omega", "wave_direction", "influenced_dof")
    for d in [d for d in da.dims if d not in keep]:
        if da.sizes[d] != 1:
            raise InputError(f"{source}: {name} has a dimension {d!r} of {da.sizes[d]} values; select one first")
        da = da.squeeze(d, drop=True)
    names = [v.decode() if isinstance(v, bytes) else str(v) for v in np.asarray(da["influenced_dof"].values)]
    if prefix is not None:
        names = [n[len(prefix):] if n.startswith(prefix) else f"<other body> {n}" for n in names]
    pos = {}
    for k, n in enumerate(names):
        try:
            pos[dof_name(n)] = k
        except InputError:
            continue  # another body's DOF, or a generalised mode
    missing = [d for d in dofs if d not in pos]
    if missing:
        raise InputError(f"{source}: {name} lacks the DOFs {missing} of the radiation data")
    values = np.asarray(da.transpose(*keep).values)[:, :, [pos[d] for d in dofs]]
    headings = np.asarray(da["wave_direction"].values, dtype=float).reshape(-1)
    return np.conj(values.astype(complex)), headings


def _capytaine_rotation_center(ds, source: str, body: str | None, rotations: bool) -> np.ndarray:
    """The reference point of a Capytaine dataset given no ``reference_point=``: its
    ``rotation_center`` coordinate (Capytaine's, in the frame of the mesh it solved; of
    ``body`` in a multi-body file). A ``rotation_center`` that is only an attribute (not
    Capytaine's layout, its frame unknown) is refused; without either, (0, 0, 0) of the
    mesh's frame with a HydroDataWarning (only when there are rotational DOFs, the only
    ones it matters for). The messages give the point to pass, in body axes, with the
    dataset's ``mesh_x_shift`` .. ``mesh_z_shift`` attributes (hull = mesh + shift) added
    where it has them."""
    shift = np.array([float(ds.attrs.get(f"mesh_{c}_shift", 0.0)) for c in "xyz"])
    shifted = [f"mesh_{c}_shift = {v:g}" for c, v in zip("xyz", shift) if f"mesh_{c}_shift" in ds.attrs]

    def advice(point: np.ndarray) -> str:
        if shifted:
            return (f"reference_point={tuple(float(v) for v in point + shift)} if the dataset's "
                    f"{', '.join(shifted)} are the shift from the mesh's frame to the body axes")
        return f"reference_point={tuple(float(v) for v in point)} if the body axes are the mesh's"

    if "rotation_center" in ds.coords or "rotation_center" in ds.data_vars:
        rc = ds["rotation_center"]
        if "body" in rc.dims:
            names = [v.decode() if isinstance(v, bytes) else str(v) for v in np.asarray(rc["body"].values)]
            if body not in names:
                raise InputError(f"{source}: rotation_center is given for the bodies {names}, not for "
                                 f"{body!r}: pass reference_point= (body axes)")
            rc = rc.isel(body=names.index(body))
        values = np.asarray(rc.values, dtype=float)
        if values.shape != (3,) or not np.all(np.isfinite(values)):
            raise InputError(f"{source}: rotation_center is not one point (x, y, z) but {values.tolist()}: "
                             "pass reference_point= (body axes)")
        return values
    if "rotation_center" in ds.attrs:
        values = np.asarray(ds.attrs["rotation_center"], dtype=float).ravel()
        if values.shape != (3,):
            raise InputError(f"{source}: the attribute rotation_center = {values.tolist()} is not one point "
                             "(x, y, z): pass reference_point= (body axes)")
        raise InputError(f"{source}: no reference_point given, and the dataset states its rotation centre only "
                         f"as an attribute, rotation_center = {tuple(float(v) for v in values)}, in the frame of "
                         "the mesh it was computed on (not as Capytaine's rotation_center coordinate): pass "
                         f"reference_point= that point in body axes, e.g. {advice(values)}")
    if rotations:
        warnings.warn(f"{source}: no rotation_center in the dataset; the reference point is taken as (0, 0, 0) "
                      "in the frame of the mesh. Pass reference_point= the point the moments were taken about, in "
                      f"body axes (for (0, 0, 0) of the mesh: {advice(np.zeros(3))})", HydroDataWarning, stacklevel=3)
    return np.zeros(3)


# -- WAMIT -------------------------------------------------------------------------

def _wamit_k(i: int, j: int) -> int:
    """Exponent of the length scale in WAMIT's normalisation of A and B (and C + ...)."""
    return 3 + (i >= 3) + (j >= 3)


def read_wamit_hst(path, *, rho: float, g: float = GRAVITY, ulen: float = 1.0, body: int = 1) -> np.ndarray:
    """The 6x6 hydrostatic stiffness from a WAMIT ``.hst`` file (``I J Cbar`` lines).

    ``C = Cbar rho g L^k`` with k = 2 (two translations), 3 (mixed), 4 (two rotations).
    """
    _body_number(body)
    rho, g, ulen = _positive(rho=rho, g=g, ulen=ulen)
    path = Path(path)
    c = np.zeros((6, 6))
    for line_no, line in enumerate(text_of(path, "WAMIT .hst file").splitlines(), start=1):
        tokens = line.split()
        if not tokens:
            continue
        try:
            first = int(tokens[0])
        except ValueError:
            continue  # a header line
        if len(tokens) != 3:
            raise InputError(f"{path.name}, line {line_no}: expected 'I J C', got {line.strip()!r}")
        i, j = first, int(tokens[1])
        i0, j0 = i - 1 - 6 * (body - 1), j - 1 - 6 * (body - 1)
        if not (0 <= i0 < 6 and 0 <= j0 < 6):
            continue  # another body
        value = _as_float(tokens[2], path.name, line_no)
        if not math.isfinite(value):
            raise InputError(f"{path.name}, line {line_no}: stiffness ({i}, {j}) is not finite")
        c[i0, j0] = value * rho * g * ulen ** (_wamit_k(i0, j0) - 1)
    return c


#: The parsed lines of a ``.1`` file: finite records {X: {(i, j): (Abar, Bbar)}}, limit
#: records {X: {(i, j): Abar}} (X <= 0) and the 0-based modes that occur.
_WamitLines = tuple[dict[float, dict[tuple[int, int], tuple[float, float]]],
                    dict[float, dict[tuple[int, int], float]], set[int]]


def _parse_wamit_1(path: Path, source: str, body: int) -> _WamitLines:
    """The lines ``X I J Abar [Bbar]`` of a ``.1`` file, X as written: finite records
    (X > 0, with Bbar) and limit records (X <= 0, Abar only, keyed by X), 0-based mode
    indices of `body`, and the set of modes that occur. Lines that do not start with a
    number are headers."""
    records: dict[float, dict[tuple[int, int], tuple[float, float]]] = {}
    limits: dict[float, dict[tuple[int, int], float]] = {}
    used: set[int] = set()
    for line_no, line in enumerate(text_of(path, "WAMIT .1 file").splitlines(), start=1):
        tokens = line.split()
        if not tokens:
            continue
        try:
            x = float(tokens[0].replace("D", "E"))
        except ValueError:
            continue  # header
        if len(tokens) not in (4, 5):
            raise InputError(f"{source}, line {line_no}: expected 'PER I J A [B]', got {line.strip()!r}")
        try:
            i, j = int(tokens[1]), int(tokens[2])
        except ValueError:
            raise InputError(f"{source}, line {line_no}: mode indices {tokens[1]!r}, {tokens[2]!r} "
                             "are not integers") from None
        i0, j0 = i - 1 - 6 * (body - 1), j - 1 - 6 * (body - 1)
        if i < 1 or j < 1:
            raise InputError(f"{source}, line {line_no}: mode indices must be >= 1, got ({i}, {j})")
        if not (0 <= i0 < 6 and 0 <= j0 < 6):
            continue  # another body, or a body-body coupling
        abar = _as_float(tokens[3], source, line_no)
        if not math.isfinite(x):
            raise InputError(f"{source}, line {line_no}: period {tokens[0]!r} is not finite")
        if x <= 0:
            limits.setdefault(x, {})[(i0, j0)] = abar
            used.update((i0, j0))
            continue
        if len(tokens) != 5:
            raise InputError(f"{source}, line {line_no}: period {x} s has no damping value")
        bbar = _as_float(tokens[4], source, line_no)
        records.setdefault(x, {})[(i0, j0)] = (abar, bbar)
        used.update((i0, j0))
    if not records:
        raise InputError(f"{source}: no finite-period lines (PER I J A B) found")
    return records, limits, used


#: The lines ``X BETA I Mod Pha Re Im`` of a ``.3`` file: {(X, BETA [deg], 0-based mode): Re + i Im}.
_Wamit3Lines = dict[tuple[float, float, int], complex]


def _parse_wamit_3(path: Path, source: str, body: int) -> _Wamit3Lines:
    """The lines ``X BETA I Mod Pha Re Im`` of a ``.3`` file (modes of `body`), as ``Re + i Im``;
    ``Mod e^{i Pha}`` (Pha in degrees) must agree with it (to 1e-3 of Mod, the precision the
    writers print Pha with), otherwise the line's phase convention is not the one read here.
    Lines that do not start with a number are headers."""
    out: _Wamit3Lines = {}
    peak = 0.0
    checks = []
    for line_no, line in enumerate(text_of(path, "WAMIT .3 file").splitlines(), start=1):
        tokens = line.split()
        if not tokens or not _is_number(tokens[0]):
            continue
        if len(tokens) != 7:
            raise InputError(f"{source}, line {line_no}: expected 'PER BETA I Mod Pha Re Im', got {line.strip()!r}")
        try:
            mode = int(tokens[2])
        except ValueError:
            raise InputError(f"{source}, line {line_no}: mode index {tokens[2]!r} is not an integer") from None
        x, beta, mod, pha, re_, im_ = (_as_float(t, source, line_no) for t in (*tokens[:2], *tokens[3:]))
        if not all(math.isfinite(v) for v in (x, beta, mod, pha, re_, im_)):
            raise InputError(f"{source}, line {line_no}: a value is not finite: {line.strip()!r}")
        i0 = mode - 1 - 6 * (body - 1)
        if mode < 1:
            raise InputError(f"{source}, line {line_no}: mode indices must be >= 1, got {mode}")
        if not 0 <= i0 < 6:
            continue  # another body
        key = (x, beta, i0)
        if key in out:
            raise InputError(f"{source}, line {line_no}: period/frequency {x:g}, heading {beta:g} deg, mode {mode} "
                             "appears twice")
        out[key] = complex(re_, im_)
        peak = max(peak, mod)
        checks.append((line_no, mod, pha, complex(re_, im_)))
    for line_no, mod, pha, value in checks:
        polar = mod * complex(math.cos(math.radians(pha)), math.sin(math.radians(pha)))
        if abs(polar - value) > 1e-3 * mod + 1e-9 * peak:
            raise InputError(f"{source}, line {line_no}: Mod e^(i Pha) = {mod:g} e^(i {pha:g} deg) is not Re + i Im = "
                             f"{value.real:g} + {value.imag:g} i: the file's phase is not the angle of (Re, Im) "
                             "(a phase lag, or a damaged file?)")
    if not out:
        raise InputError(f"{source}: no lines 'PER BETA I Mod Pha Re Im' found")
    return out


def _wamit_excitation(source: str, lines: _Wamit3Lines, labels: list[float], index: list[int], *, scale,
                      conjugate: bool) -> tuple[np.ndarray, np.ndarray]:
    """The excitation (len(labels), n_headings, len(index)) from `_parse_wamit_3` lines:
    ``X = value * scale(mode)`` (conjugated where the file is in exp(-i omega t)), and the
    headings [rad]. Every frequency of the ``.1`` and every mode, for every heading, must be
    there (a missing one is not taken as zero)."""
    betas = sorted({beta for _, beta, _ in lines})
    # the two files print the first column each with its own digits: match to 1e-5
    written = np.array(labels, dtype=float)
    match: dict[float, float] = {}
    extra = []
    for x in sorted({x for x, _, _ in lines}):
        k = int(np.argmin(np.abs(written - x)))
        if abs(written[k] - x) <= 1e-5 * abs(x):
            match[x] = labels[k]
        else:
            extra.append(x)
    lines = {(match[x], beta, i0): v for (x, beta, i0), v in lines.items() if x in match}
    found = set(match.values())
    missing = [x for x in labels if x not in found]
    if missing or extra:
        listed = ([f"missing {_list(np.array(missing))}"] if missing else []) + (
            [f"not in the .1: {_list(np.array(extra))}"] if extra else [])
        raise InputError(f"{source}: its frequencies (first column) are not those of the .1 file: "
                         + "; ".join(listed))
    out = np.zeros((len(labels), len(betas), len(index)), dtype=complex)
    for m, x in enumerate(labels):
        for b, beta in enumerate(betas):
            for n, i0 in enumerate(index):
                value = lines.get((x, beta, i0))
                if value is None:
                    raise InputError(f"{source}: no line for period/frequency {x:g}, heading {beta:g} deg, mode "
                                     f"{i0 + 1} ({DOF_NAMES[i0]}), a DOF of the .1 file: pass excitation=False to "
                                     "read without the excitation")
                out[m, b, n] = (value.conjugate() if conjugate else value) * scale(i0)
    return out, np.radians(np.array(betas))


def _wamit_hydro(source: str, parsed: _WamitLines, omega_of, limit_kind, *, rho: float, g: float, ulen: float,
                 water_depth: float, reference_point, stiffness6, estimate_inf: bool,
                 symmetry_rtol: float | None, exc3: tuple[str, _Wamit3Lines] | None = None,
                 exc_conjugate: bool = False, wave_point: Sequence[float] | np.ndarray = (0.0, 0.0)) -> HydroData:
    """HydroData from parsed ``.1`` lines: ``omega_of(X)`` the circular frequency of a finite
    record, ``limit_kind(X)`` "zero" or "inf" for a limit record.
    ``A = Abar rho L^k``, ``B = Bbar rho L^k omega`` (k = `_wamit_k`); the ``.3`` lines `exc3`
    (its name, its lines) ``X = Xbar rho g L^m``, m = 2 for forces, 3 for moments."""
    records, limits, used = parsed
    index = sorted(used)
    pos = {k: n for n, k in enumerate(index)}
    n = len(index)
    labels = sorted(records)
    omega = np.array([omega_of(x) for x in labels], dtype=float)
    a = np.zeros((len(labels), n, n))
    b = np.zeros((len(labels), n, n))
    for m, x in enumerate(labels):
        for (i0, j0), (abar, bbar) in records[x].items():
            scale = rho * ulen ** _wamit_k(i0, j0)
            a[m, pos[i0], pos[j0]] = abar * scale
            b[m, pos[i0], pos[j0]] = bbar * scale * omega[m]
    # A literal 'nan' in some elements of a row is an error (HydroData checks);
    # a row that is NaN throughout is dropped as in Capytaine data.
    a_lim: dict[str, np.ndarray] = {}
    for x, entries in limits.items():
        lim = a_lim.setdefault(limit_kind(x), np.zeros((n, n)))
        for (i0, j0), abar in entries.items():
            lim[pos[i0], pos[j0]] = abar * rho * ulen ** _wamit_k(i0, j0)
    stiffness = None if stiffness6 is None else stiffness6[np.ix_(index, index)]
    excitation = headings = None
    if exc3 is not None:
        excitation, headings = _wamit_excitation(exc3[0], exc3[1], labels, index, conjugate=exc_conjugate,
                                                 scale=lambda i0: rho * g * ulen ** (2 + (i0 >= 3)))
    return _assemble(source, omega, a, b, a_inf=a_lim.get("inf"), a_zero=a_lim.get("zero"),
                     dofs=[DOF_NAMES[k] for k in index], rho=rho, g=g, water_depth=water_depth,
                     reference_point=reference_point, hydrostatic_stiffness=stiffness,
                     estimate_inf=estimate_inf, symmetry_rtol=symmetry_rtol, excitation=excitation,
                     headings=headings, wave_point=wave_point)


def read_wamit(path, *, rho: float, reference_point: Sequence[float], g: float = GRAVITY, ulen: float = 1.0,
               water_depth: float = math.inf,
               hst=None, body: int = 1, hams_limits: bool | None = None,
               estimate_inf: bool = True, symmetry_rtol: float | None = None, excitation=None,
               wave_point: Sequence[float] = (0.0, 0.0)) -> HydroData:
    """Read a WAMIT ``.1`` file: lines ``PER I J Abar [Bbar]``.

    ``A = Abar rho L^k``, ``B = Bbar rho L^k omega`` with omega = 2 pi / PER, k = 3, 4, 5
    for two translations, one of each, two rotations; ``ulen`` is WAMIT's length scale
    ULEN. ``PER < 0`` is zero frequency, ``PER = 0`` infinite frequency (both carry
    Abar only). Missing lines are zeros; periods may come in any order; lines that do
    not start with a number are skipped as headers. The DOFs are those that occur in
    the file. The file does not state rho, the depth or the reference point (WAMIT's
    body origin): pass them. ``hst``: path of a ``.hst`` file to read alongside.

    Mode order: ``I`` is the mode of the force (the influenced DOF), ``J`` the mode of
    the motion (the radiating DOF): WAMIT User Manual (v7.4) Sec. 3.2 defines
    ``A_ij - (i/omega) B_ij = rho  int_Sb n_i phi_j dS`` with phi_j the radiation potential
    of unit motion in mode j and n_i the generalized normal of mode i, and Sec. 5.2 lists
    the .1 line as ``PER I J Abar(I,J) Bbar(I,J)``. So line ``I J`` fills
    ``added_mass[:, I, J]`` = ``[influenced, radiating]`` (docs/conventions.md); where the
    two orders differ, the symmetrisation warning quotes element (I, J) as that line.

    ``hams_limits`` (removed): HAMS labels the limit rows by its output frequency type
    (zero frequency 0 and infinite -1 for wave numbers and frequencies, but -1 and 0,
    as WAMIT, for periods and wave lengths), which this file alone does not state.
    Use `read_hams` on the HAMS case folder, which reads the type from ControlFile.in.

    Excitation: ``excitation`` the ``.3`` file (default: the ``.3`` beside the ``.1``, if there
    is one; False: none), lines ``PER BETA I Mod Pha Re Im`` (WAMIT User Manual Sec. 5.3;
    PER as in the ``.1``, BETA the heading in degrees, Pha in degrees, ``Mod e^{i Pha} = Re
    + i Im`` is checked), ``X = (Re + i Im) rho g ULEN^m``, m = 2 for forces and 3 for moments.
    WAMIT's phasors are ``Re(X e^{+i omega t})`` and its incident potential ``i g A/omega
    e^{kz} e^{-ik(x cos beta + y sin beta)}`` (WAMIT Manual v7.2 eq. 15.4, as Capytaine's
    docs/user_manual/conventions.rst quotes it), of elevation ``A cos(omega t)`` at the origin,
    travelling towards beta: the package's convention, so X is taken as it is. The phase is
    that of the wave at ``wave_point`` (x, y) of the body axes, default the origin (WAMIT's
    global origin; with XBODY != 0 the body origin is elsewhere: pass that point), and is moved
    to the reference point. ``body`` picks the modes ``6 (body - 1) + 1 .. 6`` here too.
    """
    _body_number(body)
    rho, g, ulen = _positive(rho=rho, g=g, ulen=ulen)
    finite_array("reference_point", reference_point, (3,))
    wave_xy = finite_array("wave_point", wave_point, (2,))
    if hams_limits is not None:
        raise InputError("read_wamit(hams_limits=...) was removed: it swapped the zero- and infinite-frequency "
                         "rows, which is wrong for HAMS output in periods or wave lengths. Read HAMS output with "
                         "read_hams(case_folder, rho=..., reference_point=...), which takes the meaning of the "
                         "first column (and of the limit rows) from Input/ControlFile.in")
    path = Path(path)
    source = path.name
    parsed = _parse_wamit_1(path, source, body)
    stiffness6 = None if hst is None else read_wamit_hst(hst, rho=rho, g=g, ulen=ulen, body=body)
    exc3 = None
    if excitation is None:
        beside = path.with_suffix(".3")
        excitation = beside if beside.is_file() else False
    if excitation is not False:
        exc_path = Path(excitation)
        if not exc_path.is_file():
            raise InputError(f"{exc_path}: no such WAMIT .3 file (excitation=)")
        exc3 = (exc_path.name, _parse_wamit_3(exc_path, exc_path.name, body))
    return _wamit_hydro(source, parsed, lambda per: 2.0 * np.pi / per,
                        lambda per: "zero" if per < 0 else "inf", rho=rho, g=g, ulen=ulen,
                        water_depth=water_depth, reference_point=reference_point, stiffness6=stiffness6,
                        estimate_inf=estimate_inf, symmetry_rtol=symmetry_rtol, exc3=exc3,
                        wave_point=wave_xy)


# -- HAMS --------------------------------------------------------------------------

#: HAMS's frequency types (Input_frequency_type, Output_frequency_type of ControlFile.in).
HAMS_FREQUENCY_TYPES = {1: "deep-water wave number omega^2/g [1/m]", 2: "finite-depth wave number k [1/m]",
                        3: "circular frequency omega [rad/s]", 4: "period T [s]", 5: "wave length 2 pi/k [m]"}
#: HAMS's built-in gravity (Const_mod, WavDynMods.f90), used for its wave numbers.
HAMS_GRAVITY = 9.80665
_HAMS_RESULTS = ("Buoy.1", "AmssDamp.1")  # the .1 file's name in current and older HAMS


def _hams_omega(values, kind: int, depth: float, g: float, source: str) -> np.ndarray:
    """Circular frequency from HAMS's frequency type `kind` (dispersion omega^2 = g k tanh(k h))."""
    x = np.asarray(values, dtype=float)
    if kind == 1:
        return np.sqrt(g * x)
    if kind == 3:
        return x
    if kind == 4:
        return 2.0 * np.pi / x
    if kind in (2, 5):
        k = x if kind == 2 else 2.0 * np.pi / x
        return np.sqrt(g * k * (np.tanh(k * depth) if math.isfinite(depth) else 1.0))
    raise InputError(f"{source}: frequency type {kind} is not one of HAMS's "
                     + "; ".join(f"{c}: {d}" for c, d in HAMS_FREQUENCY_TYPES.items()))


def _all_numbers(tokens: list[str]) -> bool:
    try:
        for t in tokens:
            float(t.replace("D", "E").replace("d", "e"))
    except ValueError:
        return False
    return True


def _hams_control(path: Path) -> dict:
    """The entries of ControlFile.in that the radiation data depend on, by their keys
    (Waterdepth, 0_inf_frequency_limits, Input/Output_frequency_type, Number_of_frequencies
    and the list or Minimum_frequency_Wmin/Frequency_step that follows, Number_of_headings
    and its list, Reference_body_center, Reference_body_length)."""
    source = f"{path.parent.name}/{path.name}"
    out: dict = {}
    pending: tuple[str, int] | None = None  # a list of values still being read
    for line_no, line in enumerate(text_of(path, "HAMS control file").splitlines(), start=1):
        tokens = line.split()
        if not tokens:
            continue
        if "End HAMS Control file" in line:
            break
        if pending is not None and _all_numbers(tokens):
            name, count = pending
            out.setdefault(name, []).extend(_as_float(t, source, line_no) for t in tokens)
            if len(out[name]) >= count:
                pending = None
            continue
        pending = None
        key = tokens[0]
        values = [_as_float(t, source, line_no) for t in tokens[1:4] if _all_numbers([t])]
        if not values or key.startswith("#"):
            continue
        if key == "Waterdepth":
            out["depth"] = values[0]
        elif key in ("0_inf_frequency_limits", "Input_frequency_type", "Output_frequency_type",
                     "Number_of_frequencies", "Number_of_headings"):
            out[key] = int(values[0])
            if key in ("Number_of_frequencies", "Number_of_headings") and out[key] > 0:
                pending = ("frequencies" if key == "Number_of_frequencies" else "headings", out[key])
        elif key == "Minimum_frequency_Wmin":
            out["first"] = values[0]
        elif key == "Frequency_step":
            out["step"] = values[0]
        elif key == "Reference_body_center" and len(values) == 3:
            out["center"] = values
        elif key == "Reference_body_length":
            out["length"] = values[0]
    n = out.get("Number_of_frequencies")
    if n is not None and n < 0 and "first" in out and "step" in out:
        out["frequencies"] = [out["first"] + m * out["step"] for m in range(-n)]
    return out


def _hams_wave_point(folder: Path, source: str) -> np.ndarray:
    """The point HAMS measures the incident wave at (XW of PatclVelct.f90 VINP), as HAMS prints it
    in the header of its HydroStar-format files (``Ref.pt incident wave : ( x y)``); without one,
    (0, 0) with a HydroDataWarning."""
    for rao in sorted((folder / "Output" / "Hydrostar_format").glob("Excitation_*.rao")):
        for line in text_of(rao, "HAMS HydroStar-format file").splitlines()[:40]:
            if "Ref.pt incident wave" in line:
                numbers = re.findall(r"[-+]?\d*\.?\d+(?:[EeDd][-+]?\d+)?", line.split(":", 1)[-1])
                if len(numbers) >= 2:
                    return np.array([_as_float(t, rao.name, 0) for t in numbers[:2]])
    warnings.warn(f"{source}: the excitation's phase is taken as that of the wave at (0, 0) of the mesh axes: "
                  "no Output/Hydrostar_format/Excitation_*.rao states HAMS's 'Ref.pt incident wave'. Pass "
                  "wave_point=(x, y) if HAMS measured the wave elsewhere", HydroDataWarning, stacklevel=3)
    return np.zeros(2)


def read_hams(case_folder, *, rho: float, reference_point: Sequence[float], g: float = HAMS_GRAVITY,
              body: int = 1, estimate_inf: bool = True, symmetry_rtol: float | None = None,
              excitation: bool = True, wave_point: Sequence[float] | None = None) -> HydroData:
    """Read the radiation coefficients of a HAMS run from its case folder.

    Reads ``Input/ControlFile.in`` and the WAMIT-format ``Output/Wamit_format/Buoy.1``
    (``AmssDamp.1`` in older HAMS). What was learnt from HAMS's sources (Yingyi Liu,
    github.com/YingyiLiu/HAMS, SourceCode/ and CertTest/, Apache-2.0; read, not copied):

    - ControlFile.in (read by InputFiles.f90 ReadOpenFiles): ``Waterdepth`` (<= 0 deep
      water), ``0_inf_frequency_limits`` (1: two extra rows, zero and infinite frequency,
      before the list), ``Input_frequency_type`` and ``Output_frequency_type``,
      ``Number_of_frequencies`` (> 0: a list follows; < 0: ``Minimum_frequency_Wmin`` and
      ``Frequency_step``), ``Number_of_headings`` (same), ``Reference_body_center``,
      ``Reference_body_length``. The frequency types (ImplementSubs.f90
      CalWaveProperts, listed at the end of the CertTest control files) are
      1: deep-water wave number omega^2/g; 2: finite-depth wave number k, with
      omega^2 = g k tanh(k h); 3: omega [rad/s]; 4: period [s]; 5: wave length 2 pi/k [m].
    - The first column of the ``.1`` file is the frequency in the *output* type
      (PotentWavForce.f90 RFORCE writes OUFR). The limit rows carry A only and are
      labelled by that type's value of the limit: types 1-3 write zero frequency as 0
      and infinite frequency as -1; types 4-5 (period, wave length) write zero
      frequency as -1 and infinite frequency as 0, as WAMIT does.
    - HAMS writes ``Abar = A / rho`` and ``Bbar = B / (rho omega)`` with no length scale
      (``Reference_body_length`` is not applied), its own rho cancelling; the rows
      are ``I J`` = (force mode, motion mode), as WAMIT (see `read_wamit`). The wave
      numbers use HAMS's built-in g = 9.80665 m/s^2 (`HAMS_GRAVITY`), the default of ``g``.

    Headings do not enter radiation coefficients. The frequencies of the ``.1`` are
    checked against the list in ControlFile.in (converted by the *input* type): a
    different count or value is refused (a ``.1`` of another run). ``rho`` is not in
    the files: pass it. ``reference_point``: HAMS takes moments about
    ``Reference_body_center`` (mesh axes); pass that point in body axes; a different
    value gets a warning (right only if the mesh axes are not the body axes). ``body``:
    in a multi-body run, the body whose own 6x6 block is read (modes 6 (body-1) + 1..6).
    ``Buoy.hst`` is not read.

    Excitation (``excitation=False``: not read): ``Output/Wamit_format/Buoy.3`` beside ``Buoy.1``,
    lines ``X BETA I MOD PHS NREL NIMG`` written by PotentWavForce.f90 EFORCE (FORMAT(2ES14.6,
    I6,4ES14.6)): X the frequency in the output type as in the ``.1``, BETA in degrees, the
    heading the waves travel to (VINP in PatclVelct.f90: ``e^{ik((x-XW) cos beta + (y-YW) sin
    beta)}``). HAMS's phasors are ``Re(F e^{-i omega t})`` (SolveMotion.f90 solves
    ``(-omega^2 (M + A) - i omega B + C) xi = EXFC``), its incident potential is Capytaine's
    ``-i g A/omega Z(z) e^{ik...}`` divided by i (VINP), so its force EXFC is ``-i`` times the
    force for a wave of elevation ``A cos(omega t)`` at (XW, YW); EFORCE writes ``NREL + i NIMG
    = i EXFC / (rho g A)``, with no length scale: that force over ``rho g A``, in exp(-i omega
    t). Hence ``X = rho g conj(NREL + i NIMG)`` (the conjugate of a WAMIT ``.3`` by
    `read_wamit`; HAMS's CertTest cylinder shows it: surge at heading 0 written at -90 deg, which
    is +90 deg in WAMIT's and the package's convention, the crest of a long wave pushing
    forward a quarter period before it passes). Older HAMS (``ExcForce.3`` beside
    ``AmssDamp.1``) wrote ``-i conj(EXFC) / (rho g A)`` instead; that file is not read. The
    phase is that of the wave at XW, YW (``wave_point``; by default as HAMS prints it in its
    HydroStar-format headers, else (0, 0) with a warning), moved to the reference point.
    """
    _body_number(body)
    rho, g = _positive(rho=rho, g=g)
    finite_array("reference_point", reference_point, (3,))
    folder = Path(case_folder)
    if not folder.is_dir():
        raise InputError(f"{folder}: not a folder; read_hams takes the HAMS case folder (with Input/ and Output/)")
    control_path = folder / "Input" / "ControlFile.in"
    if not control_path.is_file():
        raise InputError(f"{folder}: no Input/ControlFile.in; is this a HAMS case folder?")
    candidates = [folder / "Output" / "Wamit_format" / name for name in _HAMS_RESULTS]
    found = [c for c in candidates if c.is_file()]
    if not found:
        raise InputError(f"{folder}: no HAMS result: looked for "
                         f"{', '.join(str(c.relative_to(folder)) for c in candidates)} (has HAMS run?)")
    path = found[0]
    control = _hams_control(control_path)
    csource = "Input/ControlFile.in"
    kind = control.get("Output_frequency_type")
    if kind is None:
        raise InputError(f"{folder.name}/{csource}: no Output_frequency_type line, so the unit of the first column "
                         f"of {path.name} is unknown (older HAMS wrote no such line): add it as HAMS does, "
                         "e.g. 'Output_frequency_type       3' for rad/s, and check it matches the run")
    if kind not in HAMS_FREQUENCY_TYPES:
        _hams_omega([], kind, math.inf, g, f"{folder.name}/{csource}: Output_frequency_type")
    if "depth" not in control:
        raise InputError(f"{folder.name}/{csource}: no Waterdepth line")
    depth = control["depth"] if control["depth"] > 0 else math.inf
    source = f"{folder.name}/{path.name}"
    parsed = _parse_wamit_1(path, source, body)
    records, limits, _ = parsed
    # the limits are labelled in the output type: 0 and -1 mean zero and infinite frequency
    # for wave numbers and frequencies (1-3), the other way round for periods and lengths (4-5)
    zero_label, inf_label = (0.0, -1.0) if kind <= 3 else (-1.0, 0.0)
    for x in limits:
        if x not in (zero_label, inf_label):
            raise InputError(f"{source}: a row labelled {x:g}; with Output_frequency_type = {kind} HAMS labels "
                             f"zero frequency {zero_label:g} and infinite frequency {inf_label:g}")
    omega = np.sort(_hams_omega(sorted(records), kind, depth, g, source))
    listed = control.get("frequencies")
    in_kind = control.get("Input_frequency_type")
    if listed is not None and in_kind is not None:
        expected = np.sort(_hams_omega(listed, in_kind, depth, g, f"{folder.name}/{csource}: Input_frequency_type"))
        if expected.size != omega.size or not np.allclose(expected, omega, rtol=1e-4, atol=0.0):
            raise InputError(f"{source}: its {omega.size} frequencies (omega = {_list(omega)} rad/s, read as "
                             f"{HAMS_FREQUENCY_TYPES[kind]}) are not the {expected.size} of {csource} "
                             f"(omega = {_list(expected)} rad/s): is the .1 file from another run, or "
                             "Output_frequency_type not the one it was written with?")
    center = control.get("center")
    if center is not None and not np.allclose(center, np.asarray(reference_point, dtype=float), rtol=0, atol=1e-9):
        warnings.warn(f"{source}: HAMS took moments about Reference_body_center = {tuple(center)} (mesh axes); "
                      f"reference_point = {tuple(float(v) for v in reference_point)} is used as that point in "
                      "body axes. Right only if the mesh axes are not the body axes; otherwise pass "
                      f"reference_point={tuple(center)}", HydroDataWarning, stacklevel=2)
    exc3 = None
    point = np.zeros(2)
    if excitation:
        buoy3 = path.with_suffix(".3")
        if path.name == "Buoy.1" and buoy3.is_file():
            exc3 = (f"{folder.name}/{buoy3.name}", _parse_wamit_3(buoy3, f"{folder.name}/{buoy3.name}", body))
            point = (_hams_wave_point(folder, source) if wave_point is None
                     else finite_array("wave_point", wave_point, (2,)))
        elif (path.parent / "ExcForce.3").is_file():
            warnings.warn(f"{source}: ExcForce.3 of an older HAMS is not read (its phase convention differs from "
                          "Buoy.3's); the data carry no excitation", HydroDataWarning, stacklevel=2)
    return _wamit_hydro(source, parsed, lambda x: float(_hams_omega([x], kind, depth, g, source)[0]),
                        lambda x: "zero" if x == zero_label else "inf", rho=rho, g=g, ulen=1.0,
                        water_depth=depth, reference_point=reference_point, stiffness6=None,
                        estimate_inf=estimate_inf, symmetry_rtol=symmetry_rtol, exc3=exc3, exc_conjugate=True,
                        wave_point=point if exc3 is not None else (0.0, 0.0))


def _list(values: np.ndarray, n: int = 6) -> str:
    shown = ", ".join(f"{v:.5g}" for v in values[:n])
    return shown + (", ..." if values.size > n else "")


def write_wamit(hydro: HydroData, path, *, ulen: float = 1.0, added_mass_zero=None) -> None:
    """Write A and B as a WAMIT ``.1`` file with both limits (PER = -1 and PER = 0).

    The zero-frequency A is `added_mass_zero` if given -- e.g. the limit of a fitted
    model, ``RadiationModel.added_mass_zero()``, where the BEM could not reach zero
    frequency (finite depth) -- else the data's own; without either, no PER = -1
    lines. The infinite-frequency line is always written (A_inf is required).
    Elements keep their (influenced, radiating) order as (I, J).
    """
    if hydro.added_mass_inf is None:
        raise InputError(f"{hydro.source}: no added_mass_inf to write")
    a_zero = hydro.added_mass_zero if added_mass_zero is None else np.asarray(added_mass_zero, dtype=float)
    idx = [DOF_INDEX[d.lower()] for d in hydro.dofs]
    lines = []

    def scale(i, j):
        return hydro.rho * ulen ** _wamit_k(idx[i], idx[j])

    n = hydro.n_dofs
    for label, matrix in ((-1.0, a_zero), (0.0, hydro.added_mass_inf)):
        if matrix is None:
            continue
        for i in range(n):
            for j in range(n):
                lines.append(f"{label:14.6e} {idx[i] + 1:5d} {idx[j] + 1:5d} {matrix[i, j] / scale(i, j):14.7e}")
    for m in np.argsort(2 * np.pi / hydro.omega):
        w = hydro.omega[m]
        for i in range(n):
            for j in range(n):
                s = scale(i, j)
                lines.append(f"{2 * np.pi / w:14.7e} {idx[i] + 1:5d} {idx[j] + 1:5d} "
                             f"{hydro.added_mass[m, i, j] / s:14.7e} "
                             f"{hydro.radiation_damping[m, i, j] / (s * w):14.7e}")
    Path(path).write_text("\n".join(lines) + "\n")


# -- Nemoh -------------------------------------------------------------------------

_ZONE_DOF = re.compile(r"dof\s*(\d+)", re.IGNORECASE)
_ZONE_BODY = re.compile(r"body\s*(\d+)", re.IGNORECASE)
_ZONE_POINTS = re.compile(r"\bI\s*=\s*(\d+)", re.IGNORECASE)


def _is_number(token: str) -> bool:
    try:
        float(token.replace("D", "E"))
    except ValueError:
        return False
    return True


def _nemoh_frequency_to_omega(variables_line: str | None, values: np.ndarray, source: str) -> np.ndarray:
    if variables_line is None:
        return values
    head = variables_line.split("=", 1)[-1].split('"')
    label = head[1] if len(head) > 1 else head[0]
    label = label.lower()
    if "rad/s" in label:
        return values
    if "hz" in label:
        return 2.0 * np.pi * values
    if label.strip().startswith("t") or "(s)" in label:
        return 2.0 * np.pi / values
    raise InputError(f"{source}: cannot tell the frequency unit from {variables_line.strip()!r}")


def _nemoh_cal_count(cal: Path) -> int | None:
    """The number of wave frequencies a Nemoh.cal asks for: the first number of the line
    after ``--- Load cases to be solved ---`` (Nemoh 2: ``n min max``), the second when
    that line has four (Nemoh 3: ``type n min max``); None when it has no such line."""
    lines = text_of(cal, "Nemoh.cal").splitlines()
    for k, line in enumerate(lines[:-1]):
        if line.lstrip().startswith("---") and "load case" in line.lower():
            tokens = lines[k + 1].split("!")[0].split()
            if len(tokens) in (3, 4) and all(_is_number(t) for t in tokens):
                return int(float(tokens[len(tokens) - 3]))
    return None


def _check_nemoh_count(path: Path, source: str, n_read: int, omega: np.ndarray, declared: list[int],
                       n_zones: int) -> None:
    """A file cut short at the end of a line reads without a fault: its count of frequencies
    is checked against the Nemoh.cal of its case folder (``results/..`` or beside it) when
    there is one; when neither it nor the zone lines (``I=``, checked by the reader) give a
    count, a HydroDataWarning says what was read."""
    folder = path.parent.parent if path.parent.name.lower() == "results" else path.parent
    cal = folder / "Nemoh.cal"
    asked = _nemoh_cal_count(cal) if cal.is_file() else None
    if asked is not None and asked != n_read:
        raise InputError(f"{source}: {n_read} frequencies in each zone, but {folder.name}/Nemoh.cal asks for "
                         f"{asked}: " + ("the file is cut short (or from another run)" if n_read < asked else
                                         "is it from another run?"))
    if asked is None and not declared:
        where = (f"{folder.name}/Nemoh.cal gives no number of wave frequencies" if cal.is_file()
                 else "no Nemoh.cal beside it")
        warnings.warn(f"{source}: read {n_read} frequencies, omega = {omega.min():.6g} .. {omega.max():.6g} rad/s, "
                      f"in {n_zones} zone(s). Neither the file (no I= on its zone lines) nor its case folder "
                      f"({where}) states how many there should be, so a file cut short at the end of a line "
                      "cannot be told from a whole one: check that this is the range you computed",
                      HydroDataWarning, stacklevel=3)


_FORCE_COLUMN = re.compile(r"abs\(F\s*(\d+)\s+(\d+)\s*\)", re.IGNORECASE)
_ZONE_BETA = re.compile(r"beta\s*=\s*([-+0-9.eEdD]+)\s*deg", re.IGNORECASE)


def _parse_nemoh_force(path: Path):
    """A Nemoh force file (``ExcitationForce.tec``, ``DiffractionForce.tec``, ``FKForce.tec``), as
    Common/Results.f90 SaveTResults writes it: ``VARIABLES="w (rad/s)"``, a line ``"abs(F b d)"
    "angle(F b d)"`` per force column (body b, DOF d), then one zone per heading
    (``Zone t="... - beta = X deg"``), each line ``w |F1| arg(F1) |F2| arg(F2) ...`` with the
    phase in radians; Capytaine's export writes ``...`` headers and a zone line ``angle=<rad>``.
    Returns (headings [rad], [(body, 0-based DOF)] or None, tables (heading, omega, 1 + 2 n))."""
    source = path.name
    columns: list[tuple[int, int]] = []
    headings: list[float] = []
    tables: list[list[list[float]]] = []
    for line_no, line in enumerate(text_of(path, "Nemoh force file").splitlines(), start=1):
        text = line.strip()
        if not text:
            continue
        tokens = text.split()
        if _is_number(tokens[0]):
            if not tables:
                raise InputError(f"{source}, line {line_no}: data before the first zone")
            values = [_as_float(t, source, line_no) for t in tokens]
            if len(values) < 3 or len(values) % 2 != 1:
                raise InputError(f"{source}, line {line_no}: expected 'w' and (|F|, phase) pairs, got {len(values)} "
                                 "numbers")
            tables[-1].append(values)
            continue
        columns += [(int(b), int(d) - 1) for b, d in _FORCE_COLUMN.findall(text)]
        if text.lower().startswith("angle="):
            headings.append(_as_float(text.split("=", 1)[1].strip(), source, line_no))
            tables.append([])
        elif text.lower().startswith("zone"):
            match = _ZONE_BETA.search(text)
            if match is None:
                raise InputError(f"{source}, line {line_no}: a zone without its heading ('beta = ... deg'): {text!r}")
            headings.append(math.radians(_as_float(match.group(1), source, line_no)))
            tables.append([])
    if not tables or not all(tables):
        raise InputError(f"{source}: no zones with data (one zone per wave heading)")
    if len({len(t) for t in tables}) != 1 or len({len(r) for t in tables for r in t}) != 1:
        raise InputError(f"{source}: its zones differ in their numbers of lines or columns: the file is cut short "
                         "or damaged")
    return np.array(headings), (columns or None), np.array(tables)


def _nemoh_wave_point(folder: Path, source: str) -> np.ndarray:
    """XEFF, YEFF of the case folder's Nemoh.cal (the fourth line of its ``--- Environment``
    block: where Nemoh measures the incident wave, Common/Environment.f90); without a Nemoh.cal
    (Capytaine's export) (0, 0), with a HydroDataWarning."""
    cal = folder / "Nemoh.cal"
    if cal.is_file():
        lines = text_of(cal, "Nemoh.cal").splitlines()
        for k, line in enumerate(lines):
            if line.lstrip().startswith("---") and "environment" in line.lower() and k + 4 < len(lines):
                tokens = lines[k + 4].split("!")[0].split()
                if len(tokens) >= 2 and _is_number(tokens[0]) and _is_number(tokens[1]):
                    return np.array([_as_float(t, cal.name, k + 5) for t in tokens[:2]])
        raise InputError(f"{folder.name}/Nemoh.cal: no 'XEFF YEFF' line (the fourth of its Environment block): the "
                         "point the excitation's phase refers to is unknown; pass wave_point=(x, y)")
    warnings.warn(f"{source}: no Nemoh.cal in its case folder: the excitation's phase is taken as that of the wave at "
                  "(0, 0) (Nemoh's default XEFF, YEFF; Capytaine's export). Pass wave_point=(x, y) otherwise",
                  HydroDataWarning, stacklevel=3)
    return np.zeros(2)


def _nemoh_excitation(path: Path, source: str, w_raw: np.ndarray, body: int, dofs: list[str], n_columns: int,
                      folder: Path, wave_point):
    """The excitation beside a RadiationCoefficients.tec, (n_omega, n_headings, n_dofs) in the
    package's convention, its headings, and the point its phase refers to; (None, None, None)
    when the folder has no force file."""
    parts = [path.parent / "ExcitationForce.tec"]
    if not parts[0].is_file():
        parts = [path.parent / "DiffractionForce.tec", path.parent / "FKForce.tec"]
        if not all(q.is_file() for q in parts):
            return None, None, None
    total: np.ndarray | None = None
    headings: np.ndarray | None = None
    for part in parts:
        betas, columns, table = _parse_nemoh_force(part)
        if table.shape[1] != w_raw.size or not np.allclose(table[0, :, 0], w_raw, rtol=1e-6, atol=0):
            raise InputError(f"{part.name}: its frequencies are not those of {source}: is it from another run?")
        n = (table.shape[2] - 1) // 2
        if columns is None:  # Capytaine's export: the columns are the radiation file's influenced DOFs
            if n != n_columns or n != len(dofs):
                raise InputError(f"{part.name}: {n} force columns, its header does not name them ('abs(F body dof)'), "
                                 f"and {source} has {n_columns} influenced DOFs per line")
            columns = [(body, DOF_INDEX[d.lower()]) for d in dofs]
        if len(columns) != n:
            raise InputError(f"{part.name}: {n} force columns but {len(columns)} named in its header")
        pos = {DOF_NAMES[d]: k for k, (b, d) in enumerate(columns) if b == body and 0 <= d < 6}
        missing = [d for d in dofs if d not in pos]
        if missing:
            raise InputError(f"{part.name}: no columns for the DOFs {missing} of body {body}")
        cols = np.array([pos[d] for d in dofs])
        force = table[:, :, 1 + 2 * cols] * np.exp(1j * table[:, :, 2 + 2 * cols])
        if headings is not None and not np.allclose(betas, headings, rtol=0, atol=1e-9):
            raise InputError(f"{part.name}: its headings are not those of {parts[0].name}")
        headings = betas
        total = force if total is None else total + force
    if total is None or headings is None:
        return None, None, None
    point = _nemoh_wave_point(folder, source) if wave_point is None else finite_array("wave_point", wave_point, (2,))
    # Nemoh's phasors are Re(F e^{-i omega t}) for the wave of Compute_Wave (elevation cos(omega t) at
    # XEFF, YEFF): the package's X is the conjugate
    return np.conj(np.transpose(total, (1, 0, 2))), headings, point


def read_nemoh(path, *, rho: float, reference_point: Sequence[float], body: int = 1, g: float = GRAVITY,
               water_depth: float = math.inf,
               dofs: Sequence[str] | None = None, estimate_inf: bool = True,
               symmetry_rtol: float | None = None, excitation: bool = True,
               wave_point: Sequence[float] | None = None) -> HydroData:
    """Read a Nemoh ``RadiationCoefficients.tec`` file (dimensional, single body).

    Layout: a ``VARIABLES=`` line (its first entry names the frequency and its unit:
    rad/s, Hz or a period in s), header lines, then one zone per radiating DOF
    (``Zone t="Motion of body 1 in DoF j"``), each line ``w  A(1,j) B(1,j)  A(2,j)
    B(2,j) ...`` over the influenced DOFs. Capytaine's export writes ``...``
    placeholders instead of the headers and a DOF name instead of each zone line;
    both are accepted. The file states neither rho nor the depth: pass them. Nemoh
    writes no infinite-frequency added mass here, so it is estimated (warning).
    ``dofs``: names of the influenced DOFs when the file does not say (default: the
    first n of surge .. yaw, n the number of (A, B) pairs per line).

    ``path``: the ``.tec`` file, or a Nemoh case folder (its ``results/`` holds the file).
    A file cut short is refused where it can be told: a zone with fewer lines than its
    ``I=``, zones of different lengths, a last line without its end of line, or fewer
    frequencies than the case folder's ``Nemoh.cal`` asks for; where nothing states the
    count (Capytaine's export without a Nemoh.cal), a HydroDataWarning says what was read.
    A multi-body file (zones ``Motion of body k in DoF j``, each line over the DOFs of
    all bodies in zone order): ``body`` (from 1) picks one, and its own block is read
    (the coupling with the other bodies' motions is left out).

    Excitation (``excitation=False``: not read): ``ExcitationForce.tec`` beside the radiation file,
    else the sum of ``DiffractionForce.tec`` and ``FKForce.tec`` (`_parse_nemoh_force`): |F| and
    its phase in radians per unit wave amplitude, dimensional, one zone per heading (the
    direction the waves travel to). Nemoh's phasors are ``Re(F e^{-i omega t})`` and its
    incident wave (Common/Environment.f90 Compute_Wave) ``Phi = -i g/omega CIH e^{ik((x - XEFF)
    cos beta + (y - YEFF) sin beta)}``, of elevation ``cos(omega t)`` at (XEFF, YEFF) (its
    comment there, "eta = sin(k wbar - wt)", is not what that Phi gives), Capytaine's
    convention: X is the complex conjugate. Nemoh's test cylinder (Tests/Cylinder_test) shows
    surge at heading 0 at phase -pi/2, which is +pi/2 here, as for Capytaine. The phase is
    that of the wave at XEFF, YEFF of the case folder's ``Nemoh.cal`` (``wave_point`` to give
    it; without a Nemoh.cal (0, 0) with a warning), moved to the reference point.
    """
    _body_number(body)
    rho, g = _positive(rho=rho, g=g)
    finite_array("reference_point", reference_point, (3,))
    path = Path(path)
    if path.is_dir():
        candidates = [path / "results" / "RadiationCoefficients.tec", path / "RadiationCoefficients.tec"]
        found = [c for c in candidates if c.is_file()]
        if not found:
            raise InputError(f"{path}: a folder without a Nemoh result: looked for "
                             f"{', '.join(str(c.relative_to(path)) for c in candidates)}")
        path = found[0]
    elif not path.is_file():
        raise InputError(f"{path}: no such file")
    source = path.name
    variables = None
    zones: list[tuple[int | None, list[list[float]]]] = []
    zone_body: list[int] = []
    zone_points: list[int | None] = []  # the I= of each zone line: its number of frequencies
    text_all = text_of(path, "Nemoh result")
    lines = text_all.splitlines()
    for line_no, line in enumerate(lines, start=1):
        text = line.strip()
        if not text:
            continue
        if text.upper().startswith("VARIABLES"):
            variables = text
            continue
        tokens = text.split()
        try:
            values = [float(t.replace("D", "E")) for t in tokens]
        except ValueError:
            values = None
            if _is_number(tokens[0]):  # a line of numbers with a damaged one: never a header line
                raise InputError(f"{source}, line {line_no}: {text!r} is not a line of numbers; is the file "
                                 "damaged or cut short?") from None
        if values is not None:
            if not zones:
                raise InputError(f"{source}, line {line_no}: data before the first zone")
            if len(values) < 3 or len(values) % 2 != 1:
                raise InputError(f"{source}, line {line_no}: expected 'w' and (A, B) pairs, "
                                 f"got {len(values)} numbers")
            if line_no == len(lines) and not text_all.endswith(("\n", "\r")):
                raise InputError(f"{source}: the file ends inside its last line, {line_no} (no end of line after "
                                 f"{text!r}): it looks cut short, and that line's last number may be cut. If the "
                                 "line is whole, end the file with a newline")
            zones[-1][1].append(values)
            continue
        if text.lower().startswith("zone"):
            match_body = _ZONE_BODY.search(text)
            match = _ZONE_DOF.search(text)
            points = _ZONE_POINTS.search(text)
            zones.append((int(match.group(1)) - 1 if match else None, []))
            zone_body.append(int(match_body.group(1)) if match_body else 1)
            zone_points.append(int(points.group(1)) if points else None)
        elif text.strip('"').strip().lower() in DOF_INDEX:
            zones.append((DOF_INDEX[text.strip('"').strip().lower()], []))
            zone_body.append(1)
            zone_points.append(None)
        # anything else ("...", '"A 1 1" "B 1 1"') is a header line
    if len(zones) > 1 and not zones[-1][1] and any(rows for _, rows in zones):
        raise InputError(f"{source}: its last zone ({len(zones)}) has no lines of data: the file is cut short")
    for (dof, rows), declared, zone_no in zip(zones, zone_points, range(1, len(zones) + 1)):
        if declared is not None and len(rows) != declared:
            raise InputError(f"{source}: zone {zone_no} (DOF {dof + 1 if dof is not None else '?'}) has "
                             f"{len(rows)} lines of data, but its zone line says I={declared} frequencies: "
                             + ("the file is cut short" if len(rows) < declared else "is the zone line wrong?"))
    kept = [k for k, z in enumerate(zones) if z[1]]
    zones, zone_body = [zones[k] for k in kept], [zone_body[k] for k in kept]
    declared_counts = [zone_points[k] for k in kept]
    if not zones:
        raise InputError(f"{source}: no zones with data")
    if len({len(rows) for _, rows in zones}) > 1:
        counts = [len(rows) for _, rows in zones]
        raise InputError(f"{source}: its zones have different numbers of frequencies ({counts}, one zone per "
                         "radiating DOF in file order): the file is cut short or damaged")
    widths = {len(row) for _, rows in zones for row in rows}
    if len(widths) != 1:
        raise InputError(f"{source}: lines have different lengths {sorted(widths)}")
    n_infl = (widths.pop() - 1) // 2
    width_all = n_infl  # influenced DOFs per line of the file, all bodies
    bodies = sorted(set(zone_body))
    if len(bodies) > 1 or body != 1:
        if body not in bodies:
            raise InputError(f"{source}: no body {body}; the file holds bodies {bodies} (body= picks one)")
        if n_infl != len(zones):
            raise InputError(f"{source}: {len(zones)} zones (all bodies' DOFs) but {n_infl} influenced DOFs "
                             f"per line: cannot tell which columns belong to body {body}")
        mine = [k for k, b in enumerate(zone_body) if b == body]
        # body k's influenced columns are its zones' places among all zones
        cols = [c for k in mine for c in (1 + 2 * k, 2 + 2 * k)]
        zones = [(zones[k][0], [[row[0], *(row[c] for c in cols)] for row in zones[k][1]]) for k in mine]
        n_infl = len(mine)
        source = f"{source} [body {body}]"
    if dofs is None:
        if all(z[0] is not None for z in zones) and n_infl == len(zones):
            infl_idx = sorted(k for k, _ in zones if k is not None)
        else:
            infl_idx = list(range(n_infl))
        dofs = [DOF_NAMES[k] for k in infl_idx]
    dofs = [dof_name(d) for d in dofs]
    if len(dofs) != n_infl:
        raise InputError(f"{source}: {n_infl} influenced DOFs per line but dofs = {dofs}")
    rad_idx = [z[0] if z[0] is not None else k for k, z in enumerate(zones)]
    rad_names = [DOF_NAMES[k] for k in rad_idx]
    if sorted(rad_names, key=lambda d: DOF_INDEX[d.lower()]) != dofs:
        raise InputError(f"{source}: radiating DOFs {rad_names} and influenced DOFs {dofs} differ; "
                         "only square data are supported")
    first = np.array(zones[0][1])
    w_raw = first[:, 0]
    n = len(dofs)
    a = np.zeros((w_raw.size, n, n))
    b = np.zeros((w_raw.size, n, n))
    for (_, rows), name in zip(zones, rad_names):
        table = np.array(rows)
        if table.shape[0] != w_raw.size or not np.allclose(table[:, 0], w_raw, rtol=1e-9, atol=0):
            raise InputError(f"{source}: zone of DOF {name} has other frequencies than the first zone")
        j = dofs.index(name)
        a[:, :, j] = table[:, 1::2]
        b[:, :, j] = table[:, 2::2]
    omega = _nemoh_frequency_to_omega(variables, w_raw, source)
    _check_nemoh_count(path, source, w_raw.size, omega, [c for c in declared_counts if c is not None],
                       len(zones))
    force = headings = point = None
    if excitation:
        folder = path.parent.parent if path.parent.name.lower() == "results" else path.parent
        force, headings, point = _nemoh_excitation(path, source, w_raw, body, dofs, width_all, folder, wave_point)
    return _assemble(source, omega, a, b, a_inf=None, a_zero=None, dofs=dofs, rho=rho, g=g,
                     water_depth=water_depth, reference_point=reference_point,
                     estimate_inf=estimate_inf, symmetry_rtol=symmetry_rtol, excitation=force, headings=headings,
                     wave_point=(0.0, 0.0) if point is None else point)

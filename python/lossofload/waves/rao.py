"""The frequency-domain reference: response amplitude operators (RAOs) of the free ship.

:func:`rao` solves the linear equations of the ship alone (after the loss of the load),
floating at rest, in a regular wave, from the same data the time domain uses: the ship's
mass and inertia, the hydrostatic stiffness at rest, A(omega) and B(omega), the viscous roll
damping and the excitation X(omega, heading). Conventions: docs/conventions.md, "Response
amplitude operators" (and "Waves and excitation" for the wave and the excitation).
"""
from __future__ import annotations

import math
import warnings
from collections.abc import Sequence
from typing import TYPE_CHECKING

import numpy as np

from ..errors import InputError
from ..results import describe

if TYPE_CHECKING:
    import xarray as xr

    from ..model.lift import TandemLift
    from ..radiation.hydrodata import HydroData

#: The DOFs of the RAO, the ship COG's: translations in E axes, then the small changes of
#: the Tait-Bryan angles from their values at rest.
RAO_DOFS = ("surge", "sway", "heave", "roll", "pitch", "yaw")
#: Units of the RAO per DOF (per metre of wave amplitude).
RAO_UNITS = ("m/m", "m/m", "m/m", "rad/m", "rad/m", "rad/m")
#: A frequency this far (relative) outside the data's range counts as its end point.
OMEGA_RTOL = 1e-9
RADIATION_SOURCES = ("data", "model")
EXCITATION_AXES = ("ship", "earth")


def rao(lift: TandemLift, omega=None, heading=0.0, *, hydro: HydroData | None = None,
        radiation: str = "data", excitation_axes: str = "ship") -> xr.Dataset:
    """Response amplitude operators of the free ship (the ship alone after the loss of the
    load) at rest in a regular wave.

    Parameters
    ----------
    lift : TandemLift
        Its ``ship`` (mass, inertia about the COG in ship axes, ``cog`` in the coordinates of
        the hydrodynamic data), ``hydrostatics`` (a HydrostaticTable or LinearHydrostatics),
        ``damping`` (the linear roll damping d44 joins B44) and, with ``radiation="model"``,
        ``radiation``.
    omega : float or array, optional
        Circular frequencies [rad/s], positive and within the data's range (A, B and X are
        linear in omega between the data's frequencies: real and imaginary parts of X);
        default the data's frequencies.
    heading : float, array or None
        Wave headings [rad] (the direction the waves travel to, docs/conventions.md), each
        one of the data's headings (`HydroData.heading_index`): no interpolation between
        headings. ``None``: all of them.
    hydro : HydroData, optional
        The hydrodynamic data with excitation; default ``lift.excitation``. Reference point in
        the coordinates of ``lift.ship.cog``; the data are moved to the COG
        (``HydroData.transferred``: the moments and the phase of X, which is then relative to
        the wave at the COG's plan position, the origin of the wave frame W).
    radiation : "data" or "model"
        Where A(omega) and B(omega) come from. ``"data"`` (default): the BEM data of ``hydro``,
        the reference. ``"model"``: ``lift.radiation``, the fitted state-space model that the
        time domain integrates (its A_inf plus Im H / omega, and Re H): they differ from the
        data by the fit's error (``RadiationModel.fit_report``) and the passivity
        enforcement, so a time-domain run agrees with ``"model"`` to its integration error,
        and with ``"data"`` to that plus the fit's.
    excitation_axes : "ship" or "earth"
        The axes X is applied in where the ship rests heeled or trimmed (for an upright ship
        at rest they are the same): ``"ship"`` (default) the ship's axes at rest, like A and
        B; ``"earth"`` the axes of E (the wave frame's), so that the heave force stays
        vertical and the moments about horizontal axes. It must be the time domain's choice.
        Upright BEM data on a heeled hull in ship axes turn part of the pitch moment into a
        yaw moment that nothing restores (``sin(heel) X_pitch``): a yaw response growing
        like 1 / omega^2 in long waves.

    Returns
    -------
    xarray.Dataset
        ``rao`` (omega, heading, dof), complex: the motion of the ship COG per unit wave
        amplitude is ``Re(a rao e^{i omega t})`` for the wave ``a cos(omega t)`` at W's
        origin; surge, sway, heave in E axes [m/m], roll, pitch, yaw the changes of the
        Tait-Bryan angles from rest [rad/m] (units per DOF in ``dof_units``);
        ``rao_amplitude`` = |rao| and ``rao_phase`` = arg(rao) [rad], the phase lead over
        the wave elevation. Attributes: the rest pose (``rest_heel``, ``rest_trim`` [rad],
        ``rest_z_cog`` [m]), ``radiation``, ``hydrostatics``, ``roll_damping_linear``.

    The equations: ``[-omega^2 T^T (M + A) T + i omega T^T (B + B_visc) T + C] xi = T^T X``
    with M the ship's rigid-body mass matrix about its COG, A, B, X in ship axes about the
    COG, C the hydrostatic stiffness in heave, roll and pitch at rest (that of the
    LinearHydrostatics, or of the table linearised at the ship's own equilibrium,
    ``lossofload.linearize``; gravity has no stiffness about the COG, surge, sway and yaw
    none), and T the map from the rates of xi to ship-axes velocities at rest (the identity
    for an upright ship; ``diag(R_ES^T, P_b)`` heeled). BEM data are for the upright hull:
    where the ship alone rests heeled (a counter-ballasted ship without its load), they are
    used as given, in ship axes, and the heel is reported. DOFs the data lack carry no
    radiation force or excitation, as in the time domain. The quadratic roll damping is
    left out (the RAO is linear; a warning says so where it is not zero).
    """
    import xarray as xr

    from ..model.lift import TandemLift

    if not isinstance(lift, TandemLift):
        raise InputError(f"rao needs a TandemLift, got {type(lift).__name__}")
    if hydro is None:
        hydro = getattr(lift, "excitation", None)
    if hydro is None:
        raise InputError("rao needs the wave excitation: the lift has none (lift.excitation); pass hydro= the "
                         "HydroData of the ship's BEM data with excitation (lol.read_capytaine, read_wamit with its "
                         ".3, read_nemoh, read_hams), or build the lift with excitation=")
    if hydro.excitation is None or hydro.headings is None:
        raise InputError(f"{hydro.source}: the hydrodynamic data hold no excitation (only radiation): read a BEM "
                         "result with the diffraction problem solved (Capytaine's excitation_force, WAMIT's .3, "
                         "Nemoh's ExcitationForce.tec, HAMS's Buoy.3)")
    if excitation_axes not in EXCITATION_AXES:
        raise InputError(f"excitation_axes must be 'ship' (the ship's axes at rest) or 'earth' (E's axes), got "
                         f"{excitation_axes!r}")
    if radiation not in RADIATION_SOURCES:
        raise InputError(f"radiation must be 'data' (the BEM data) or 'model' (lift.radiation, the fitted "
                         f"state-space), got {radiation!r}")
    ship = lift.ship
    if ship.cog is None:
        raise InputError("rao needs ship.cog: give the ship's COG in the coordinates of the hydrodynamic data's "
                         "reference point")
    w = _frequencies(hydro, omega)
    b_index = _headings(hydro, heading)
    data = hydro.transferred(ship.cog.tolist())
    assert data.excitation is not None
    dof = [RAO_DOFS.index(d.lower()) for d in data.dofs]

    x = np.zeros((w.size, b_index.size, 6), dtype=complex)
    for col, k in enumerate(b_index):
        x[:, col, dof] = data.excitation_at(w, int(k))
    a = np.zeros((w.size, 6, 6))
    b = np.zeros((w.size, 6, 6))
    if radiation == "data":
        a[np.ix_(range(w.size), dof, dof)] = _interpolate(data.omega, data.added_mass, w)
        b[np.ix_(range(w.size), dof, dof)] = _interpolate(data.omega, data.radiation_damping, w)
        radiation_text = f"data ({hydro.source})"
    else:
        a, b = _model_radiation(lift, w)
        radiation_text = "model (lift.radiation, the fitted state-space)"
    d44 = 0.0
    if lift.damping is not None:
        d44 = lift.damping.linear
        b[:, 3, 3] += d44
        if lift.damping.quadratic != 0.0:
            warnings.warn(f"the quadratic roll damping ({lift.damping.quadratic:g} N m s^2/rad^2) is left out of "
                          f"the linear RAO; only the linear d44 = {d44:g} N m s/rad joins B44", UserWarning,
                          stacklevel=2)

    mass = np.zeros((6, 6))
    mass[:3, :3] = ship.mass * np.eye(3)
    mass[3:, 3:] = ship.inertia
    z_cog, heel, trim, k, kind = _rest(lift)
    c = np.zeros((6, 6))
    c[2:5, 2:5] = k
    t = _rates_to_ship_axes(heel, trim)

    ww = w[:, None, None]
    z = -ww ** 2 * (t.T @ (mass + a) @ t) + 1j * ww * (t.T @ b @ t) + c  # (n_omega, 6, 6)
    # T^T X as row vectors; in E's axes the force is already E's and the moment's generalized
    # torques are those of omega_E = R_ES P_b (rates of the angles)
    t_x = t if excitation_axes == "ship" else _earth_axes(t)
    force = x @ t_x
    xi = np.linalg.solve(z[:, None, :, :], force[..., None])[..., 0]

    ds = xr.Dataset(
        {"rao": (("omega", "heading", "dof"), xi),
         "rao_amplitude": (("omega", "heading", "dof"), np.abs(xi)),
         "rao_phase": (("omega", "heading", "dof"), np.angle(xi))},
        coords={"omega": w, "heading": hydro.headings[b_index], "dof": list(RAO_DOFS),
                "dof_units": ("dof", list(RAO_UNITS))},
        attrs={"rest_heel": heel, "rest_trim": trim, "rest_z_cog": z_cog, "radiation": radiation_text,
               "hydrostatics": kind, "roll_damping_linear": d44, "excitation_axes": excitation_axes,
               "excitation": hydro.source,
               "conventions": "docs/conventions.md, 'Response amplitude operators': motion Re(a rao e^{i omega t}) "
                              "of the ship COG for the wave a cos(omega t) at the origin of the wave frame W"})
    return describe(ds)


def _frequencies(hydro: HydroData, omega) -> np.ndarray:
    if omega is None:
        return hydro.omega.copy()
    w = np.atleast_1d(np.asarray(omega, dtype=float)).ravel()
    if w.size == 0 or not np.all(np.isfinite(w)) or np.any(w <= 0):
        raise InputError(f"omega must be finite and positive [rad/s], got {np.asarray(omega).tolist()}")
    lo, hi = hydro.omega[0], hydro.omega[-1]
    outside = w[(w < lo * (1 - OMEGA_RTOL)) | (w > hi * (1 + OMEGA_RTOL))]
    if outside.size:
        raise InputError(f"omega = {outside[0]:.6g} rad/s is outside the hydrodynamic data's frequencies "
                         f"{lo:.6g} .. {hi:.6g} rad/s ({hydro.source}): the RAO is not extrapolated; give "
                         "frequencies in that range, or BEM data that cover them")
    return np.clip(w, lo, hi)


def _headings(hydro: HydroData, heading) -> np.ndarray:
    assert hydro.headings is not None
    if heading is None:
        return np.arange(hydro.headings.size)
    wanted = np.atleast_1d(np.asarray(heading, dtype=float)).ravel()
    index = []
    for beta in wanted:
        k = hydro.heading_index(beta)
        if k is None:
            have = ", ".join(f"{v:.6g} rad ({math.degrees(v):.4g} deg)" for v in hydro.headings)
            raise InputError(f"heading {beta!r} rad is not one of the hydrodynamic data's headings ({have}; "
                             f"{hydro.source}): the RAO does not interpolate between headings; give one of them")
        index.append(k)
    return np.array(index, dtype=int)


def _interpolate(grid: np.ndarray, values: np.ndarray, w: np.ndarray) -> np.ndarray:
    """``values`` (n_grid, ...) linear in omega between the points of ``grid``, at ``w``
    (inside the grid)."""
    k = np.clip(np.searchsorted(grid, w, side="right") - 1, 0, grid.size - 2)
    s = (w - grid[k]) / (grid[k + 1] - grid[k])
    s = s.reshape((-1,) + (1,) * (values.ndim - 1))
    return (1 - s) * values[k] + s * values[k + 1]


def _model_radiation(lift: TandemLift, w: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """A(omega), B(omega) of the lift's fitted radiation model, 6x6 about the ship COG in ship
    axes (the model's DOFs embedded, moved from its reference point as the time domain moves it)."""
    from ..radiation.hydrodata import rigid_transfer
    from ..radiation.model import RadiationModel

    model = lift.radiation
    if not isinstance(model, RadiationModel):
        what = "no radiation model" if model is None else f"a {type(model).__name__}"
        raise InputError(f"radiation='model' needs the lift's fitted RadiationModel (lol.fit_radiation), the lift "
                         f"has {what}; use radiation='data' for the BEM data's A and B")
    assert lift.ship.cog is not None
    index = [RAO_DOFS.index(str(d).lower()) for d in model.dofs]
    sub = np.ix_(range(w.size), index, index)
    a = np.zeros((w.size, 6, 6))
    b = np.zeros((w.size, 6, 6))
    a[sub] = model.added_mass(w)
    b[sub] = model.damping(w)
    t = rigid_transfer(model.reference_point, lift.ship.cog)
    return t.T @ a @ t, t.T @ b @ t


def _rest(lift: TandemLift) -> tuple[float, float, float, np.ndarray, str]:
    """The ship alone at rest: height of its COG, heel, trim, and the hydrostatic stiffness
    there in (heave of the COG, roll, pitch), and which hydrostatics gave them."""
    from ..hydrostatics.equilibrium import linearize
    from ..hydrostatics.table import HydrostaticTable
    from ..model.linear import LinearHydrostatics

    h = lift.hydrostatics
    ship = lift.ship
    if isinstance(h, LinearHydrostatics):
        k = np.asarray(h.stiffness, float)
        # Q = [buoyancy, 0, 0] - K (x - x_ref) balances the weight m g at rest
        try:
            shift = np.linalg.solve(k, np.array([h.buoyancy - ship.mass * lift.gravity, 0.0, 0.0]))
        except np.linalg.LinAlgError:
            raise InputError(f"the linear hydrostatics' stiffness {k.tolist()} is singular: the ship alone has no "
                             "rest pose; give a stiffness that restores heave, roll and pitch") from None
        rest = np.array([h.z_ref, h.roll_ref, h.pitch_ref]) + shift
        return float(rest[0]), float(rest[1]), float(rest[2]), k, "linear"
    if isinstance(h, HydrostaticTable):
        assert ship.cog is not None
        lin = linearize(h, ship.mass, ship.cog)
        return lin.z_equilibrium, lin.roll_equilibrium, lin.pitch_equilibrium, lin.stiffness, "table"
    raise InputError("rao needs the ship's hydrostatics (a HydrostaticTable or LinearHydrostatics): the lift has "
                     "none, so the ship has no rest pose and no stiffness")


def _rates_to_ship_axes(heel: float, trim: float) -> np.ndarray:
    """T (6x6): the ship-axes velocity of the COG and angular velocity from the rates of
    (COG in E, roll, pitch, yaw) at the rest attitude ``R_ES = Ry(trim) Rx(heel)``:
    ``R_ES^T`` and ``P_b`` (docs/conventions.md, "Linear hydrostatics")."""
    from ..hydrostatics.exact import rotation_heel_trim

    t = np.zeros((6, 6))
    t[:3, :3] = rotation_heel_trim(heel, trim).T
    sr, cr, sp, cp = math.sin(heel), math.cos(heel), math.sin(trim), math.cos(trim)
    t[3:, 3:] = [[1.0, 0.0, -sp], [0.0, cr, sr * cp], [0.0, -sr, cr * cp]]
    return t


def _earth_axes(t: np.ndarray) -> np.ndarray:
    """From T = diag(R_ES^T, P_b) the map of the same rates to E-axes velocities,
    diag(I, R_ES P_b)."""
    r = t[:3, :3].T
    out = np.zeros((6, 6))
    out[:3, :3] = np.eye(3)
    out[3:, 3:] = r @ t[3:, 3:]
    return out


def rao_table(ds: xr.Dataset, dofs: Sequence[str] = ("heave", "roll", "pitch")) -> list[str]:
    """Lines of a table of |RAO| and its phase [deg] per frequency and heading for ``dofs``
    (angles per metre in deg/m), for printing."""
    lines = []
    for beta in ds.heading.values:
        lines.append(f"  heading {math.degrees(float(beta)):.4g} deg (the direction the waves travel to)")
        head = "    omega [rad/s]" + "".join(
            f"  {d + ' ' + ('[m/m]' if d in RAO_DOFS[:3] else '[deg/m]'):>16} {'phase [deg]':>11}" for d in dofs)
        lines.append(head)
        for w in ds.omega.values:
            row = f"    {float(w):13.4g}"
            for d in dofs:
                value = complex(ds.rao.sel(omega=w, heading=beta, dof=d))
                scale = 1.0 if d in RAO_DOFS[:3] else math.degrees(1.0)
                row += f"  {abs(value) * scale:16.5g} {math.degrees(np.angle(value)):11.2f}"
            lines.append(row)
    return lines

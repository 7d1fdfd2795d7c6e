"""One ship from its hull to its worst-case loss of load (docs/fleet.md): the
hydrostatic table, the BEM data, the radiation fit (passive), Ikeda's damping, the
loading condition at the criterion's limit, the worst-case delay sweep over one roll
period, the energy split at phi_max and the criteria's verdicts.

The chain is split in two tasks, so that a fleet can run the BEM of one ship while
another's sweep runs: :func:`prepare` (the table and the BEM data) and
:func:`evaluate` (everything after). :func:`assess` runs both.
"""
from __future__ import annotations

import math
import time
import warnings
from dataclasses import dataclass, replace
from typing import Any

import numpy as np
import xarray as xr

from .._validate import finite_number, whole_number
from ..errors import InputError
from ..results import describe
from .members import CaseMember, DataMember, ParametricMember

__all__ = ["FleetSettings", "Prepared", "assess", "evaluate", "prepare", "roll_period"]

_DEG = math.pi / 180.0


@dataclass(frozen=True)
class FleetSettings:
    """The settings of a fleet study, the same for every ship.

    Loading condition: ``kg`` [m] the ship's KG, or None for the KG at which A2/A1 is
    ``target_ratio`` (the dissertation's test case: 1.00 at the lift's heeling moment).
    Sweep: delays from 0 to the roll period (:func:`roll_period`) every ``delay_step``
    [s]; each run ``duration`` [s] at step ``dt`` [s], early stop as in ``sweep_delay``;
    ``capsize_angle`` [rad]. ``viscous``: Ikeda's roll damping (a case member: its
    ``[damping]``); False for none (Froude similarity: Ikeda's friction follows
    Reynolds). ``order``: the radiation fit's order; ``nonpassive``: what the fit does
    with BEM frequencies whose damping is not passive (``fit_radiation``: "raise", or
    "drop" them with a warning, e.g. the highest frequencies of a coarse mesh).

    Table (``HydrostaticTable.from_hull``): ``n_heel`` heel nodes on the circle, ``n_z``
    heave nodes of the reference point over ``z_range`` times the depth (the same grid at
    every scale), ``trim`` (min, max [rad], nodes); the defaults are the demo table's grid
    (1.5 deg of heel, 11 trim nodes over +-4 deg; heave -5 .. +6 m on the demo), fine
    enough for the early stop's energy bound.

    BEM (parametric members): ``bem_panels`` panels
    along Lpp (the panel size Lpp / bem_panels, the same mesh at every Froude scale;
    None: ``lossofload.bem.capytaine``'s default, Lpp / 33.2), ``bem_frequencies`` that many
    frequencies evenly over the range of capytaine's default grid (Froude-scaled like it;
    None: that grid, 60 frequencies), ``bem_options`` further
    keywords of ``capytaine`` (``frequencies``, ``n_threads``, ...; radiation only unless
    ``headings`` are given)."""

    kg: float | None = None
    target_ratio: float = 1.0
    delay_step: float = 0.5
    duration: float = 60.0
    dt: float = 0.01
    capsize_angle: float = math.pi / 2
    early_stop: bool = True
    viscous: bool = True
    order: int = 14
    nonpassive: str = "raise"
    n_heel: int = 240
    n_z: int = 31
    z_range: tuple = (-0.3, 0.36)
    trim: tuple = (-0.07, 0.07, 11)
    bem_panels: float | None = None
    bem_frequencies: int | None = None
    bem_options: tuple = ()

    def __post_init__(self):
        set_ = object.__setattr__
        if self.kg is not None:
            set_(self, "kg", finite_number("settings kg", self.kg, positive=True, units="m"))
        for name in ("target_ratio", "delay_step", "duration", "dt", "capsize_angle"):
            set_(self, name, finite_number(f"settings {name}", getattr(self, name), positive=True))
        if self.delay_step < self.dt:
            raise InputError(f"settings delay_step ({self.delay_step} s) must be at least dt ({self.dt} s)")
        for name in ("early_stop", "viscous"):
            if not isinstance(getattr(self, name), (bool, np.bool_)):
                raise InputError(f"settings {name} must be true or false, got {getattr(self, name)!r}")
        set_(self, "order", whole_number("settings order", self.order, minimum=2))
        if self.nonpassive not in ("raise", "drop"):
            raise InputError(f"settings nonpassive must be 'raise' or 'drop', got {self.nonpassive!r}")
        set_(self, "n_heel", whole_number("settings n_heel", self.n_heel, minimum=8))
        set_(self, "n_z", whole_number("settings n_z", self.n_z, minimum=4))
        lo, hi = (finite_number("settings z_range (fractions of the depth)", v) for v in self.z_range)
        if not lo < 0 < hi:
            raise InputError(f"settings z_range must be (low < 0, high > 0) fractions of the depth, got {self.z_range}")
        set_(self, "z_range", (lo, hi))
        if self.bem_frequencies is not None:
            set_(self, "bem_frequencies", whole_number("settings bem_frequencies", self.bem_frequencies, minimum=8))
        if self.bem_panels is not None:
            set_(self, "bem_panels", finite_number("settings bem_panels", self.bem_panels, positive=True))
        try:
            options = dict(self.bem_options)
        except (TypeError, ValueError):
            raise InputError(f"settings bem_options must be keywords of lossofload.bem.capytaine, got "
                             f"{self.bem_options!r}") from None
        bad = sorted(set(options) & {"hull", "panel_size", "rho", "g", "waterline", "cache", "frequencies"})
        if bad:
            raise InputError(f"settings bem_options: {', '.join(bad)} are set by the fleet (bem_panels for the panel "
                             "size, bem_frequencies for the frequencies; rho, g and the waterline are the ship's)")
        set_(self, "bem_options", tuple(sorted(options.items())))

    def scaled(self, lam: float) -> FleetSettings:
        """These settings at Froude scale ``lam``: times x sqrt(lam), a stated KG x lam."""
        lam = finite_number("lam", lam, positive=True)
        r = math.sqrt(lam)
        return replace(self, kg=None if self.kg is None else self.kg * lam, delay_step=self.delay_step * r,
                       duration=self.duration * r, dt=self.dt * r)


@dataclass
class Prepared:
    """What :func:`prepare` makes of a member: the table, the BEM data (None for a case
    member, whose lift holds its radiation model already), the case (case members) and
    how long the BEM took [s] (0 where the data were given or found in the BEM cache)."""

    table: Any
    hydrodata: Any
    bem_time: float
    case: Any = None


def prepare(member, settings: FleetSettings) -> Prepared:
    """The first task of a ship: its hydrostatic table and BEM data."""
    if isinstance(member, DataMember):
        table, hydro, _ = member.hydro(settings)
        return Prepared(table, hydro, 0.0)
    if isinstance(member, CaseMember):
        from ..io.case import read_case

        case = read_case(member.path)
        return Prepared(case.lift.hydrostatics, case.hydro_data, 0.0, case=case)  # its BEM data are given
    if isinstance(member, ParametricMember):
        from ..bem import capytaine, default_frequencies

        p = member.hull_particulars
        options = {"headings": (), **dict(settings.bem_options)}
        grid = default_frequencies(p.lpp)
        options["frequencies"] = grid if settings.bem_frequencies is None else \
            np.linspace(grid[0], grid[-1], settings.bem_frequencies)
        panel = None if settings.bem_panels is None else p.lpp / settings.bem_panels
        t0 = time.perf_counter()
        hydro = capytaine(p, panel_size=panel, **options)
        bem_time = time.perf_counter() - t0  # a few ms where capytaine's own cache had it
        table = table_of(p.hull(), p.depth, settings, hydro.rho, hydro.g)
        return Prepared(table, hydro, bem_time)
    raise InputError(f"a fleet member must be a DataMember, CaseMember or ParametricMember, got "
                     f"{type(member).__name__}")


def table_of(hull, depth: float, settings: FleetSettings, rho: float, g: float):
    """The hydrostatic table of ``hull`` on the settings' grid (its heave range in
    fractions of ``depth``)."""
    from ..hydrostatics.table import HydrostaticTable

    lo, hi = settings.z_range
    return HydrostaticTable.from_hull(hull, z=(lo * depth, hi * depth, settings.n_z), n_heel=settings.n_heel,
                                      trim=settings.trim, rho=rho, g=g)


def roll_period(condition, radiation, ship_mass: float, roll_radius: float) -> float:
    """The roll period the delays span [s]: ``2 pi sqrt((m k^2 + A44_inf) / (M g GM))``
    of the swing after the first failure, with the condition's GM (heave and trim free,
    the load's weight at the crane tips), M the ship with its load, m k^2 the ship's roll
    inertia and A44_inf the radiation model's (about its reference point)."""
    from ..stability.loading import roll_added_mass

    lift = condition.lift
    added = 0.0 if radiation is None else roll_added_mass(radiation)
    weight = (ship_mass + lift.load.mass) * lift.gravity
    return 2.0 * math.pi * math.sqrt((ship_mass * roll_radius**2 + added) / (weight * condition.gm))


def _condition(member, prepared: Prepared, settings: FleetSettings):
    """(loading condition with its damping, radiation model, lift spec, particulars,
    Ikeda d44 or NaN, ship mass)."""
    from ..model.bodies import RigidBody
    from ..radiation.fit import fit_radiation
    from ..stability.ikeda import BilgeKeel
    from ..stability.loading import condition_ikeda, loading_condition

    table = prepared.table
    if isinstance(member, CaseMember):
        return _case_condition(member, prepared, settings)
    radiation = member.radiation if isinstance(member, DataMember) and member.radiation is not None else \
        fit_radiation(prepared.hydrodata, order=settings.order, nonpassive=settings.nonpassive)
    if isinstance(member, DataMember):
        spec, particulars = member.lift, member.particulars
        displacement = _displaced_mass(member.hull, particulars.draught, table.rho)
    else:
        particulars = member.particulars
        displacement = _displaced_mass(member.hull_particulars.hull(), particulars.draught, table.rho)
        spec = member.the_lift(displacement)
    ship_mass = displacement - spec.load_mass
    if not ship_mass > 0:
        raise InputError(f"fleet member {member.name!r}: the load ({spec.load_mass:.4g} kg) is not less than the "
                         f"displacement at the draught ({displacement:.4g} kg)")
    load = RigidBody(spec.load_mass, spec.load_mass * np.diag(spec.load_radii) ** 2)
    radii = (spec.roll_radius, spec.pitch_radius, spec.pitch_radius)
    lc = loading_condition(table, ship_mass, radii, load, np.array(spec.crane_tips), np.array(spec.eyes),
                           spec.hook_length, kg=settings.kg, target_ratio=settings.target_ratio,
                           kg_bracket=spec.kg_bracket, openings=spec.openings, radiation=radiation)
    d44 = math.nan
    if settings.viscous:
        from ..model.damping import RollDamping

        keels = None if spec.bilge_keel is None else BilgeKeel(*spec.bilge_keel)
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")  # a parameter clipped to Ikeda's range: IkedaDamping.clipped says which
            ikeda = condition_ikeda(lc, table, radiation, ship_mass, length_pp=particulars.lpp,
                                    beam=particulars.beam, bilge_radius=particulars.bilge_radius,
                                    roll_radius=spec.roll_radius, roll_amplitude=spec.roll_amplitude,
                                    bilge_keels=keels)
        d44 = ikeda.d44
        lc = replace(lc, lift=lc.lift.replace(damping=RollDamping(linear=d44)))
    return lc, radiation, spec.roll_radius, particulars, d44, ship_mass


def _case_condition(member: CaseMember, prepared: Prepared, settings: FleetSettings):
    from ..stability.loading import LoadingCondition, lift_criteria, loading_condition

    case = prepared.case
    lift = case.lift
    ship = lift.ship
    radii = np.sqrt(np.diag(ship.inertia) / ship.mass)
    cog = np.asarray(ship.cog, float)
    tips = cog + np.asarray(lift.crane_tips, float)
    if member.keep_kg:
        lc = LoadingCondition(lift=lift, cog=cog, kg=float(cog[2]), gm=lift.metacentric_height(),
                              report=lift_criteria(lift, openings=case.openings), openings=case.openings)
    else:
        bracket = member.kg_bracket or (0.25 * cog[2], 2.5 * cog[2])
        lc = loading_condition(lift.hydrostatics, ship.mass, radii, lift.load, tips, np.asarray(lift.eyes),
                               lift.hook_length, kg=settings.kg, target_ratio=settings.target_ratio,
                               kg_bracket=bracket, openings=case.openings, radiation=lift.radiation,
                               damping=lift.damping if settings.viscous else None)
    d44 = lift.damping.linear if (settings.viscous and lift.damping is not None) else math.nan
    if not settings.viscous:
        lc = replace(lc, lift=lc.lift.replace(damping=None))
    particulars = _case_particulars(lift.hydrostatics, ship.mass + lift.load.mass)
    return lc, lift.radiation, float(radii[0]), particulars, d44, ship.mass


def _case_particulars(table, displacement: float) -> _Loose:
    """Particulars of a case member from its table: the draught at its displacement;
    length, beam and depth are not known to the table and are NaN."""
    from ..stability.loading import draught_and_volume

    draught, _ = draught_and_volume(table, displacement)
    return _Loose(draught)


@dataclass(frozen=True)
class _Loose:
    """The particulars of a case member: only its draught is known."""

    draught: float
    lpp: float = math.nan
    beam: float = math.nan
    depth: float = math.nan
    bilge_radius: float = math.nan
    pontoon: str = ""


def _displaced_mass(hull, draught: float, rho: float) -> float:
    """What ``hull`` displaces level at ``draught`` [m above its base line] [kg]."""
    from ..hydrostatics.exact import hydrostatics

    return float(hydrostatics(hull, -(draught - hull.reference_point[2])).volume) * rho


def evaluate(member, prepared: Prepared, settings: FleetSettings, *, progress: bool = False) -> xr.Dataset:
    """The second task of a ship: fit, condition, Ikeda, sweep, energy split, verdicts."""
    from ..model.simulation import simulate
    from ..results import energy_split
    from ..stability.criteria import lever_arm_roll
    from ..studies.sweep import sweep_delay

    t_start = time.perf_counter()
    lc, radiation, roll_radius, particulars, d44, ship_mass = _condition(member, prepared, settings)
    lift = lc.lift
    period = roll_period(lc, radiation, ship_mass, roll_radius)
    delays = settings.delay_step * np.arange(int(math.floor(period / settings.delay_step + 1e-9)) + 1)
    t0 = time.perf_counter()
    sweep = sweep_delay(lift, delays, settings.duration, settings.dt, capsize_angle=settings.capsize_angle,
                        early_stop=settings.early_stop, progress=progress)
    sweep_time = time.perf_counter() - t0
    worst = int(np.argmax(sweep.roll_max.values))
    phi_max = float(sweep.roll_max.values[worst])
    t_max = float(sweep.time_of_roll_max.values[worst])
    delay = float(delays[worst])
    res = simulate(lift, delay, settings.duration, settings.dt, capsize_angle=settings.capsize_angle)
    split = energy_split(res)
    i = int(np.argmin(np.abs(res.time.values - t_max)))
    e0 = float(split.attrs["reference_energy"])
    energies = {f"energy_{k}": float(split[k].values[i]) / e0 for k in
                ("kinetic", "potential", "radiation_dissipated", "viscous_dissipated") if k in split}
    energies.setdefault("energy_viscous_dissipated", 0.0)
    report = lc.report.with_phi_max(phi_max)
    imo = report.result("IMO", "area_ratio", "sheltered")
    dnv = report.result("DNV GL (linear hydrodynamics)", "dynamic_roll", "sheltered")
    volume = (ship_mass + lift.load.mass) / prepared.table.rho
    cb = volume / (particulars.lpp * particulars.beam * particulars.draught)
    values: dict[str, Any] = {
        "lpp": particulars.lpp, "beam": particulars.beam, "depth": particulars.depth,
        "draught": particulars.draught, "bilge_radius": particulars.bilge_radius, "block_coefficient": cb,
        "pontoon": particulars.pontoon, "displacement": ship_mass + lift.load.mass, "load_mass": lift.load.mass,
        "kg": lc.kg, "gm": lc.gm, "area_ratio": report.ratio, "area_ratio_tandem": report.ratio_tandem,
        "phi1": report.phi1, "phi2": report.phi2, "phi_f": report.phi_f, "phi_v": report.phi_v,
        "phi_c": report.phi_c, "phi_x": report.phi_x, "roll_lever_arm": lever_arm_roll(report),
        "roll_lever_arm_tandem": lever_arm_roll(report, tandem=True), "roll_allowed": dnv.required,
        "roll_max": phi_max, "delay_of_roll_max": delay, "time_of_roll_max": t_max, "roll_period": period,
        "roll_damping": d44, **energies, "passed_area_ratio": bool(imo.passed),
        "passed_dynamic_roll": bool(dnv.passed), "capsized": bool(sweep.capsized.values[worst]),
        "bem_time": prepared.bem_time, "sweep_time": sweep_time, "n_delays": delays.size,
        "evaluate_time": time.perf_counter() - t_start,
    }
    ds = xr.Dataset({k: ((), v) for k, v in values.items()})
    ds.attrs.update(member=member.name, delay_step=settings.delay_step, dt=settings.dt, duration=settings.duration,
                    viscous=int(settings.viscous), conventions="docs/conventions.md")
    return describe(ds)


def assess(member, settings: FleetSettings | None = None, *, progress: bool = False) -> xr.Dataset:
    """One ship's whole chain (:func:`prepare`, then :func:`evaluate`), without a store:
    a Dataset of scalars (the variables of :func:`lossofload.fleet.run_fleet`'s ship)."""
    settings = FleetSettings() if settings is None else settings
    if not isinstance(settings, FleetSettings):
        raise InputError(f"settings must be a FleetSettings, got {type(settings).__name__}")
    return evaluate(member, prepare(member, settings), settings, progress=progress)


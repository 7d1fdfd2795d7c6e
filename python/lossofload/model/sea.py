"""A run's sea on a lift: the wave excitation's coefficients from the lift's excitation data
and the run's waves, and the lol-core system that carries the force.

Conventions: docs/conventions.md, "Waves and excitation" and "Applied forces". The
coefficients ``a_k e^{i p_k} X_j(omega_k, beta_k)`` are prepared here and summed by
lol-core (``forces::waves``). X at each component's frequency is the linear
interpolation of the complex data in omega (exact at the data's frequencies; no phase
unwrapping to get wrong; the data's spacing must resolve X's phase, as for any use of
the data); the heading must be one of the data's headings, to 1e-9 rad (no
interpolation between headings). A component outside the data's frequencies is refused
(the way out: ``IrregularWave(..., omega_range=)`` within them); with a spectrum that
holds more than 1 % of its energy outside, a ``WaveWarning`` says so.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from .. import _core
from ..dofs import DOF_INDEX
from ..errors import InputError
from .state import State

if TYPE_CHECKING:
    from ..waves.wave import IrregularWave, RegularWave
    from ..wind import Wind

#: The two ways a component's phase is taken: at W's origin, or at the ship COG's plan position.
WAVE_PHASES = ("mean", "displaced")


def _wave_types():
    from ..waves.wave import IrregularWave, RegularWave

    return (RegularWave, IrregularWave)


def _checked_phase(wave_phase) -> str:
    if wave_phase not in WAVE_PHASES:
        raise InputError(f"wave_phase must be 'mean' (each component's phase at the ship's mean position, the "
                         f"default) or 'displaced' (at the ship COG's current plan position), got {wave_phase!r}")
    return str(wave_phase)


#: W's origin in E: the plan position of the ship COG in every static start (lol-core's
#: statics solve heave, roll and pitch with the COG above E's origin and the yaw 0), so the
#: data's axes (the ship's at rest) are E's and a heading of W is the data's heading.
WAVE_FRAME_ORIGIN = (0.0, 0.0)


def coefficients(lift, waves) -> dict:
    """The arrays lol-core's wave force takes: per component omega, k, heading (W) and
    ``a e^{ip} X`` (n, 6) at the ship COG, ship axes; the ramp; W's origin."""
    if not isinstance(waves, _wave_types()):
        raise InputError(f"waves must be a lol.waves.RegularWave or IrregularWave, got {type(waves).__name__}")
    data = lift.excitation_at_cog
    if data is None:
        raise InputError("waves need the ship's excitation: give TandemLift(..., excitation=hydro) with HydroData "
                         "that hold it (read_capytaine, read_wamit, read_nemoh or read_hams of a run with "
                         "diffraction)")
    depth = None if math.isinf(data.water_depth) else data.water_depth
    if not math.isclose(waves.gravity, data.g, rel_tol=1e-9) or waves.depth != depth:
        raise InputError(f"the waves' gravity {waves.gravity:g} m/s^2 and depth {waves.depth} m must be the "
                         f"excitation data's ({data.g:g} m/s^2, {depth} m; None: deep water): give "
                         f"{type(waves).__name__}(..., gravity={data.g!r}, depth={depth!r})")
    omega, amplitude, phase, heading = waves.components()
    lo, hi = float(data.omega[0]), float(data.omega[-1])
    outside = (omega < lo) | (omega > hi)
    if np.any(outside & (amplitude > 0.0)):
        fraction = waves.energy_outside(lo, hi)
        raise InputError(f"{int(np.count_nonzero(outside))} wave component(s) lie outside the excitation data's "
                         f"frequencies [{lo:g}, {hi:g}] rad/s (from {float(omega.min()):g} to {float(omega.max()):g} "
                         f"rad/s; {fraction:.2%} of the waves' energy lies outside): give "
                         f"IrregularWave(..., omega_range=({lo:g}, {hi:g})) or data over a wider band")
    waves.warn_outside(lo, hi, source=f"the excitation data {data.source}")
    # long-crested: one heading for every component
    column = data.heading_index(float(heading[0]))
    if column is None:
        raise InputError(f"the wave heading {np.degrees(float(heading[0])):g} deg is none of the excitation data's "
                         "headings "
                         f"{np.round(np.degrees(data.headings), 6).tolist()} deg: give one of those (no "
                         "interpolation between headings), or data at this heading")
    index = [DOF_INDEX[str(d).lower()] for d in data.dofs]
    x = np.zeros((omega.size, 6), complex)
    x[:, index] = data.excitation_at(omega, column)
    c = (amplitude * np.exp(1j * phase))[:, None] * x
    return dict(omega=np.asarray(omega, float), wave_number=np.asarray(waves.wave_numbers(), float),
                heading=np.asarray(heading, float), coefficients_re=np.ascontiguousarray(c.real),
                coefficients_im=np.ascontiguousarray(c.imag), ramp_start=float(waves.ramp_start),
                ramp=float(waves.ramp_duration), origin=WAVE_FRAME_ORIGIN)


@dataclass(frozen=True)
class RunSystem:
    """What a run needs of its lift and its sea: the lol-core system (the lift's, or the
    lift's with the wave force and then the wind force after its other forces), the
    names of its work accumulators, the waves (None: calm water) and the wind (None:
    none)."""

    system: _core.System
    work_names: tuple[str, ...]
    waves: RegularWave | IrregularWave | None = None
    lift_extra: int = 0
    wind: Wind | None = None

    def extra(self, start: State) -> np.ndarray:
        """The start's force-model states for this system: a state of the lift alone gets
        the wave and wind work 0 appended; one of a run with them is taken as it is."""
        e = np.asarray(start.extra, float)
        if e.size == 0 and self.lift_extra > 0:
            raise InputError(f"initial has no force-model states, but this lift's force models have {self.lift_extra} "
                             "(the radiation's memory among them): a result keeps them with simulate(..., "
                             "save_states=True), and State.from_result takes them from it")
        if e.size == self.system.n_extra:
            return e
        if e.size != self.lift_extra:
            raise InputError(f"the start state has {e.size} force-model states; this lift has {self.lift_extra} "
                             f"(with its waves and wind {self.system.n_extra})")
        return np.append(e, np.zeros(self.system.n_extra - self.lift_extra))

    def elevation(self, t) -> np.ndarray:
        """The incident elevation at W's origin [m] at times ``t`` (0 in calm water)."""
        t = np.asarray(t, float)
        return np.zeros(t.shape) if self.waves is None else self.waves.elevation(t)


def run_system(lift, waves=None, wave_phase: str = "mean", wind=None) -> RunSystem:
    """The :class:`RunSystem` of a run of ``lift`` in ``waves`` (None: calm water) and
    ``wind`` (a :class:`lossofload.Wind`; None: none)."""
    from ..wind import Wind

    phase = _checked_phase(wave_phase)
    if wind is not None and not isinstance(wind, Wind):
        raise InputError(f"wind must be a lol.Wind or None, got {type(wind).__name__}")
    names = tuple(lift._work_names)
    system = lift._system
    if waves is not None:
        system = system.with_force(wave_force(lift, waves, phase))
        names += ("wave_work",)
    if wind is not None:
        system = system.with_force(wind.force_model(lift))
        names += ("wind_work",)
    return RunSystem(system, names, waves, lift._system.n_extra, wind)


def wave_force(lift, waves, wave_phase: str = "mean") -> _core.WaveExcitation:
    """lol-core's wave force of ``waves`` on ``lift`` (a run's sea; the force a Monte
    Carlo sample adds to the lift's system)."""
    return _core.WaveExcitation(**coefficients(lift, waves), displaced=_checked_phase(wave_phase) == "displaced")


__all__ = ["RunSystem", "run_system", "wave_force", "coefficients", "WAVE_FRAME_ORIGIN", "WAVE_PHASES"]

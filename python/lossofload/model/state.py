"""Simulation states: the dissertation's coordinates (`SeedState`) and lol-core's exact
state (`State`). Conventions: docs/conventions.md.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from enum import Enum

import numpy as np

from .. import _core
from .._validate import finite_array, finite_scalar
from ..errors import InputError


class Phase(str, Enum):
    """The phase of a state: the load on the remaining rope (``COUPLED`` with rigid
    ropes, ``HANGING`` with elastic ones), or after the second failure (``FREE``).
    A ``str`` enum: ``Phase.COUPLED == "coupled"``, and ``Phase("free")`` works."""

    COUPLED = "coupled"
    FREE = "free"
    #: elastic ropes: ship and load two free bodies joined by the remaining rope
    HANGING = "hanging"
    #: before the first failure (``first_failure > 0``): ship and load two free bodies
    #: held by both ropes (either rope model; docs/model.md, "The two-rope phase")
    TANDEM = "tandem"


class Support(str, Enum):
    """How the load hangs in a static state: on both ropes (the tandem lift before the
    first failure), on the remaining rope alone, or not at all (the ship alone)."""

    BOTH = "both"
    REMAINING = "remaining"
    #: the ship without the load (after the loss): for its GM
    SHIP_ALONE = "ship_alone"
    #: no load on the ship: the ship alone at rest, a free state (``static_state``)
    NONE = "none"


def _state_size(phase: str) -> int:
    widths = dict(_core.channels())
    return sum(widths[name] for name in _core.state_channels(phase))


_STATE_SIZE = {p: _state_size(p.value) for p in Phase}


def state_slice(phase: Phase | str, channel: str) -> slice:
    """Where the record channel ``channel`` (e.g. ``"ship_quaternion"``) lies in a state
    vector of ``phase``: lol-core's layout (``_core.state_channels``; docs/conventions.md,
    "State and generalized speeds")."""
    names = _core.state_channels(Phase(phase).value)
    if channel not in names:
        raise InputError(f"a {Phase(phase).value} state holds no {channel!r}; it holds {', '.join(names)}")
    widths = dict(_core.channels())
    start = sum(widths[name] for name in names[:names.index(channel)])
    return slice(start, start + widths[channel])


#: The ship's unit quaternion ``q_ES`` in a state vector: the same place in every phase.
SHIP_QUATERNION = state_slice(Phase.COUPLED, "ship_quaternion")


def ship_attitude(vector) -> tuple[float, float, float]:
    """The ship's Tait-Bryan roll, pitch and yaw [rad] in a state vector of any phase
    (from its quaternion, :data:`SHIP_QUATERNION`, by lol-core's rotations)."""
    q = np.ascontiguousarray(np.asarray(vector, dtype=float)[None, SHIP_QUATERNION])
    roll, pitch, yaw = _core.tait_bryan_angles(q)[0]
    return float(roll), float(pitch), float(yaw)

#: The ``phase`` flag of a result's rows in the two-rope phase (0: on the remaining rope, 1: free).
TANDEM_FLAG = 2

#: The dissertation's 11 generalized coordinates of the coupled phase (eqs. 2.2-2.16).
COORDINATES = ("x", "y", "z", "roll", "pitch", "yaw", "alpha", "beta", "gamma", "delta", "eps")


@dataclass(frozen=True)
class SeedState:
    """A coupled start state in the dissertation's coordinates
    ``y = [x, y, z, roll, pitch, yaw, alpha, beta, gamma, delta, eps]`` [m, rad] and
    their time derivatives ``ydot`` [m/s, rad/s], at ``time`` [s] (0: the first
    failure). ``alpha, beta`` are the rope angles relative to the ship (eq. 2.9),
    ``gamma, delta, eps`` the load's Tait-Bryan angles relative to the rope (eq. 2.14).
    """

    y: np.ndarray
    ydot: np.ndarray
    time: float = 0.0

    def __post_init__(self) -> None:
        object.__setattr__(self, "y", finite_array("SeedState y", self.y, (11,)))
        object.__setattr__(self, "ydot", finite_array("SeedState ydot", self.ydot, (11,)))
        object.__setattr__(self, "time", finite_scalar("SeedState time", self.time))


@dataclass(frozen=True)
class State:
    """An exact simulation state, to resume or branch a run.

    ``phase`` is ``"coupled"`` (load on the remaining rigid rope), ``"hanging"`` (load
    on the remaining elastic rope) or ``"free"`` (after the second failure);
    ``vector`` is lol-core's state in the layout of docs/conventions.md ("State and
    generalized speeds"); ``extra`` holds the internal states of the ship's force models. Get one from a result with
    :meth:`State.from_result`.
    """

    phase: Phase
    vector: np.ndarray
    time: float = 0.0
    extra: np.ndarray = field(default_factory=lambda: np.zeros(0))

    def __post_init__(self) -> None:
        try:
            object.__setattr__(self, "phase", Phase(self.phase))
        except ValueError:
            raise InputError(f"State phase must be Phase.COUPLED, Phase.FREE, Phase.HANGING or Phase.TANDEM "
                             f"('coupled', 'free', 'hanging' or 'tandem'), got {self.phase!r}") from None
        # the shape is lol-core's (it checks the state again, with the quaternions' norm)
        object.__setattr__(self, "vector", finite_array("State vector", self.vector, (_STATE_SIZE[self.phase],)))
        extra = np.asarray(self.extra, dtype=float).ravel()
        object.__setattr__(self, "extra", finite_array("State extra", extra, extra.shape))
        object.__setattr__(self, "time", finite_scalar("State time", self.time))

    def ship_attitude(self) -> tuple[float, float, float]:
        """The ship's Tait-Bryan roll, pitch and yaw [rad] in this state (:func:`ship_attitude`)."""
        return ship_attitude(self.vector)

    @classmethod
    def from_result(cls, result, time: float | None = None) -> State:
        """The state at an output time of a ``simulate`` result (default: the last). A
        result of many runs (``simulate_many``) gives the state of one run once it is
        chosen: ``State.from_result(result.sel(delay=d))``."""
        phase = getattr(result, "data_vars", {}).get("phase")
        if phase is None:
            raise InputError(f"result must be the Dataset of a simulate run, got {type(result).__name__}")
        runs = [d for d in phase.dims if d != "time"]
        if runs:
            labelled = all(d in result.coords and result.sizes[d] for d in runs)
            how = "sel" if labelled else "isel"
            choice = ", ".join(f"{d}={result[d].values[0].item() if labelled else 0!r}" for d in runs)
            raise InputError(f"result holds {int(np.prod([phase.sizes[d] for d in runs]))} runs on {runs} besides "
                             "time (a simulate_many result): choose one first, e.g. "
                             f"State.from_result(result.{how}({choice}))")
        if time is None:
            row = result.isel(time=-1)
        else:
            row = result.sel(time=time, method="nearest")
            if abs(float(row.time) - time) > 1e-9 * max(1.0, abs(time)):
                raise InputError(f"time {time} s is not an output time of this result")
        holding = Phase.HANGING if result.attrs.get("ropes") == "elastic" else Phase.COUPLED
        phase = {0: holding, 1: Phase.FREE, TANDEM_FLAG: Phase.TANDEM}[int(row.phase)]
        names = _core.state_channels(phase.value)
        vector = np.concatenate([np.atleast_1d(row[n].values) for n in names])
        extra = row["force_model_states"].values if "force_model_states" in row else np.zeros(0)
        return cls(phase, vector, float(row.time), extra)

"""The tandem lift: ship, load, the two crane ropes and the ship's applied forces.

Conventions (frames, DOF order, which rope fails first): docs/conventions.md.
"""
from __future__ import annotations

from functools import cached_property
from typing import TYPE_CHECKING

import numpy as np

from .. import _core
from .._validate import finite_array, finite_scalar
from ..constants import GRAVITY
from ..dofs import DOF_INDEX
from ..errors import InputError
from .bodies import RigidBody
from .linear import LinearHydrostatics, free_roll_stiffness, unrestrained, warn_if_asymmetric
from .rope import RIGID, Rope
from .state import Phase, SeedState, State, Support, ship_attitude

if TYPE_CHECKING:  # imported where used at run time (import cycles)
    from ..hydrostatics.table import HydrostaticTable
    from ..radiation.convolution import ConvolutionRadiation
    from ..radiation.hydrodata import HydroData
    from ..radiation.model import RadiationModel
    from .damping import RollDamping
    from .drag import CrossFlowDrag


def load_cog_plan(crane_tips, eyes) -> np.ndarray:
    """Plan position (x, y) of the load COG, in the crane tips' frame, when the load hangs
    on both vertical ropes below the upright ship (lol-core's hang geometry,
    hang::hang_load)."""
    tips = finite_array("crane_tips", crane_tips, (2, 3))
    eye = finite_array("eyes", eyes, (2, 3))
    position, _r_el, _shares = _core.hanging_load(tips, eye, 1.0)
    return np.asarray(position[:2], float)


def _listed(words: list[str]) -> str:
    return words[0] if len(words) == 1 else f"{', '.join(words[:-1])} and {words[-1]}"


def _ropes(ropes) -> tuple[Rope, Rope]:
    if ropes is None:
        return (RIGID, RIGID)
    if isinstance(ropes, Rope) or not hasattr(ropes, "__len__") or len(ropes) != 2:
        raise InputError("ropes must be two Ropes [first to fail, remaining] (lol.Rope), or None for two rigid "
                         f"ropes; got {ropes!r}")
    for i, r in enumerate(ropes):
        if not isinstance(r, Rope):
            raise InputError(f"ropes[{i}] must be a lol.Rope, got {type(r).__name__}")
    return (ropes[0], ropes[1])  # both rigid or both elastic: lol-core's rule (System::with_ropes)


def _tip_stiffness(tip_stiffness) -> tuple[np.ndarray | None, np.ndarray | None]:
    if tip_stiffness is None:
        return (None, None)
    if not hasattr(tip_stiffness, "__len__") or len(tip_stiffness) != 2:
        raise InputError("tip_stiffness must be two 3x3 stiffness matrices [first, remaining] in ship axes [N/m] "
                         "(None for a rigid tip), or None")
    out: list[np.ndarray | None] = []
    for i, k in enumerate(tip_stiffness):
        if k is None:
            out.append(None)
            continue
        k = finite_array(f"tip_stiffness[{i}]", k, (3, 3))
        k.setflags(write=False)
        out.append(k)  # lol-core checks it on an elastic rope, symmetric positive definite
    return (out[0], out[1])


def _hydrostatics_model(hydrostatics, ship: RigidBody, gravity: float):
    """The lol-core force model of a hydrostatics object."""
    from ..hydrostatics.table import HydrostaticTable

    if isinstance(hydrostatics, LinearHydrostatics):
        return hydrostatics._core
    if isinstance(hydrostatics, HydrostaticTable):
        if ship.cog is None:
            raise InputError("ship.cog is needed with a HydrostaticTable: give the ship's COG in hull coordinates")
        if abs(hydrostatics.g - gravity) > 1e-12 * gravity:
            raise InputError(f"gravity = {gravity} m/s^2 differs from the hydrostatic table's g = {hydrostatics.g}")
        # the table's data are converted once and shared; only the placement is new
        return hydrostatics._core.placed(np.asarray(hydrostatics.reference_point, float) - ship.cog)
    raise InputError("hydrostatics must be a HydrostaticTable, a LinearHydrostatics or None, "
                     f"got {type(hydrostatics).__name__}")


def _radiation_model(model, ship: RigidBody):
    """The lol-core force model of a fitted :class:`~lossofload.radiation.RadiationModel`
    (A_inf joins the ship's inertia, the state-space gives the memory force) or of a
    :class:`~lossofload.radiation.ConvolutionRadiation` (the baseline)."""
    from ..radiation.convolution import ConvolutionRadiation
    from ..radiation.model import RadiationModel

    if not isinstance(model, (RadiationModel, ConvolutionRadiation)):
        raise InputError("radiation must be a RadiationModel (lol.fit_radiation), a ConvolutionRadiation or None, "
                         f"got {type(model).__name__}")
    try:
        index = [DOF_INDEX[str(d).lower()] for d in model.dofs]
    except KeyError as exc:
        raise InputError(f"radiation model DOF {exc.args[0]!r} is not one of {list(DOF_INDEX)}") from None
    if ship.cog is None:
        raise InputError("ship.cog is needed with a radiation model: give the ship's COG in the coordinates "
                         "of the hydrodynamic data's reference point")
    a6 = np.zeros((6, 6))
    a6[np.ix_(index, index)] = model.added_mass_inf
    arm = np.asarray(model.reference_point, float) - ship.cog
    if isinstance(model, ConvolutionRadiation):
        k6 = np.zeros((model.kernel.shape[0], 6, 6))
        dof = np.array(index)
        k6[np.ix_(np.arange(k6.shape[0]), dof, dof)] = model.kernel
        return _core.ConvolutionRadiation(k6.ravel(), model.dt, a6, arm)
    arrays = model.state_arrays()
    storage = None
    if model.storage is not None:
        eps6 = np.zeros(6)
        eps6[index] = model.storage.epsilon
        e = [float(v) for v in eps6]
        storage = ([int(c) for c in model.storage.coordinates], np.ascontiguousarray(model.storage.matrix, np.float64),
                   (e[0], e[1], e[2], e[3], e[4], e[5]))
    return _core.StateSpaceRadiation([index[i] for i in arrays["influenced"]], [index[j] for j in arrays["radiating"]],
                                     [(p.real, p.imag) for p in arrays["pole"]],
                                     [(c.real, c.imag) for c in arrays["residue"]],
                                     [float(w) for w in arrays["weight"]], a6, arm, storage)


def _excitation_at_cog(data, ship: RigidBody):
    """The excitation data moved to the ship COG (``HydroData.transferred``), or None."""
    from ..radiation.hydrodata import HydroData

    if data is None:
        return None
    if not isinstance(data, HydroData) or data.excitation is None:
        raise InputError("excitation must be HydroData that hold the wave excitation (read by read_capytaine, "
                         f"read_wamit, read_nemoh or read_hams from a run with diffraction) or None, got "
                         f"{type(data).__name__}{'' if not isinstance(data, HydroData) else ' without excitation'}")
    if ship.cog is None:
        raise InputError("ship.cog is needed with excitation data: give the ship's COG in the coordinates of the "
                         "hydrodynamic data's reference point")
    return data.transferred([float(v) for v in ship.cog])


#: The largest heel and trim [rad] of a static start (both ropes) that a lift may have,
#: and how far it may heel away from the load's side (counter-ballast overdone): beyond
#: them the condition is no lifting condition (a load too heavy, counter-ballast missing
#: or wrong), and the results would be silently meaningless. The seed's linear test case
#: without counter-ballast starts at 32.9 deg towards the load, inside.
MAX_STATIC_HEEL = np.radians(60.0)
MAX_HEEL_AWAY = np.radians(15.0)
MAX_STATIC_TRIM = np.radians(10.0)


class TandemLift:
    """Ship and load in a tandem lift, ready to simulate the loss of load.

    Parameters
    ----------
    ship, load : RigidBody
        The ship without the load (with cranes and ballast), and the load.
    crane_tips : (2, 3) array
        Crane tips in ship axes from the ship COG [m]: ``[first to fail, remaining]``.
    eyes : (2, 3) array
        Lifting eyes in load axes from the load COG [m], same order.
    hook_length : float
        Suspended length from crane tip to hook [m], the same for both ropes.
    hydrostatics : HydrostaticTable, LinearHydrostatics or None
        The ship's hydrostatic model: a :class:`~lossofload.HydrostaticTable` of its hull
        (non-linear, any heel; needs ``ship.cog`` in hull coordinates), or
        :class:`LinearHydrostatics` (the comparison model that cannot capsize).
        ``None`` (no water) needs an explicit start state.
    gravity : float
        [m/s^2].
    radiation : RadiationModel or None
        Radiation forces of the ship (``lol.fit_radiation``): its A_inf joins the
        ship's inertia and its state-space gives the memory force (Cummins, eq. 2.76).
        Needs ``ship.cog`` in the coordinates of the data's reference point.
    damping : RollDamping or None
        Viscous roll damping (eq. 2.115).
    excitation : HydroData or None
        The ship's first-order wave excitation (``HydroData`` with ``excitation``, e.g.
        the radiation's BEM data): the force of the waves a run is given
        (``simulate(..., waves=)``), moved to the ship COG like the radiation
        (``excitation_at_cog``). Needs ``ship.cog`` in the data's coordinates.
    ropes : [Rope, Rope] or None
        The ropes ``[first to fail, remaining]`` (:class:`~lossofload.Rope`); ``None``:
        two rigid ropes, the dissertation's constrained model. Elastic ropes (``ea``
        given, both or neither) make ship and load two free bodies joined by rope forces.
    tip_stiffness : [(3, 3), (3, 3)] or None
        Stiffness of each crane tip in ship axes [N/m] (boom and luffing system), in
        series with its elastic rope; ``None`` (either or both): a rigid tip.
    drag : CrossFlowDrag or None
        The hull's quadratic cross-flow drag in sway and yaw (its lateral resistance,
        which a wind needs: ``simulate(..., wind=)``); results then carry ``drag_work``.

    The static start (both ropes vertical, at rest, ship in equilibrium) is derived
    from these inputs; the ropes must be able to hang vertically, i.e. the crane tips
    must be as far apart as the eyes.
    """

    def __init__(self, ship: RigidBody, load: RigidBody, crane_tips, eyes, hook_length: float,
                 hydrostatics: LinearHydrostatics | HydrostaticTable | None = None, gravity: float = GRAVITY,
                 radiation: RadiationModel | ConvolutionRadiation | None = None,
                 damping: RollDamping | None = None, ropes=None, tip_stiffness=None,
                 excitation: HydroData | None = None, drag: CrossFlowDrag | None = None) -> None:
        if not isinstance(ship, RigidBody):
            raise InputError(f"ship must be a RigidBody, got {type(ship).__name__}")
        if not isinstance(load, RigidBody):
            raise InputError(f"load must be a RigidBody, got {type(load).__name__}")
        self.ship = ship
        self.load = load
        self.crane_tips = finite_array("crane_tips", crane_tips, (2, 3))
        self.eyes = finite_array("eyes", eyes, (2, 3))
        self.hook_length = finite_scalar("hook_length", hook_length, positive=True)
        self.gravity = finite_scalar("gravity", gravity, nonnegative=True)
        self.hydrostatics = hydrostatics
        forces = [] if hydrostatics is None else [_hydrostatics_model(hydrostatics, ship, self.gravity)]
        # force models whose last state accumulates their work on the ship: result name
        working = []
        self.radiation = radiation
        if radiation is not None:
            working.append((len(forces), "radiation_work"))
            forces.append(_radiation_model(radiation, ship))
        from .damping import RollDamping

        if damping is not None and not isinstance(damping, RollDamping):
            raise InputError(f"damping must be a RollDamping or None, got {type(damping).__name__}")
        self.damping = damping
        if damping is not None:
            working.append((len(forces), "viscous_work"))
            forces.append(damping._core)
        from .drag import CrossFlowDrag

        if drag is not None and not isinstance(drag, CrossFlowDrag):
            raise InputError(f"drag must be a CrossFlowDrag or None, got {type(drag).__name__}")
        self.drag = drag
        if drag is not None:
            working.append((len(forces), "drag_work"))
            forces.append(drag.force_model(ship, load.mass, hydrostatics, self.gravity))
        self.excitation = excitation
        self.excitation_at_cog = _excitation_at_cog(excitation, ship)
        self.ropes = _ropes(ropes)
        self.tip_stiffness = _tip_stiffness(tip_stiffness)
        self._system = _core.System(ship.mass, ship.inertia, load.mass, load.inertia, self.crane_tips,
                                    self.eyes, self.hook_length, self.gravity, forces,
                                    [r._core_tuple() for r in self.ropes], list(self.tip_stiffness))
        self._system.check_tandem_geometry()
        # the records carry the forces' work accumulators in force order
        self._work_names = [name for _, name in sorted(working)]

    def _arguments(self) -> dict:
        return dict(ship=self.ship, load=self.load, crane_tips=self.crane_tips, eyes=self.eyes,
                    hook_length=self.hook_length, hydrostatics=self.hydrostatics, gravity=self.gravity,
                    radiation=self.radiation, damping=self.damping, ropes=self.ropes,
                    tip_stiffness=self.tip_stiffness, excitation=self.excitation, drag=self.drag)

    def __reduce__(self):
        # rebuilt from its arguments: the lol-core system is made again (pickling for Dask)
        return (_rebuild_lift, (self._arguments(),))

    def replace(self, **changes) -> TandemLift:
        """A new TandemLift with some constructor arguments changed (``crane_tips``,
        ``hook_length``, ``hydrostatics``, ``damping``, ``ropes``, ``tip_stiffness``, ...)."""
        args = self._arguments()
        unknown = set(changes) - set(args)
        if unknown:
            raise InputError(f"unknown TandemLift arguments {sorted(unknown)}; known: {sorted(args)}")
        args.update(changes)
        return TandemLift(**args)

    @property
    def elastic(self) -> bool:
        """Whether the ropes are elastic (states of the load on the rope are
        :attr:`Phase.HANGING`), else rigid (:attr:`Phase.COUPLED`)."""
        return bool(self._system.elastic)

    @property
    def load_arm(self) -> float:
        """The load's side: the mean y of the crane tips [m], ship axes from the ship COG
        (positive: cranes to port, where a positive heel lifts the load;
        docs/conventions.md, "The tandem lift"). Its sign is the side that the static
        start's heel limits and the sweeps' ``roll_max`` measure from."""
        return float(np.mean(self.crane_tips[:, 1]))

    @property
    def hook_stiffness(self) -> np.ndarray:
        """Axial stiffness of each hook ``falls * ea / hook_length`` [N/m], ``[first,
        remaining]``; NaN for rigid ropes."""
        return np.array([np.nan if k is None else k for k in self._system.hook_stiffness])

    def axial_mode(self, state: State | None = None) -> tuple[float, float]:
        """The remaining rope's axial angular frequency [rad/s] at ``state`` (default: the
        static start) and the largest RK4 step it allows [s] (``dt omega <= 2``, checked
        by ``simulate``): ``omega = sqrt(k_eff / m_eff)``, the hook in series with its
        crane tip and the inverse masses of load and ship at eye and tip along the rope.
        ``(0, inf)`` for rigid ropes."""
        if not self.elastic:
            return (0.0, float("inf"))
        s = self.static_state() if state is None else state
        return self._system.axial_mode(s.phase.value, s.vector)

    @property
    def _holding_phase(self) -> Phase:
        return Phase.HANGING if self.elastic else Phase.COUPLED

    @cached_property
    def _static(self) -> tuple[np.ndarray, tuple[float, float]]:
        if self.hydrostatics is None:
            raise InputError("hydrostatics is None: there is no static start without water; pass initial=")
        if self.gravity == 0.0:
            raise InputError("gravity = 0: nothing hangs on the ropes, so the static start is no lifting condition "
                             "(losing the ropes changes nothing); give gravity > 0 (lossofload.constants.GRAVITY), "
                             "or start a weightless run from a state (initial=)")
        self._check_linear()
        static = self._system.static_state("both")
        self._check_attitude(np.asarray(static[0]))
        return static

    def _check_linear(self) -> None:
        """Linear hydrostatics carry the weight at their reference heave, and their
        stiffness balances the load's moments: a buoyancy far from the weight of ship
        and load floats the ship far above or below it, and a stiffness that restores
        nothing in heave, roll or pitch balances nothing there."""
        h = self.hydrostatics
        if not isinstance(h, LinearHydrostatics):
            return
        weight = (self.ship.mass + self.load.mass) * self.gravity
        ratio = h.buoyancy / weight
        if not 0.5 <= ratio <= 2.0:
            raise InputError(f"the linear hydrostatics' buoyancy {h.buoyancy:.4g} N is {ratio:.3g} times the "
                             f"weight of ship and load ({weight:.4g} N): the static start would float the ship "
                             "far off its reference heave; give the buoyancy at the reference heave (the "
                             "displacement of ship with load times g)")
        free = unrestrained(h.stiffness)
        if free:
            raise InputError(f"the linear hydrostatics' stiffness {h.stiffness.tolist()} restores nothing in "
                             f"{_listed(free)}: it cannot balance the load on the crane tips, so there is no "
                             "static start; give the stiffness in heave [N/m], roll and pitch [N m/rad] (roll: "
                             f"buoyancy x GM, {h.buoyancy:.4g} N m/rad per metre of GM here), or start from a state "
                             "(initial=)")

    def _check_attitude(self, state: np.ndarray) -> None:
        """A static start heeled beyond MAX_STATIC_HEEL (either way), heeled away from the
        load by more than MAX_HEEL_AWAY, or trimmed beyond MAX_STATIC_TRIM is no lifting
        condition: refused with the numbers and the likely cause."""
        roll, pitch, _ = ship_attitude(state)
        arm = self.load_arm
        away = roll * np.sign(arm)  # > 0: heeled away from the load
        if abs(roll) <= MAX_STATIC_HEEL and away <= MAX_HEEL_AWAY and abs(pitch) <= MAX_STATIC_TRIM:
            return
        moment = self.load.mass * self.gravity * abs(arm)
        h = self.hydrostatics
        if isinstance(h, LinearHydrostatics):
            k_roll = free_roll_stiffness(h.stiffness)
            ballast = (f" (roll stiffness {k_roll:.4g} N m/rad, GM {k_roll / h.buoyancy:.3g} m), or its "
                       "counter-ballast (roll_ref, pitch_ref of the linear hydrostatics: where their moments vanish) "
                       "is missing, too large or on the wrong side")
        else:
            ballast = (", or the counter-ballast (the ship COG's y) is missing, too large or on the wrong side; "
                       "lossofload.stability.loading.loading_condition sets it")
        raise InputError(
            f"the static start with the load on both ropes is heeled {np.degrees(roll):.1f} deg"
            f"{' away from the load' if away > MAX_HEEL_AWAY else ''} and trimmed {np.degrees(pitch):.1f} deg (limits: "
            f"{np.degrees(MAX_STATIC_HEEL):.0f} deg of heel, {np.degrees(MAX_HEEL_AWAY):.0f} deg away from the load, "
            f"{np.degrees(MAX_STATIC_TRIM):.0f} deg of trim): no lifting condition starts there. Likely causes: the "
            f"load ({self.load.mass / 1e3:.0f} t, heeling moment {moment / 1e6:.4g} MN m at the tips) is too heavy "
            f"for this condition{ballast}")

    def static_state(self, support: Support | str = Support.BOTH) -> State:
        """The ship and load at rest in static equilibrium, as a state at t = 0: coupled
        for rigid ropes, hanging (ropes stretched, tips deflected) for elastic ones.

        ``support="both"``: the tandem lift just before the first failure (both ropes
        vertical): the start of every simulation without ``initial``.
        ``support="remaining"``: the load hanging plumb below the remaining eye, with
        the ship in equilibrium under it: a state of rest of the coupled phase.
        ``support="none"`` (or ``"ship_alone"``): the ship floating at rest without the
        load, a state of the free phase (the ship's own seakeeping: a run from it has no
        rope and no second failure). The load is released at rest below the remaining
        crane tip: it falls freely and never acts on the ship.
        """
        try:
            support = Support(support)
        except ValueError:
            raise InputError(f"support must be 'both', 'remaining' or 'none' (a Support), got {support!r}") from None
        if support is Support.BOTH:
            x, _ = self._static
        else:
            if self.hydrostatics is None:
                raise InputError("hydrostatics is None: there is no static state without water")
            alone = support in (Support.NONE, Support.SHIP_ALONE)
            x, _ = self._system.static_state("ship_alone" if alone else support.value)
            if alone:
                return State(Phase.FREE, x, 0.0, self._system.initial_extra(Phase.FREE.value, x, 0.0))
        phase = self._holding_phase
        return State(phase, x, 0.0, self._system.initial_extra(phase.value, x, 0.0))

    def metacentric_height(self, support: Support | str = Support.BOTH) -> float:
        """GM [m] at the static state (docs/conventions.md, "GM of a loading condition"):
        the roll stiffness about the ship COG with heave and pitch free, minus the
        upsetting moment of the suspended load (its weight at the crane tips), over the
        total weight; ``Support.SHIP_ALONE``: the ship without the load. lol-core
        computes it (stability::metacentric_height)."""
        try:
            support = Support(support)
        except ValueError:
            raise InputError(f"support must be a Support, got {support!r}") from None
        if self.hydrostatics is None:
            raise InputError("hydrostatics is None: there is no GM without water")
        gm, _k, asymmetry, _pose = self._system.metacentric_height(support.value)
        warn_if_asymmetric(asymmetry)
        return float(gm)

    @property
    def static_rope_tensions(self) -> np.ndarray:
        """Tensions in [first, remaining] rope in the static start [N]."""
        return np.array(self._static[1])

    def seed(self, seed: SeedState) -> State:
        """The exact state of a :class:`SeedState` (rigid ropes: the dissertation's
        coordinates include the rope angles of a rigid rod)."""
        if self.elastic:
            raise InputError("a SeedState is a state of the rigid-rope model (its coordinates are rigid-rod "
                             "angles); with elastic ropes start from lift.static_state() or a State")
        x = self._system.seed_state(seed.y, seed.ydot)
        return State(Phase.COUPLED, x, seed.time, self._system.initial_extra("coupled", x, seed.time))

    def __repr__(self) -> str:
        return (f"TandemLift(ship mass {self.ship.mass:g} kg, load mass {self.load.mass:g} kg, "
                f"hook_length {self.hook_length} m, hydrostatics {self.hydrostatics!r}"
                + (f", ropes {list(self.ropes)!r}, tip_stiffness {self.tip_stiffness!r}" if self.elastic
                   or any(r.breaking_load is not None for r in self.ropes) else "") + ")")


def _rebuild_lift(arguments: dict) -> TandemLift:
    return TandemLift(**arguments)

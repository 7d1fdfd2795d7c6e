"""Linear hydrostatics: the stand-in and the "linear hydrostatics" comparison model
of Fig. 4.8 (it cannot capsize a ship)."""
from __future__ import annotations

from .. import _core
from .._validate import finite_array, finite_scalar


class LinearHydrostatics:
    """Generalized hydrostatic forces on the ship's heave z, roll and pitch:

        Q = [buoyancy, 0, 0] - stiffness @ [z - z_ref, roll - roll_ref, pitch - pitch_ref]

    with z the height of the ship COG in E [m] and roll, pitch the Tait-Bryan angles of
    ``R_ES`` [rad] (docs/conventions.md). ``stiffness`` is 3x3 symmetric, in N/m, N,
    N m (rows/columns z, roll, pitch), so Q has the potential
    ``V = -buoyancy z + x^T stiffness x / 2`` and energy is conserved.
    ``roll_ref``/``pitch_ref`` are where the hydrostatic moments vanish: a non-zero
    ``roll_ref`` stands for a counter-ballasted ship whose COG is off the centreline.
    """

    def __init__(self, stiffness, buoyancy: float, z_ref: float = 0.0, roll_ref: float = 0.0,
                 pitch_ref: float = 0.0) -> None:
        k = finite_array("stiffness", stiffness, (3, 3))
        self.stiffness = k
        self.buoyancy = finite_scalar("buoyancy", buoyancy)
        self.z_ref = finite_scalar("z_ref", z_ref)
        self.roll_ref = finite_scalar("roll_ref", roll_ref)
        self.pitch_ref = finite_scalar("pitch_ref", pitch_ref)
        # lol-core checks the model (symmetric stiffness: a potential) by its one rule
        self._core = _core.LinearHydrostatics(k, self.buoyancy, self.z_ref, self.roll_ref, self.pitch_ref)

    def __reduce__(self):
        # the lol-core object is rebuilt from the parameters (pickling for Dask workers)
        return (type(self), (self.stiffness, self.buoyancy, self.z_ref, self.roll_ref, self.pitch_ref))

    @classmethod
    def from_hull(cls, source, mass: float, cog, loads=None, **kwargs) -> LinearHydrostatics:
        """The linearisation of a :class:`~lossofload.Hull` or
        :class:`~lossofload.HydrostaticTable` at its equilibrium with the ship's
        ``mass`` [kg], ``cog`` (hull coordinates) and vertical point ``loads``
        ``[(point, force_down), ...]``: the "linear hydrostatics" comparison model of
        Fig. 4.8. ``kwargs`` go to :func:`lossofload.linearize`."""
        from ..hydrostatics.equilibrium import linearize

        lin = linearize(source, mass, cog, loads, **kwargs)
        return cls(*lin[:5])

    def __repr__(self) -> str:
        return (f"LinearHydrostatics(stiffness={self.stiffness.tolist()}, buoyancy={self.buoyancy}, "
                f"z_ref={self.z_ref}, roll_ref={self.roll_ref}, pitch_ref={self.pitch_ref})")

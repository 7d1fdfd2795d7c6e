"""Linear hydrostatics: the stand-in and the "linear hydrostatics" comparison model
of Fig. 4.8 (it cannot capsize a ship)."""
from __future__ import annotations

import warnings

import numpy as np

from .. import _core
from .._validate import finite_array, finite_scalar

#: heave, roll, pitch: the rows and columns of the stiffness
_DOFS = ("heave", "roll", "pitch")


def warn_if_asymmetric(asymmetry: float) -> None:
    """Warns (RuntimeWarning, at the caller's caller) when a differenced hydrostatic
    stiffness was asymmetric by more than 1e-6 (relative, lol-core's measure,
    stability::stiffness_from_differences) before symmetrising: the hydrostatics are
    not smooth there (a table too coarse). For GM and ``linearize`` alike."""
    if asymmetry > 1e-6:
        warnings.warn(f"hydrostatic stiffness is asymmetric by {asymmetry:.2g} (relative) before symmetrising: "
                      "the hydrostatics are not smooth at this equilibrium", RuntimeWarning, stacklevel=3)


def free_roll_stiffness(stiffness: np.ndarray) -> float:
    """Roll stiffness [N m/rad] with heave and pitch free (as the GM of
    docs/conventions.md): ``k_rr - k_ro k_oo^-1 k_or`` over the other two, ``k_rr``
    where they carry no stiffness of their own."""
    k = np.asarray(stiffness, float)
    other = [0, 2]
    try:
        return float(k[1, 1] - k[1, other] @ np.linalg.solve(k[np.ix_(other, other)], k[other, 1]))
    except np.linalg.LinAlgError:
        return float(k[1, 1])


def unrestrained(stiffness: np.ndarray) -> list[str]:
    """The degrees of freedom (heave, roll, pitch) in which ``stiffness`` restores
    nothing: empty for a regular matrix. Each row and column is scaled by its largest
    entry first (N/m against N m/rad), then eigenvalues below 1e-9 of the largest count
    as zero."""
    k = np.asarray(stiffness, float)
    scale = np.abs(k).max(axis=1)
    if np.any(scale == 0.0):
        return [d for d, s in zip(_DOFS, scale) if s == 0.0]
    values, vectors = np.linalg.eigh(k / np.sqrt(np.outer(scale, scale)))
    zero = np.abs(values) <= 1e-9 * np.abs(values).max()
    return [d for d, c in zip(_DOFS, np.abs(vectors[:, zero]).max(axis=1, initial=0.0)) if c > 0.1]


class LinearHydrostatics:
    """Generalized hydrostatic forces on the ship's heave z, roll and pitch:

        Q = [buoyancy, 0, 0] - stiffness @ [z - z_ref, roll - roll_ref, pitch - pitch_ref]

    with z the height of the ship COG in E [m] and roll, pitch the Tait-Bryan angles of
    ``R_ES`` [rad] (docs/conventions.md). ``stiffness`` is 3x3 symmetric, in N/m, N,
    N m (rows/columns z, roll, pitch), so Q has the potential
    ``V = -buoyancy z + x^T stiffness x / 2`` and energy is conserved.
    ``roll_ref``/``pitch_ref`` are where the hydrostatic moments vanish: a non-zero
    ``roll_ref`` stands for a counter-ballasted ship whose COG is off the centreline.
    A stiffness with a negative eigenvalue (a ship statically unstable upright, negative
    GM) is taken with a UserWarning naming the roll stiffness and the GM it implies.
    """

    def __init__(self, stiffness, buoyancy: float, z_ref: float = 0.0, roll_ref: float = 0.0,
                 pitch_ref: float = 0.0) -> None:
        self._set(stiffness, buoyancy, z_ref, roll_ref, pitch_ref)
        _warn_if_unstable(self.stiffness, self.buoyancy)

    def _set(self, stiffness, buoyancy, z_ref, roll_ref, pitch_ref) -> None:
        k = finite_array("stiffness", stiffness, (3, 3))
        self.stiffness = k
        self.buoyancy = finite_scalar("buoyancy", buoyancy)
        self.z_ref = finite_scalar("z_ref", z_ref)
        self.roll_ref = finite_scalar("roll_ref", roll_ref)
        self.pitch_ref = finite_scalar("pitch_ref", pitch_ref)
        # lol-core checks the model (symmetric stiffness: a potential) by its one rule
        self._core = _core.LinearHydrostatics(k, self.buoyancy, self.z_ref, self.roll_ref, self.pitch_ref)

    def __reduce__(self):
        # the lol-core object is rebuilt from the parameters (pickling for Dask workers),
        # without repeating the construction's warning on every worker
        return (_unpickle, (self.stiffness, self.buoyancy, self.z_ref, self.roll_ref, self.pitch_ref))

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


def _warn_if_unstable(k: np.ndarray, buoyancy: float) -> None:
    """A stiffness with a negative eigenvalue makes the ship statically unstable: legal
    (the linearisation of a hull at an unstable pose, a run of how fast it rolls away),
    but rarely meant, so it is said with the GM it implies."""
    values = np.linalg.eigvalsh(k)
    if values.min() >= -1e-12 * np.abs(values).max():
        return
    k_roll = free_roll_stiffness(k)
    if k_roll < 0.0:
        gm = (f"GM = roll stiffness / buoyancy = {k_roll / buoyancy:.3g} m" if buoyancy > 0.0
              else f"no GM with the buoyancy {buoyancy:g} N")
        what = (f"roll stiffness is {k_roll:.4g} N m/rad (heave and pitch free; {gm}): the ship is statically "
                "unstable upright and rolls away from an upright start")
    else:
        what = (f"stiffness {k.tolist()} has the negative eigenvalue {values.min():.4g}: the ship is statically "
                "unstable in heave or pitch")
    warnings.warn(f"the linear hydrostatics' {what}; the linear model holds only for small angles. For a stable "
                  "ship give a positive definite stiffness (roll: buoyancy x GM with GM > 0)", UserWarning,
                  stacklevel=3)


def _unpickle(*parameters) -> LinearHydrostatics:
    hydrostatics = LinearHydrostatics.__new__(LinearHydrostatics)
    hydrostatics._set(*parameters)
    return hydrostatics

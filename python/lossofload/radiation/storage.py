"""The energy held in the radiation states: a storage function of the passive
state-space model, for the provable early stop of a sweep and the energy audit.

The memory force ``mu = C x`` with ``x' = A x + B v`` (`real_realisation`) absorbs the
power ``v . mu`` from the ship. The model is passive when ``Re H(i w) >= 0`` at every
frequency; then (Kalman-Yakubovich-Popov) a quadratic storage ``V(x) = x^T P x / 2``
with ``P >= 0`` exists such that along every motion

    dV/dt <= v . mu                                        (dissipation inequality)

so that the ship's mechanical energy plus V can only decrease. With no feed-through
(D = 0) the KYP conditions ``A^T P + P A <= 0``, ``P B = C^T`` are an LMI without a
Riccati form. We take instead the storage of ``H + E`` with a small feed-through
``E = diag(eps_i)``, ``eps_i = epsilon * peak B_ii``: the stabilising solution of

    A^T P + P A + (P B - C^T) (2 E)^-1 (B^T P - C) = 0,

which exists exactly when ``H + E`` is strictly passive (its Hamiltonian has no
imaginary eigenvalues: the exact test of :mod:`lossofload.radiation.certificate` with
eps = epsilon; a model proven passive to 1e-9, as `fit_radiation` makes them, has it at
the first epsilon), is the available storage of ``H + E`` (``P >= 0``), and gives

    dV/dt <= v . mu + sum_i eps_i v_i^2.

The small extra supply is bounded in the early stop (lol-core `early_stop.rs`, by Gronwall:
it grows the bound by at most ``exp(2 kappa T)``, ``kappa`` the largest ``eps_i`` over
the ship's generalized mass). ``epsilon`` starts at 1e-8 and grows tenfold while the
Riccati solve fails (data that are non-passive by less than that), to at most 1e-4.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..errors import InputError
from .realisation import real_realisation

#: Relative feed-through tried, smallest first (times the peak diagonal damping B_ii).
EPSILONS = (1e-8, 1e-7, 1e-6, 1e-5, 1e-4)


@dataclass(frozen=True)
class StorageFunction:
    """``V(x) = x^T matrix x / 2`` over the real coordinates ``coordinates`` of the
    carried states (2 k: Re x_k, 2 k + 1: Im x_k, k in `RadiationModel.state_arrays`
    order), with ``dV/dt <= v . mu + sum_i epsilon[i] v_i^2`` (v: the velocity of the
    data's reference point, ship axes, in the model's DOF order)."""

    coordinates: np.ndarray
    matrix: np.ndarray
    epsilon: np.ndarray
    #: The relative feed-through it was solved with (module docstring).
    relative_epsilon: float
    #: max |A^T P + P A + (P B - C^T)(2E)^-1(B^T P - C)| / max |A^T P + P A| (rounding).
    residual: float


def storage_function(model) -> StorageFunction:
    """The storage function of ``model`` (a `RadiationModel`); raises InputError when
    the model is not passive even with the largest feed-through of `EPSILONS`."""
    from scipy.linalg import solve_continuous_are


    a, b, c, coords = real_realisation(model)
    n = coords.size
    if n == 0:
        return StorageFunction(coords, np.zeros((0, 0)), np.zeros(model.n_dofs), 0.0, 0.0)
    peak = np.asarray(model.damping_scale, dtype=float) ** 2
    if not (np.all(np.isfinite(peak)) and np.all(peak > 0.0)):
        raise InputError("radiation model: damping_scale must be positive (the peak diagonal damping) for a storage "
                         "function; refit it with lol.fit_radiation")
    failures = []
    for rel in EPSILONS:
        eps = rel * peak
        try:
            # scipy's form A^T X + X A - (X B + S) R^-1 (B^T X + S^T) + Q = 0 with S = -C^T, R = -2E
            p = solve_continuous_are(a, b, np.zeros((n, n)), -2.0 * np.diag(eps), s=-c.T)
        except (np.linalg.LinAlgError, ValueError) as exc:
            failures.append(f"{rel:g}: {exc}")
            continue
        p = 0.5 * (p + p.T)
        lyap = a.T @ p + p @ a
        gap = p @ b - c.T
        res = np.abs(lyap + (gap / (2.0 * eps)) @ gap.T).max() / max(np.abs(lyap).max(), 1e-300)
        lam = np.linalg.eigvalsh(p)
        if not (np.all(np.isfinite(p)) and lam[0] >= -1e-9 * max(lam[-1], 0.0) and res < 1e-6):
            failures.append(f"{rel:g}: P not positive semi-definite (eigenvalues {lam[0]:.3g} .. {lam[-1]:.3g}) or "
                            f"residual {res:.2g}")
            continue
        return StorageFunction(coords, p, eps, rel, float(res))
    raise InputError("radiation model: no storage function, the model is not passive to within a feed-through of "
                     f"{EPSILONS[-1]:g} x the peak damping (Riccati: {'; '.join(failures)}); check "
                     "RadiationModel.passivity() and refit with lol.fit_radiation")

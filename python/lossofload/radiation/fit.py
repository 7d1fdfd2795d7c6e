"""The fit of the radiation model (`fit_radiation`): Prony's method per element,
flipped unstable poles, passivity enforced and checked (see :mod:`lossofload.radiation`).
"""
from __future__ import annotations

import math
from collections.abc import Sequence
from typing import cast

import numpy as np

from ..errors import InputError
from .hydrodata import NONPASSIVE_TOL, HydroData, passive_data
from .model import ElementFit, RadiationModel
from .passivity import enforce_passivity
from .prony import flip_unstable, prony, prony_step
from .refine import ElementData, refine_fit
from .retardation import UNDAMPED_RTOL, RetardationFunctions, retardation_functions, significant_elements


def fit_radiation(hydro: HydroData, order: int | Sequence[Sequence[int]] = 14, *,
                  t_max: float | None = None, n_samples: int | None = None, drop_tol: float = 1e-3,
                  n_check: int = 4000, check_range: tuple[float, float] | None = None,
                  passivity: bool = True, max_iter: int = 40, max_damping_change: float = 0.1,
                  zero_slope: bool = True, kernel: RetardationFunctions | None = None,
                  nonpassive: str = "raise", refine: bool = True, kernel_tol: float = 1e-3) -> RadiationModel:
    """Identify a stable, passive state-space model of the radiation memory force.

    Parameters
    ----------
    hydro : HydroData with A_inf.
    order : Prony order per element (number of poles, a pair counting two), one int for
        all or an (n, n) array. The seed uses 14 for all 36 elements.
    t_max : length of the fitted kernel [s]; default that of `retardation_functions`.
    n_samples : equally spaced kernel samples on [0, t_max] fitted by Prony; default
        from the step of `prony_step` (denser sampling makes Prony's linear
        prediction worse conditioned and biases the poles: on the cylinder, order 6,
        40 samples over 5.4 s fit K to 0.6 % of its peak, 300 samples to 1.5 %).
    drop_tol : elements with max |K_ij| below drop_tol * sqrt(max|K_ii| max|K_jj|) are
        dropped (zero).
    n_check, check_range : the passivity check grid, logarithmic, default from 1/3000 to
        10 x the last BEM frequency (1e-3 to 30 rad/s for the demo ship), n_check points,
        plus w = 0: relative to the data's frequencies, so that Froude-scaled data are
        checked on the Froude-scaled grid.
    passivity : enforce passivity (Section 2.5.4). Without it the model is returned as
        fitted and flipped (is_passive() tells).
    max_iter, max_damping_change : limits of the enforcement (`enforce_passivity`).
    zero_slope : constrain every element's fit to K'(0) = 0, as the exact kernel (see
        `prony`); False gives the plain least-squares residues of eq. (2.92).
    nonpassive : with ``passivity``, the data are checked first: where B(omega) is not
        positive semi-definite beyond `NONPASSIVE_TOL` (1e-3 of the diagonal scales; BEM
        noise stays near 1e-5) no passive model can follow them. "raise" (default):
        PassivityError naming the frequencies and DOFs; "drop": they are dropped with a
        HydroDataWarning (see `lossofload.radiation.hydrodata.passive_data`).
    refine : after Prony, refine each element's poles and residues by least squares
        against the BEM damping, the BEM added mass and the kernel together
        (:mod:`lossofload.radiation.refine`), same number of states. False gives Prony's
        fit as the dissertation has it.
    kernel_tol : the refinement may not make an element's kernel error larger than
        its Prony fit's or than `kernel_tol` (relative to the kernel's peak), whichever
        is larger (`refine_fit`).

    Every element records its kernel, damping and added-mass errors before
    (``prony_*``) and after the passivity enforcement (`_measure`, `fit_report`).
    Symmetric data give symmetric fits: K_ij is fitted for i <= j and the (j, i)
    element copies it. Raises PassivityError if the model cannot be made passive.
    """
    if passivity:  # data that are not passive themselves: refuse, or drop those frequencies
        checked = passive_data(hydro, nonpassive, NONPASSIVE_TOL)
        if checked is not hydro and kernel is not None:
            raise InputError(f"{hydro.source}: nonpassive='drop' dropped frequencies, but kernel= was computed "
                             "from all of them: pass a kernel of hydro.drop_frequencies(...) instead")
        hydro = checked
    if hydro.added_mass_inf is None:
        raise InputError(f"{hydro.source}: added_mass_inf is needed (read_* estimate it when missing)")
    n = hydro.n_dofs
    # np.isscalar narrows to numpy's scalar union, which int() does not take: a scalar order is an int here
    if isinstance(order, (bool, np.bool_)) or (np.isscalar(order) and not isinstance(order, (int, np.integer))):
        raise InputError(f"order must be a whole number of poles per element (the seed's 14), got {order!r}")
    orders = np.full((n, n), int(cast(int, order))) if np.isscalar(order) else np.asarray(order, dtype=int)
    if orders.shape != (n, n):
        raise InputError(f"order must be an int or an ({n}, {n}) array, got shape {orders.shape}")
    if np.any(orders < 0) or not np.any(orders > 0):
        got = f"{int(orders[0, 0])}" if np.isscalar(order) else f"an array with {int((orders > 0).sum())} entries > 0"
        raise InputError(f"order must be >= 1 (0 only for single elements of an array, to drop them), got {got}: "
                         "a model without memory is no radiation model (leave radiation out instead)")
    if not (kernel_tol >= 0.0):
        raise InputError(f"kernel_tol must be a non-negative fraction of the kernel's peak, got {kernel_tol}")
    if kernel is None:
        kernel = retardation_functions(hydro, t_max=t_max, drop_tol=drop_tol)
    if n_samples is None:
        dt_fit = prony_step(hydro)
        n_samples = int(math.ceil(kernel.time[-1] / dt_fit)) + 1
    n_samples = max(int(n_samples), 2 * int(np.max(orders)) + 2)
    t_fit = np.linspace(0.0, kernel.time[-1], n_samples)
    dt_fit = float(t_fit[1] - t_fit[0])
    k_fit = kernel.at(t_fit)
    peak = np.max(np.abs(k_fit), axis=0)
    keep = significant_elements(np.diagonal(peak), peak, drop_tol)
    w_last = float(hydro.omega[-1])
    lo, hi = check_range if check_range is not None else (w_last / 3000.0, 10.0 * w_last)
    omega_check = np.concatenate([[0.0], np.geomspace(lo, hi, n_check)])
    b_diag = np.max(np.abs(np.diagonal(hydro.radiation_damping, axis1=1, axis2=2)), axis=0)
    if np.max(b_diag) <= 0:
        raise InputError(f"{hydro.source}: no radiation damping at all")
    # A DOF without radiation damping (yaw of an axisymmetric body) has no memory: none of
    # its elements is fitted, and it is left out of the scaling of the passivity check.
    undamped = b_diag <= UNDAMPED_RTOL * np.max(b_diag)
    keep &= ~undamped[:, None] & ~undamped[None, :]
    b_diag = np.where(undamped, 1.0, b_diag)
    elements = []
    for i in range(n):
        for j in range(i, n):
            if not keep[i, j] or orders[i, j] == 0:
                continue
            poles, residues, pair = prony(k_fit[:, i, j], dt_fit, orders[i, j], zero_slope=zero_slope)
            poles, residues, flipped = flip_unstable(poles, residues)
            if refine:
                data = _element_data(hydro, i, j, t_fit, k_fit)
                poles, residues = refine_fit(data, poles, residues, pair, zero_slope, kernel_tol)
            origin = np.where(flipped, "flipped", "prony").astype(object)
            fit = ElementFit(i, j, poles, residues, pair, origin)
            elements.append(fit)
            if j != i:
                elements.append(ElementFit(j, i, poles.copy(), residues.copy(), pair.copy(), origin.copy()))
    elements.sort(key=lambda e: (e.influenced, e.radiating))
    model = RadiationModel(dofs=hydro.dofs, elements=elements, added_mass_inf=hydro.added_mass_inf.copy(),
                           reference_point=hydro.reference_point.copy(), omega_check=omega_check,
                           damping_scale=np.sqrt(b_diag), omega_data=hydro.omega.copy(), source=hydro.source)
    model.passivity_margin = float(min(np.min(model.min_eigenvalue()), model.asymptotic_margin()))
    _measure(model, hydro, t_fit, k_fit, prony=True)
    if passivity:
        model = enforce_passivity(model, max_iter=max_iter, max_damping_change=max_damping_change)
    _measure(model, hydro, t_fit, k_fit, prony=False)
    return model


def _measure(model: RadiationModel, hydro: HydroData, t: np.ndarray, k: np.ndarray, prony: bool) -> None:
    """Kernel, damping and added-mass error of every element (`ElementData.errors`: the
    kernel on the fitted samples, B and A at the BEM frequencies, relative to the
    element's peak |K|, |B| and |A - A_inf|)."""
    for e in model.elements:
        de, ae, ke = _element_data(hydro, e.influenced, e.radiating, t, k).errors(e.poles, e.residues, e.pair)
        if prony:
            e.prony_kernel_error, e.prony_damping_error, e.prony_added_mass_error = ke, de, ae
        e.kernel_error, e.damping_error, e.added_mass_error = ke, de, ae


def _element_data(hydro: HydroData, i: int, j: int, t: np.ndarray, k: np.ndarray) -> ElementData:
    assert hydro.added_mass_inf is not None
    return ElementData(hydro.omega, hydro.radiation_damping[:, i, j],
                       hydro.added_mass[:, i, j] - hydro.added_mass_inf[i, j], t, k[:, i, j])

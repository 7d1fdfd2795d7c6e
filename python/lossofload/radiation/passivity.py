"""Passivity of the radiation model: its enforcement by the policy of Section 2.5.4
(`enforce_passivity`, eqs. 2.96-2.113) and `PassivityError` when it fails.
"""
from __future__ import annotations

import math

import numpy as np

from ..errors import InputError, PassivityError
from .model import ElementFit, RadiationModel


def _lorentz_pair(sigma: float, omega0: float, omega: np.ndarray) -> np.ndarray:
    """Re H of a pair with poles -sigma +- i omega0 and unit real residue."""
    return sigma / (sigma ** 2 + (omega - omega0) ** 2) + sigma / (sigma ** 2 + (omega + omega0) ** 2)


def _diagonal_corrections(fit: ElementFit, omega: np.ndarray, shift: float, margin: float,
                          band_max: float):
    """One-DOF enforcement of b_ii(w) - shift >= 0 (eqs. 2.96-2.113), 'subsequent' variant:
    high-frequency correction first, then low-frequency on the corrected curve.

    Low frequency (eqs. 2.97, 2.99-2.102): w_l the last zero of b below the peak,
    b_l = min b below w_l; a real pole a_l = -sqrt(3) w_l with residue
    c_l = -4 w_l b_l / sqrt(3) > 0, whose real part 4/3 |b_l| ... |b_l| at w_l is
    decreasing, so it covers the whole band [0, w_l].

    High frequency (eqs. 2.98, 2.108, 2.110-2.112): w_min, b_h the minimum of b above
    the peak, s = sum Re(a c). The pole pair is the text's a_h = -sqrt(s / -b_h) +-
    i w_min (with s <= 0, step 4 of the policy: sigma = -min Re a_k), unless a pair
    of another centre and width (searched on a small grid, |a| at most 3 x the BEM
    range or the fastest fitted pole) covers the violation at a smaller cost: the
    larger of the damping added inside the BEM band (up to `band_max`, relative to
    the peak of b) and the pair's contribution 2 c_r to K(0) (relative to K(0)).
    The residue is taken real here -- the text's complex residue (2.109) is not
    legible in our copy, and an imaginary part can make the correction negative
    somewhere -- so the correction's real part is a sum of two Lorentzians, positive
    everywhere: it can create no new violation. It is scaled to cover every negative
    value of b above the peak on the check grid, and so that the corrected s is
    negative (the asymptote -s / w^2 then positive).

    `shift` (a number or one value per grid frequency) is kept for the text's variant
    of step 6; `enforce_passivity` calls this with shift = 0.
    """
    b = fit.transfer(omega).real - shift
    s_total = fit.high_frequency_slope()
    peak = int(np.argmax(b))
    states: tuple[list[complex], list[float], list[bool], list[str]] = ([], [], [], [])

    def add(pole: complex, residue: float, is_pair: bool, origin: str) -> None:
        states[0].append(pole)
        states[1].append(residue)
        states[2].append(is_pair)
        states[3].append(origin)

    above = np.arange(omega.size) > peak
    neg_above = above & (b < margin)
    if np.any(neg_above) or s_total > 0:
        if np.any(neg_above):
            k_min = int(np.argmin(np.where(above, b, np.inf)))
        else:
            k_min = omega.size - 1
        omega_min, b_h = float(omega[k_min]), float(min(b[k_min], -margin))
        if s_total > 0:
            sigma_text = math.sqrt(s_total / -b_h)  # eq. (2.108)
        else:
            sigma_text = float(-np.min(fit.poles.real))  # step 4 of the policy
        pole_cap = max(3.0 * band_max, float(np.max(np.abs(fit.poles))))
        in_band = omega <= band_max
        b_band = max(float(np.max((b + shift)[in_band])) if np.any(in_band) else 0.0, margin)
        k0 = max(abs(float(fit.impulse_response(np.zeros(1))[0])), margin)
        best: tuple[float, float, float, float, np.ndarray] | None = None
        # The text's pole first; then a small search over centre and width for the pair
        # that covers the violation with the least damping added inside the BEM band
        # (a narrow pair must be scaled up enormously to reach a wide violation band).
        centres = np.unique(np.concatenate([[omega_min], np.geomspace(max(omega[peak], omega[1]), pole_cap, 8)]))
        for omega0 in centres:
            for sigma in np.concatenate([[sigma_text], np.geomspace(1e-2 * omega0, pole_cap, 24)]):
                if not (0 < sigma and math.hypot(sigma, omega0) <= pole_cap * (1 + 1e-12)) and sigma != sigma_text:
                    continue
                phi = _lorentz_pair(sigma, omega0, omega)
                need = np.where(neg_above, (margin - b) / phi, 0.0)
                c_r = max(float(np.max(need)),
                          (s_total * (1.0 + 1e-3) + margin) / (2.0 * sigma) if s_total > 0 else 0.0)
                # relative damping added in the band, and the pair's share 2 c_r of K(0)
                added = float(np.max(c_r * phi[in_band])) if np.any(in_band) else c_r / sigma
                cost = max(added / b_band, 2.0 * c_r / k0)
                if best is None or cost < best[0]:
                    best = (cost, sigma, omega0, c_r, phi)
        assert best is not None  # the text's pole (sigma_text) is always a candidate
        _, sigma, omega0, c_r, phi = best
        if c_r > 0:
            add(-sigma + 1j * omega0, c_r, True, "high-frequency")
            b = b + c_r * phi
    below = np.arange(omega.size) < peak
    neg_below = below & (b < margin)
    if np.any(neg_below):
        k_l = int(np.nonzero(neg_below)[0][-1])
        omega_l = float(max(omega[k_l], np.min(omega[omega > 0])))  # w = 0 itself needs a pole off 0
        b_l = float(np.min(b[:k_l + 1]) - margin)
        p = math.sqrt(3.0) * omega_l
        c_l = -4.0 * omega_l * b_l / math.sqrt(3.0)
        psi = p / (omega ** 2 + p ** 2)
        cover = float(np.max(np.where(neg_below, (margin - b) / psi, 0.0)))
        add(-p + 0j, max(c_l, cover), False, "low-frequency")
    return states


def _coupled_bumps(deficit: np.ndarray, omega: np.ndarray):
    """Pole pairs with real residues whose (positive) real parts cover `deficit` >= 0, one
    per contiguous band where it is positive: centred at the band's largest deficit,
    half-width that of the band (at least 10 % of the centre frequency, and at least
    the first positive grid frequency), scaled to cover the band."""
    on = deficit > 0
    first = float(np.min(omega[omega > 0]))
    bumps = []
    k = 0
    while k < omega.size:
        if not on[k]:
            k += 1
            continue
        lo = k
        while k + 1 < omega.size and on[k + 1]:
            k += 1
        hi = k
        band = slice(lo, hi + 1)
        centre = lo + int(np.argmax(deficit[band]))
        omega0 = float(omega[centre])
        sigma = max(0.5 * float(omega[hi] - omega[lo]), 0.1 * omega0, first)
        phi = _lorentz_pair(sigma, omega0, omega)
        c_r = float(np.max(deficit[band] / phi[band]))
        bumps.append((-sigma + 1j * omega0, c_r, c_r * phi))
        k += 1
    return bumps


def enforce_passivity(model: RadiationModel, *, max_iter: int = 40, tol: float = 1e-9,
                      margin: float = 1e-6, max_damping_change: float = 0.1,
                      cover: float = 2.0, clearance: float = 1e-5) -> RadiationModel:
    """Make `model` passive by the policy of Section 2.5.4; raise if it fails.

    Steps 1-5 of the text with Delta b_ii = 0: the one-DOF enforcement of every
    diagonal element, b_ii(w) >= 0 (`_diagonal_corrections`, eqs. 2.96-2.113).
    Step 6, the coupled system: while the smallest eigenvalue of D Re H D (D =
    diag(1 / damping_scale)) on the check grid, or of its asymptote, is negative,
    raise the diagonal damping where it is negative -- by `cover` times the shortfall
    from `clearance` times the DOF's share of the violating eigenvector, on the
    violating band widened by +-10 % in frequency -- and check again.

    This departs from the text in how Delta b_ii is raised. The text raises a
    constant Delta b_ii and re-runs the one-DOF enforcement on b_ii - Delta b_ii; that
    adds damping only where b_ii falls below Delta b_ii, i.e. only once Delta b_ii
    exceeds the diagonal at the violating frequency, and then at every frequency up to
    the end of the grid. On the 6-DOF barge of the tests (a heave-roll violation at
    0.6 rad/s, where both diagonals are large) that piled damping onto all diagonals,
    changing their kernels by 20-50 % of their peaks. Here each round adds, per DOF
    and violating band, a pole pair with a real residue (`_coupled_bumps`) whose real
    part covers the deficit on that band: positive at every frequency, it cannot create a
    violation, and the smallest eigenvalue rises where it was negative.

    A result that changes some B_ii by more than `max_damping_change` of its peak over
    the BEM frequencies (`omega_data`) is refused with PassivityError: the correction
    would then be the model rather than a repair of it. `margin` is the clearance the
    one-DOF stage aims at, in the scaled units.
    """
    if max_iter < 0:
        raise InputError(f"max_iter must be >= 0, got {max_iter}")
    n = model.n_dofs
    scale2 = model.damping_scale ** 2
    omega = model.omega_check
    band_max = float(model.omega_data[-1]) if model.omega_data.size else float(omega[-1]) / 10.0
    elements = {}
    for e in model.elements:
        if e.influenced == e.radiating:
            i = e.influenced
            poles, residues, pair, origin = _diagonal_corrections(e, omega, 0.0, margin * scale2[i], band_max)
            e = e.with_states(poles, residues, pair, origin) if poles else e
        elements[(e.influenced, e.radiating)] = e
    added = np.zeros(n)
    d = 1.0 / model.damping_scale
    log_step = float(np.median(np.diff(np.log(omega[omega > 0]))))
    spread = max(1, int(round(math.log(1.1) / log_step)))
    for it in range(max_iter + 1):
        candidate = RadiationModel(
            dofs=model.dofs, elements=list(elements.values()), added_mass_inf=model.added_mass_inf,
            reference_point=model.reference_point, omega_check=omega, damping_scale=model.damping_scale,
            passivity_iterations=it, diagonal_shift=added * scale2, omega_data=model.omega_data,
            source=model.source)
        lam = candidate.passivity()
        candidate.passivity_margin = float(min(np.min(lam), candidate.asymptotic_margin()))
        if candidate.is_passive(tol):
            w_data = model.omega_data if model.omega_data.size else omega
            before = np.diagonal(model.damping(w_data), axis1=1, axis2=2)
            after = np.diagonal(candidate.damping(w_data), axis1=1, axis2=2)
            change = np.max(np.abs(after - before), axis=0) / scale2
            candidate.damping_change = float(np.max(change))
            if candidate.damping_change > max_damping_change:
                k = int(np.argmax(change))
                raise PassivityError(
                    f"{model.source}: making the radiation model passive changes the {model.dofs[k]} damping "
                    f"by {change[k]:.1%} of its peak (limit max_damping_change = {max_damping_change:.0%}); "
                    "the couplings are too large for the diagonals (check the data, the order, t_max)")
            return candidate
        if it == max_iter:
            break
        # Step 6: raise the diagonals where the coupled system is not passive.
        m = candidate.damping(omega) * d[None, :, None] * d[None, None, :]
        vals, vecs = np.linalg.eigh(0.5 * (m + np.swapaxes(m, 1, 2)))
        # aim at a clearance of `clearance` where the eigenvalue is short of it, so that
        # the dips between grid points stay positive too
        violation = np.where(vals[:, 0] < -tol, np.maximum(clearance - vals[:, 0], 0.0), 0.0)
        if not np.any(violation > 0):  # only the asymptote: cover the top of the grid
            violation[-1] = -candidate.asymptotic_margin() + clearance
            vecs[-1, :, 0] = 1.0 / math.sqrt(n)
        deficit = cover * violation[None, :] * vecs[:, :, 0].T ** 2
        # widen each band by +-10 % in frequency: fewer, broader corrections
        widened = deficit.copy()
        for k in range(1, spread + 1):
            widened[:, k:] = np.maximum(widened[:, k:], deficit[:, :-k])
            widened[:, :-k] = np.maximum(widened[:, :-k], deficit[:, k:])
        deficit = widened
        in_band = omega <= band_max
        for i in range(n):
            bumps = _coupled_bumps(np.where(deficit[i] > margin * 1e-3, deficit[i], 0.0), omega)
            if not bumps:
                continue
            total = sum(b[2] for b in bumps)
            added[i] += float(np.max(total[in_band])) if np.any(in_band) else 0.0
            elements[(i, i)] = elements[(i, i)].with_states(
                [b[0] for b in bumps], [b[1] * scale2[i] for b in bumps], [True] * len(bumps),
                ["coupled"] * len(bumps))
    raise PassivityError(
        f"{model.source}: radiation model not passive after {max_iter} iterations of the policy of "
        f"Section 2.5.4 (margin {candidate.passivity_margin:.3g}); try another order or t_max")

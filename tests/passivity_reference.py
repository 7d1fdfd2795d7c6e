"""A dense scan of a radiation model's passivity, independent of the exact test, and the
check that the two agree (`assert_certificate_agrees`, used on every fit of the tests).

The scan evaluates H(i w) from the state layout handed to the Rust core
(`RadiationModel.state_arrays`: sum over the states of an element of c / (i w - a), plus
the conjugate of a pair), not from `RadiationModel.transfer`, at 100,000 logarithmic
frequencies from 1e-4 x the slowest pole to 10 x the larger of the check grid's end and
the fastest pole (and w = 0), and takes the smallest eigenvalue of the Hermitian part of
D H D per frequency.
"""
from __future__ import annotations

import numpy as np

SCAN_POINTS = 100_000
SLACK = 1e-12  # rounding of the two evaluations of lambda, in the scaled units (eps is 1e-9)


def dense_scan(model, n: int = SCAN_POINTS) -> tuple[np.ndarray, np.ndarray]:
    """(omega, smallest eigenvalue of Herm D H(i omega) D) on the scan's grid."""
    arrays = model.state_arrays()
    pole, residue = arrays["pole"], arrays["residue"]
    pair = arrays["weight"] == 2.0
    m = model.n_dofs
    slow = float(np.min(np.abs(pole))) if pole.size else 1.0
    top = 10.0 * max(float(model.omega_check[-1]), model.fastest_pole(), 1.0)
    omega = np.concatenate([[0.0], np.geomspace(1e-4 * slow, top, n - 1)])
    # the states come element by element (state_arrays): one sum over each element's run
    flat = arrays["influenced"] * m + arrays["radiating"]
    starts = np.flatnonzero(np.diff(flat, prepend=-1))
    d = 1.0 / np.asarray(model.damping_scale, dtype=float)
    lam = np.empty(omega.size)
    for start in range(0, omega.size, 4096):
        iw = 1j * omega[start:start + 4096, None]
        g = residue / (iw - pole) + np.where(pair, np.conj(residue) / (iw - np.conj(pole)), 0.0)
        h = np.zeros((iw.shape[0], m * m), dtype=complex)
        if pole.size:
            h[:, flat[starts]] = np.add.reduceat(g, starts, axis=1)
        h = h.reshape(-1, m, m)
        if np.array_equal(h, np.swapaxes(h, 1, 2)):  # symmetric: the Hermitian part is Re h
            h = h.real
        h = h * d[None, :, None] * d[None, None, :]
        lam[start:start + 4096] = np.linalg.eigvalsh(0.5 * (h + np.conj(np.swapaxes(h, 1, 2))))[:, 0]
    return omega, lam


def assert_certificate_agrees(model, eps: float = 1e-9):
    """The exact test (`RadiationModel.passivity(eps)`) and the dense scan agree: every scan
    point below -eps lies in a band of the certificate; every band's worst point is inside
    it, below -eps and at least as low as the scan finds there; every band wider than three
    scan steps holds scan points below -eps; `passive` is no band (with stable poles and a
    passive asymptote). Returns the certificate."""
    cert = model.passivity(eps)
    omega, lam = dense_scan(model)
    inside = np.zeros(omega.size, dtype=bool)
    step = float(np.log(omega[2] / omega[1]))
    for band in cert.bands:
        assert band.lo <= band.omega_worst <= band.hi and band.worst < -eps, band
        grace = 1e-9 * max(band.hi, 1.0)
        here = (omega >= band.lo - grace) & (omega <= band.hi + grace)
        inside |= here
        if np.any(here):
            found = float(np.min(lam[here]))
            assert band.worst <= found + 1e-6 * abs(found) + SLACK, (band, found)
        if band.lo > 0 and np.log(band.hi / band.lo) > 3 * step:
            assert np.any(lam[here] < -eps), band
    missed = (lam < -eps - SLACK) & ~inside
    assert not np.any(missed), (f"the scan finds lambda < -eps outside the certificate's bands at "
                                f"{omega[missed][:5]} rad/s (lambda {lam[missed][:5]}); bands {cert.bands}")
    stable = all(bool(np.all(e.poles.real < 0)) for e in model.elements)
    assert cert.stable == stable
    assert cert.passive == (not cert.bands and stable and model.asymptotic_margin() >= -eps)
    if cert.passive:
        assert np.min(lam) >= -eps - SLACK
    return cert

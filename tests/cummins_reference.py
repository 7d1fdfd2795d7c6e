"""NumPy reference of the radiation memory in the time domain, for tests and for the Rust port.

Linear Cummins equation of a body with linear hydrostatics (eq. 2.76 without
excitation), in the coordinates of the radiation data:

    (M + A_inf) x'' + mu(t) + C x = 0,   mu(t) = int_0^t K(tau) x'(t - tau) dtau

with mu from either

- the state-space model (`simulate_state_space`): states of `RadiationModel.state_arrays`,
  ``s_k' = a_k s_k + v[radiating_k]``, ``mu_i = sum weight_k Re(c_k s_k)``, integrated
  together with x and v by RK4: the states by the integrating-factor (Lawson) RK4 on
  the body's stages, the update the Rust core performs (``scheme="lawson"``), or all
  by the classic RK4 of the same equations (``scheme="rk4"``); or
- the convolution (`simulate_convolution`): K sampled at the time step over a stated
  memory length, trapezoidal rule in tau, and the implicit trapezoidal rule (Newmark,
  average acceleration) in t, solved exactly per step since everything is linear.

Both are second order or better in dt; they are references, not production loops.
"""
from __future__ import annotations

import numpy as np
from lossofload.radiation.model import RadiationModel


def _as_matrix(x, n):
    x = np.asarray(x, dtype=float)
    return x.reshape(n, n) if x.size == n * n else np.diag(np.broadcast_to(x, (n,)))


def state_space_rates(states: np.ndarray, velocity: np.ndarray, arrays: dict) -> np.ndarray:
    """ds_k/dt = a_k s_k + v[radiating_k] (complex states, one per pair)."""
    return arrays["pole"] * states + velocity[arrays["radiating"]]


def state_space_force(states: np.ndarray, arrays: dict, n_dofs: int) -> np.ndarray:
    """mu_i = sum over states of element (i, .) of weight_k Re(c_k s_k)."""
    contrib = arrays["weight"] * (arrays["residue"] * states).real
    return np.bincount(arrays["influenced"], weights=contrib, minlength=n_dofs)


def simulate_state_space(model: RadiationModel, mass, stiffness, x0, v0=None, *, t_end: float, dt: float,
                         scheme: str = "lawson"):
    """RK4 of the Cummins equation with the state-space memory. Returns (t, x, v), x and v
    of shape (n_t, n). ``scheme``: "lawson" steps the states relative to their free
    response (RK4 on ``e^(-a (t - t_n)) s``, exact without input), "rk4" steps them with
    the body by the classic RK4."""
    if scheme not in ("lawson", "rk4"):
        raise ValueError(f"scheme must be 'lawson' or 'rk4', got {scheme!r}")
    n = model.n_dofs
    m_total = _as_matrix(mass, n) + model.added_mass_inf
    m_inv = np.linalg.inv(m_total)
    c = _as_matrix(stiffness, n)
    arrays = model.state_arrays()
    if np.any(np.abs(arrays["pole"]) * dt > 2.5):
        raise ValueError(f"dt = {dt} s too large for the fastest pole |a| = {np.max(np.abs(arrays['pole'])):.3g} 1/s "
                         "(RK4 needs |a| dt < 2.8)")
    n_steps = int(round(t_end / dt))
    x = np.asarray(x0, dtype=float).reshape(n).copy()
    v = np.zeros(n) if v0 is None else np.asarray(v0, dtype=float).reshape(n).copy()
    s = np.zeros(arrays["pole"].size, dtype=complex)
    xs, vs = np.empty((n_steps + 1, n)), np.empty((n_steps + 1, n))
    xs[0], vs[0] = x, v
    e, e_half = np.exp(arrays["pole"] * dt), np.exp(arrays["pole"] * dt / 2)
    rad = arrays["radiating"]

    def body(x, v, s):
        return v, m_inv @ (-c @ x - state_space_force(s, arrays, n))

    def rates(x, v, s):
        return (*body(x, v, s), state_space_rates(s, v, arrays))

    for k in range(n_steps):
        if scheme == "rk4":
            k1 = rates(x, v, s)
            k2 = rates(x + 0.5 * dt * k1[0], v + 0.5 * dt * k1[1], s + 0.5 * dt * k1[2])
            k3 = rates(x + 0.5 * dt * k2[0], v + 0.5 * dt * k2[1], s + 0.5 * dt * k2[2])
            k4 = rates(x + dt * k3[0], v + dt * k3[1], s + dt * k3[2])
            s = s + dt / 6 * (k1[2] + 2 * k2[2] + 2 * k3[2] + k4[2])
        else:
            # the states at each stage from their free response and the stage velocities
            k1 = body(x, v, s)
            v1 = v + 0.5 * dt * k1[1]
            k2 = body(x + 0.5 * dt * k1[0], v1, e_half * (s + 0.5 * dt * v[rad]))
            v2 = v + 0.5 * dt * k2[1]
            k3 = body(x + 0.5 * dt * k2[0], v2, e_half * s + 0.5 * dt * v1[rad])
            v3 = v + dt * k3[1]
            k4 = body(x + dt * k3[0], v3, e * s + dt * e_half * v2[rad])
            s = e * (s + dt / 6 * v[rad]) + e_half * (dt / 3) * (v1[rad] + v2[rad]) + dt / 6 * v3[rad]
        x = x + dt / 6 * (k1[0] + 2 * k2[0] + 2 * k3[0] + k4[0])
        v = v + dt / 6 * (k1[1] + 2 * k2[1] + 2 * k3[1] + k4[1])
        xs[k + 1], vs[k + 1] = x, v
    return np.arange(n_steps + 1) * dt, xs, vs


def simulate_convolution(kernel_samples: np.ndarray, added_mass_inf, mass, stiffness, x0, v0=None, *,
                         t_end: float, dt: float):
    """Implicit trapezoidal rule with the convolution memory.

    ``kernel_samples[k]`` = K(k dt), shape (n_mem, n, n) (or (n_mem,) for one DOF): the
    memory length is (n_mem - 1) dt, longer history is dropped. mu(t_{n+1}) =
    dt [K_0 v_{n+1} / 2 + sum_{k=1}^{n} K_k v_{n+1-k} + K_{n+1} v_0 / 2] (trapezoid in
    tau, end term only while inside the memory). Returns (t, x, v).
    """
    kern = np.asarray(kernel_samples, dtype=float)
    if kern.ndim == 1:
        kern = kern[:, None, None]
    n_mem, n = kern.shape[0], kern.shape[1]
    m_total = _as_matrix(mass, n) + _as_matrix(added_mass_inf, n)
    c = _as_matrix(stiffness, n)
    n_steps = int(round(t_end / dt))
    xs, vs = np.zeros((n_steps + 1, n)), np.zeros((n_steps + 1, n))
    xs[0] = np.asarray(x0, dtype=float).reshape(n)
    vs[0] = 0.0 if v0 is None else np.asarray(v0, dtype=float).reshape(n)
    lhs = m_total + 0.25 * dt * dt * c + 0.5 * dt * 0.5 * dt * kern[0]
    lhs_inv = np.linalg.inv(lhs)
    # kern_rev[k] = K_{n_mem-1-k}: history dot product as one tensordot per step
    mu = np.zeros(n)
    force = -c @ xs[0] - mu
    for step in range(n_steps):
        m1 = step + 1  # index of the new time
        lags = min(m1, n_mem - 1)  # k = 1 .. lags
        past = vs[m1 - lags:m1][::-1]  # v_{m1-1}, ..., v_{m1-lags}
        hist = np.einsum("kij,kj->i", kern[1:lags + 1], past)
        if m1 <= n_mem - 1:  # the k = m1 term (v_0) carries the end weight 1/2
            hist -= 0.5 * kern[m1] @ vs[0]
        hist *= dt
        rhs = m_total @ vs[step] + 0.5 * dt * (force - c @ (xs[step] + 0.5 * dt * vs[step]) - hist)
        v_new = lhs_inv @ rhs
        x_new = xs[step] + 0.5 * dt * (vs[step] + v_new)
        mu = 0.5 * dt * kern[0] @ v_new + hist
        force = -c @ x_new - mu
        xs[m1], vs[m1] = x_new, v_new
    return np.arange(n_steps + 1) * dt, xs, vs

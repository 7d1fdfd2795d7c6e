"""The real LTI realisation of a fitted radiation model: x' = A x + B v, mu = C x, its
states from the model's complex-diagonal ones (used by the storage function, the exact
passivity test and the export to other tools)."""
from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:
    from .model import RadiationModel


def real_realisation(model: RadiationModel) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """The model as a real LTI system x' = A x + B v, mu = C x (no D term), its states in
    the order of `RadiationModel.state_arrays`.

    A real pole is one real state; a conjugate pair carried as one complex state
    x = x_r + i x_i becomes two real states with
    ``[x_r, x_i]' = [[Re a, -Im a], [Im a, Re a]] [x_r, x_i] + [v_j, 0]`` and
    ``mu_i += 2 (Re c x_r - Im c x_i)``. Returns (A, B, C, coordinates): B of shape
    (n_real, n_dofs), C (n_dofs, n_real), and per real state its coordinate 2 k (the
    real part of carried state k of `state_arrays`) or 2 k + 1 (its imaginary part).
    """
    arrays = model.state_arrays()
    pair = arrays["weight"] == 2.0
    coords = np.sort(np.concatenate([2 * np.arange(pair.size), 2 * np.flatnonzero(pair) + 1]))
    k, imag = coords // 2, coords % 2 == 1
    a, c = arrays["pole"][k], arrays["residue"][k]
    n = coords.size
    a_mat = np.diag(a.real)
    # the 2x2 block of a pair: its imaginary row/column follows its real one
    im_rows = np.flatnonzero(imag)
    a_mat[im_rows - 1, im_rows] = -a.imag[im_rows]
    a_mat[im_rows, im_rows - 1] = a.imag[im_rows]
    b_mat = np.zeros((n, model.n_dofs))
    real_rows = np.flatnonzero(~imag)
    b_mat[real_rows, arrays["radiating"][k[real_rows]]] = 1.0
    c_mat = np.zeros((model.n_dofs, n))
    c_mat[arrays["influenced"][k], np.arange(n)] = np.where(imag, -2.0 * c.imag, np.where(pair[k], 2.0, 1.0) * c.real)
    return a_mat, b_mat, c_mat, coords


def real_state_space(model: RadiationModel) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """`real_realisation` with the states grouped by radiating DOF j (the input they
    integrate), in DOF order, then by influenced DOF; returns (A, B, C, states_per_dof)."""
    a_mat, b_mat, c_mat, coords = real_realisation(model)
    arrays = model.state_arrays()
    k = coords // 2
    order = np.lexsort((arrays["influenced"][k], arrays["radiating"][k]))  # stable within an element
    per_dof = np.bincount(arrays["radiating"][k], minlength=model.n_dofs)
    return a_mat[np.ix_(order, order)], b_mat[order], c_mat[:, order], per_dof

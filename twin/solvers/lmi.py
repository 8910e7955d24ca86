r"""The paper's LMI form (Eqs. 6 to 12), literally: vec(P), A_f, A_e, A and A+.

P = diag(P_1, ..., P_N) is the (k+1)N square description matrix and vec(P) its
column-major vectorisation, :math:`(k+1)^2 N^2` entries. The affine constraints

.. math::

    A \operatorname{vec}(P) = \begin{bmatrix} A_f \\ A_e \end{bmatrix} \operatorname{vec}(P)
    = \begin{bmatrix} 0 \\ w \end{bmatrix} = q

hold each block to the structure of Eq. 6 (A_f: equal diagonal, zero entries
between tangential rows, symmetry) and its entries to equilibrium (A_e: the
first diagonal entry :math:`\mu f_{iz}` carries :math:`\frac{1}{\mu}[z_i; r_i \times z_i]`,
the last row's tangential entries carry the tangent columns of G_i). The
flow of Eq. 16 projects onto null(A) with :math:`I - A^+ A`,
:math:`A^+ = A^T (A A^T)^{-1}`.

This is the paper's formulation, kept for ``paper-flow`` at small N; its size
grows as N^2, which is why the other solvers work per block.
"""

from __future__ import annotations

from functools import cached_property

import numpy as np
import scipy.linalg as la
import scipy.sparse as sp

from ..problem import ForceProblem

MAX_LITERAL_CONTACTS = 64
"""Largest N for which the literal 9N^2-column A is built."""


class PaperLMI:
    """vec(P), A and the projector I - A+ A of the paper for one fixture."""

    def __init__(self, problem: ForceProblem):
        self.problem = problem
        self.size = problem.size
        self.dim = problem.count * self.size  # side of P

    def vec_index(self, block: int, row: int, col: int) -> int:
        """Position of entry (row, col) of block P_i in the column-major vec(P)."""
        base = block * self.size
        return (base + col) * self.dim + (base + row)

    @cached_property
    def A_f(self) -> sp.csr_matrix:
        """Structure constraints of every block, A_f vec(P) = 0."""
        rows: list[int] = []
        cols: list[int] = []
        vals: list[float] = []
        r = 0
        k = self.size - 1

        def put(entries: list[tuple[int, int, float]]) -> None:
            nonlocal r
            for (row, col, value) in entries:
                rows.append(r)
                cols.append(col)
                vals.append(value)
            r += 1

        for i in range(self.problem.count):
            for j in range(k):  # equal diagonal
                put([(r, self.vec_index(i, j, j), 1.0), (r, self.vec_index(i, j + 1, j + 1), -1.0)])
            for j in range(k):  # zero between tangential rows
                for l in range(k):
                    if j != l:
                        put([(r, self.vec_index(i, j, l), 1.0)])
            for j in range(k):  # symmetry of the last row and column
                put([(r, self.vec_index(i, j, k), 1.0), (r, self.vec_index(i, k, j), -1.0)])
        return sp.csr_matrix((vals, (rows, cols)), shape=(r, self.dim**2))

    @cached_property
    def A_e(self) -> sp.csr_matrix:
        """Equilibrium of the entries, A_e vec(P) = w (objective units)."""
        blocks = self.problem.blocks
        k = self.size - 1
        A = sp.lil_matrix((6, self.dim**2))
        for i in range(self.problem.count):
            A[:, self.vec_index(i, 0, 0)] = blocks[i, :, 0:1] / self.problem.mu
            for j in range(k):
                A[:, self.vec_index(i, k, j)] = blocks[i, :, j + 1 : j + 2]
        return A.tocsr()

    @cached_property
    def A(self) -> sp.csr_matrix:
        return sp.vstack([self.A_f, self.A_e]).tocsr()

    @cached_property
    def _gram_factor(self) -> tuple[np.ndarray, bool]:
        gram = (self.A @ self.A.T).toarray()
        factor: tuple[np.ndarray, bool] = la.cho_factor(gram)
        return factor

    def pinv_times(self, v: np.ndarray) -> np.ndarray:
        """A+ v = A^T (A A^T)^-1 v."""
        out: np.ndarray = self.A.T @ la.cho_solve(self._gram_factor, v)
        return out

    def project(self, v: np.ndarray) -> np.ndarray:
        """(I - A+ A) v: the component of vec-space vector v in null(A)."""
        out: np.ndarray = v - self.pinv_times(self.A @ v)
        return out

    @property
    def q(self) -> np.ndarray:
        return np.concatenate([np.zeros(self.A_f.shape[0]), self.problem.wrench])

    # --- vec(P) <-> P-entry coordinates y = (mu f_z, t) ---------------------
    @cached_property
    def _scatter(self) -> np.ndarray:
        """vec indices of every block entry, (N, k+1, k+1)."""
        idx = np.empty((self.problem.count, self.size, self.size), dtype=int)
        for i in range(self.problem.count):
            for r in range(self.size):
                for c in range(self.size):
                    idx[i, r, c] = self.vec_index(i, r, c)
        return idx

    def vec(self, blocks_P: np.ndarray) -> np.ndarray:
        """vec(diag(P_1 ... P_N)) from the blocks (N, k+1, k+1)."""
        v = np.zeros(self.dim**2)
        v[self._scatter] = blocks_P
        return v

    def unvec(self, v: np.ndarray) -> np.ndarray:
        """The diagonal blocks (N, k+1, k+1) of vec(P)."""
        blocks: np.ndarray = v[self._scatter]
        return blocks

    def flow_direction(self, blocks_P: np.ndarray) -> np.ndarray:
        r"""Eq. 15, the projected flow of the blocks P.

        :math:`\operatorname{vec}(\dot P) = (I - A^+A)\operatorname{vec}(W_i P^{-2} - W_p I)`.
        """
        Pinv = np.linalg.inv(blocks_P)
        eye = np.broadcast_to(np.eye(self.size), blocks_P.shape)
        minus_grad = self.problem.wi * Pinv @ Pinv - self.problem.wp * eye
        return self.project(self.vec(minus_grad))

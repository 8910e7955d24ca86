r"""The clamping matrix G (Eq. 4) and what it can and cannot resist.

:math:`G = [G_1 \dots G_N] \in \mathbb{R}^{6 \times N(k+1)}` maps the stacked
contact components f to the wrench on the part, :math:`G f = w`. If G has rank
below 6, some wrench directions reach no clamp at all: the fixture cannot
resist them whatever the forces. Whether it can squeeze the part (force
closure, an internal force strictly inside every cone) is a cone program, see
:func:`twin.start.has_force_closure`.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .threads import single_blas_thread

_AXES = ("X0", "Y0", "Z0")


def clamping_matrix(blocks: np.ndarray) -> np.ndarray:
    """Stack wrench bases (N, 6, k + 1) into G, (6, N (k + 1)), contact-major columns."""
    count, _, size = blocks.shape
    return blocks.transpose(1, 0, 2).reshape(6, count * size)


@dataclass(frozen=True)
class GraspRank:
    """Rank of G and the wrench directions it cannot produce.

    Attributes:
        rank: Rank of G (6 for a fixture that can resist every wrench direction).
        unresisted: Orthonormal wrench directions outside the range of G, (6 - rank, 6),
            moments weighted by the reference length.
        reference_length_m: Length used to compare forces [N] with moments [N m].
    """

    rank: int
    unresisted: np.ndarray
    reference_length_m: float

    def describe(self) -> list[str]:
        """Plain-words names of the unresisted directions, e.g. ``"moment about X0"``."""
        return [describe_wrench_direction(d) for d in self.unresisted]


def grasp_rank(G: np.ndarray, reference_length_m: float, rtol: float = 1e-9) -> GraspRank:
    """Rank of G with forces and moments made comparable by ``reference_length_m``.

    Only the 6 x 6 left factor is needed: the SVD of the small triangular factor R of
    G^T = Q R has the singular values of G and its left singular vectors, at O(N) cost
    (the thin QR of the (N (k+1), 6) matrix is the only pass over the contacts).
    """
    scale = np.concatenate([np.ones(3), np.full(3, 1.0 / reference_length_m)])
    weighted = scale[:, None] * G
    if weighted.shape[1] > 6:
        with single_blas_thread(weighted.size):
            r = np.linalg.qr(weighted.T, mode="r")
        weighted = r.T  # (6, 6): G = R^T Q^T has the left factor and singular values of R^T
    u, sv, _ = np.linalg.svd(weighted)
    rank = int(np.sum(sv > rtol * sv[0])) if sv.size and sv[0] > 0 else 0
    return GraspRank(rank, u[:, rank:].T.copy(), reference_length_m)


def describe_wrench_direction(direction: np.ndarray) -> str:
    """Name a (weighted) wrench direction by its dominant components."""
    names = [f"force along {a}" for a in _AXES] + [f"moment about {a}" for a in _AXES]
    weights = np.abs(direction)
    order = np.argsort(weights)[::-1]
    parts = [names[j] for j in order if weights[j] > 0.3 * weights[order[0]]]
    return " + ".join(parts)

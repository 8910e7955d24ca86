r"""Contact models (Section 2.1): what force a clamp pad can exert on the part.

Each model gives, per contact i, the wrench basis :math:`G_i` (Eq. 3) and the
description matrix :math:`P_i` (Eq. 6, generalised in METHOD.md):

.. math::

    P_i = \begin{bmatrix} \mu f_{iz} I_k & t_i \\ t_i^T & \mu f_{iz} \end{bmatrix}
    \in \mathbb{R}^{(k+1) \times (k+1)},

with :math:`t_i \in \mathbb{R}^k` the tangential components. :math:`P_i \succ 0`
exactly when the contact force is strictly inside its cone: the eigenvalues are
:math:`\mu f_{iz}` (k-1 times) and :math:`\mu f_{iz} \pm \|t_i\|`.

=============== === ===================================================
model            k  contact-frame components (columns of G_i)
=============== === ===================================================
``frictionless`` 0  f_z (normal)
``point``        2  f_z, f_t1, f_t2 (Eq. 1: ||(f_t1, f_t2)|| <= mu f_z)
``soft``         3  f_z, f_t1, f_t2, m/e (elliptic: ||(f_t1, f_t2, m/e)|| <= mu f_z)
``patch``        3  as ``soft``, e per contact from the felt patch at its normal force
=============== === ===================================================

For soft contact the torsional moment m about the normal enters scaled by the
pad length e [m], so all components carry force units.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..errors import ScenarioError
from ..frames import cross


@dataclass(frozen=True)
class ContactModel:
    """A contact model: its name and number k of tangential components."""

    name: str
    k: int

    @property
    def size(self) -> int:
        """Components per contact, k + 1."""
        return self.k + 1


CONTACT_MODELS: dict[str, ContactModel] = {
    "frictionless": ContactModel("frictionless", 0),
    "point": ContactModel("point", 2),
    "soft": ContactModel("soft", 3),
    "patch": ContactModel("patch", 3),
}


def contact_model(name: str) -> ContactModel:
    """Look a contact model up by name; an unknown name lists the known ones."""
    try:
        return CONTACT_MODELS[name]
    except KeyError:
        known = ", ".join(repr(n) for n in CONTACT_MODELS)
        raise ScenarioError(
            "fixture.contact_model", f"unknown contact model {name!r}; known: {known}"
        ) from None


def wrench_basis(
    model: ContactModel,
    positions: np.ndarray,
    normals: np.ndarray,
    tangents_1: np.ndarray,
    tangents_2: np.ndarray,
    torsion_length_m: float | np.ndarray = 0.0,
) -> np.ndarray:
    r"""Wrench bases :math:`G_i` of Eq. 3 for all contacts.

    .. math::

        G_i = \begin{bmatrix} z_i & t_{1i} & t_{2i} & 0 \\
        r_i \times z_i & r_i \times t_{1i} & r_i \times t_{2i} & e\, z_i \end{bmatrix}

    truncated to the model's k + 1 columns (the last column is soft contact's).

    Args:
        model: The contact model.
        positions: Contact points r_i, (N, 3) [m], object frame.
        normals: Inward unit normals z_i, (N, 3).
        tangents_1: First unit tangents, (N, 3).
        tangents_2: Second unit tangents, (N, 3).
        torsion_length_m: Pad length e of soft contact [m]: one for all, or (N,) one per
            contact (the ``patch`` model's e from :mod:`twin.contact.patch`).

    Returns:
        G blocks, (N, 6, k + 1): column j maps contact component j [N] to the
        wrench on the part [N, N m].
    """
    columns = [normals, tangents_1, tangents_2][: min(model.size, 3)]
    blocks = np.empty((len(positions), 6, model.size))
    for j, direction in enumerate(columns):
        blocks[:, :3, j] = direction
    # r_i x each column at once: the directions (N, 3, c), r_i broadcast over the columns
    blocks[:, 3:, : len(columns)] = cross(positions[:, None, :],
                                         blocks[:, :3, : len(columns)].transpose(0, 2, 1)
                                         ).transpose(0, 2, 1)
    if model.k == 3:
        blocks[:, :3, 3] = 0.0
        blocks[:, 3:, 3] = np.asarray(torsion_length_m, dtype=float)[..., None] * normals
    return blocks


def description_matrices(x: np.ndarray, mu: float) -> np.ndarray:
    r"""Description matrices :math:`P_i` (Eq. 6) of contact forces ``x``.

    Args:
        x: Contact-frame components, (..., N, k + 1); column 0 the normal force.
        mu: Friction coefficient.

    Returns:
        P, (..., N, k + 1, k + 1), symmetric.
    """
    size = x.shape[-1]
    a = mu * x[..., 0]
    P = np.zeros(x.shape + (size,))
    idx = np.arange(size)
    P[..., idx, idx] = a[..., None]
    P[..., : size - 1, size - 1] = x[..., 1:]
    P[..., size - 1, : size - 1] = x[..., 1:]
    return P


def cone_margin(x: np.ndarray, mu: float) -> np.ndarray:
    r"""Smallest eigenvalue of :math:`P_i`: :math:`\mu f_{iz} - \|t_i\|`.

    Positive exactly when contact i is strictly inside its cone. Same unit as ``x``.

    Args:
        x: Contact-frame components, (..., N, k + 1).
        mu: Friction coefficient.

    Returns:
        Margins, (..., N).
    """
    return mu * x[..., 0] - np.linalg.norm(x[..., 1:], axis=-1)


def cone_use(x: np.ndarray, mu: float) -> np.ndarray:
    r"""Share of the friction cone used, :math:`\|t_i\| / (\mu f_{iz})`.

    0 for a purely normal force, 1 on the cone's boundary, above 1 outside it,
    ``inf`` for a non-positive normal force. (..., N).
    """
    tangential = np.linalg.norm(x[..., 1:], axis=-1)
    with np.errstate(divide="ignore", invalid="ignore"):
        use = np.where(x[..., 0] > 0, tangential / (mu * x[..., 0]), np.inf)
    return use


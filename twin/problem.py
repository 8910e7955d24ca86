r"""The clamping-force problem of Eq. 13, as the solvers see it.

.. math::

    \min_f \ \phi(f) = \sum_i \operatorname{tr}(W_p P_i + W_i P_i^{-1})
    \quad \text{s.t.} \quad G f = w, \quad P_i(f_i) \succ 0.

A :class:`ForceProblem` holds a fixed fixture (contact frames, contact model,
mu, weights) and one load w. The solvers work in the objective's force unit
(``force_unit``, the paper's kN); the problem converts to and from newtons.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import cached_property

import numpy as np

from . import core
from .closure import squeeze_force
from .contact import ContactModel, wrench_basis
from .errors import ScenarioError
from .frames import ContactFrames
from .grasp import GraspRank, clamping_matrix, grasp_rank
from .units import force_scale

RANK_RTOL = 1e-9
"""Singular values of G below this share of the largest count as rank lost
(:func:`twin.grasp.grasp_rank`'s default)."""


@dataclass(frozen=True)
class ForceProblem:
    """One fixture and one load.

    Attributes:
        frames: Contact frames of the N clamps, object frame.
        model: Contact model, k tangential components.
        mu: Friction coefficient (> 0).
        wp: Weight W_p of tr(P) (> 0).
        wi: Weight W_i of tr(P^-1) (> 0).
        wrench_N: w, the wrench the clamp forces must exert on the part, (6,) [N, N m].
        force_unit: Unit in which phi is evaluated (``"N"`` or ``"kN"``).
        torsion_length_m: Pad length e of soft contact [m]: a number, or (N,) per contact
            (the ``patch`` model).
        names: Clamp names, for messages.
    """

    frames: ContactFrames
    model: ContactModel
    mu: float
    wp: float
    wi: float
    wrench_N: np.ndarray
    force_unit: str = "N"
    torsion_length_m: float | np.ndarray = 0.0
    names: tuple[str, ...] = field(default=())

    def __post_init__(self):
        if not self.names:
            object.__setattr__(
                self, "names", tuple(f"clamp_{i + 1}" for i in range(self.frames.count))
            )
        object.__setattr__(self, "wrench_N", np.asarray(self.wrench_N, dtype=float).reshape(6))
        if self.core_rank() < 6 and self.rank.rank < 6:
            rank = self.rank
            missing = "; ".join(rank.describe())
            raise ScenarioError(
                "fixture.clamps",
                f"{self.count} {self.model.name}-contact clamps give a clamping matrix G of "
                f"rank {rank.rank} < 6: the fixture cannot resist {missing}. "
                "Add clamps (at least 3 not in one line for point contact) or use a "
                "contact model with friction.",
            )

    # --- sizes and units -------------------------------------------------
    @property
    def count(self) -> int:
        """Number of contacts N."""
        return self.frames.count

    @property
    def size(self) -> int:
        """Components per contact, k + 1."""
        return self.model.size

    @property
    def scale(self) -> float:
        """Newtons per objective force unit."""
        return force_scale(self.force_unit)

    @cached_property
    def reference_length_m(self) -> float:
        """Typical lever arm, the mean contact distance from the centre [m]."""
        p = self.frames.positions
        return float(np.sqrt((p * p).sum(axis=1)).sum()) / len(p) or 1.0

    # --- matrices ----------------------------------------------------------
    @cached_property
    def blocks(self) -> np.ndarray:
        """Wrench bases G_i, (N, 6, k + 1)."""
        f = self.frames
        return wrench_basis(
            self.model, f.positions, f.normals, f.tangents_1, f.tangents_2, self.torsion_length_m
        )

    @cached_property
    def G(self) -> np.ndarray:
        """Clamping matrix, (6, N (k + 1))."""
        return clamping_matrix(self.blocks)

    def core_rank(self) -> int:
        """The rank of G with moments over the reference length, by the compiled core
        (``twin_fixture_rank``: the singular values alone, the check every problem makes; the
        missing directions come from :attr:`rank` when it fails)."""
        return int(core.lib.twin_fixture_rank(
            core.fixture(self), self.reference_length_m, RANK_RTOL, core.ffi.NULL,
            core.workspace(self.count, self.size)))

    @cached_property
    def rank(self) -> GraspRank:
        """Rank of G and the wrench directions it cannot produce (:func:`twin.grasp.grasp_rank`)."""
        return grasp_rank(self.G, self.reference_length_m)

    @cached_property
    def squeeze(self) -> np.ndarray | None:
        """An internal force x_c (G x_c = 0) strictly inside every cone, (N, k + 1), or None.

        None means no force closure (:func:`twin.closure.squeeze_force`: the closed form of
        the compiled core, else the max-margin cone program). Shared by every load on this
        fixture (:meth:`with_load`); :func:`twin.solve`'s cold path fills it in passing.
        """
        return squeeze_force(self)

    @cached_property
    def range_basis(self) -> np.ndarray:
        """Orthonormal basis of the row space of G, (N (k + 1), 6): projects gradients."""
        q, _ = np.linalg.qr(self.G.T)
        return q

    @property
    def wrench(self) -> np.ndarray:
        """w in objective units, (6,)."""
        return self.wrench_N / self.scale

    def __getstate__(self) -> dict[str, object]:
        """What pickling and deep copies keep: everything but the core's C structs (built
        again on first use)."""
        return {k: v for k, v in self.__dict__.items() if not k.startswith("_core_")}

    def with_load(self, wrench_N: np.ndarray) -> ForceProblem:
        """The same fixture with another load (cached matrices are shared)."""
        # A shallow copy: the fixture was validated and its matrices are shared.
        new = object.__new__(ForceProblem)
        new.__dict__.update(self.__dict__)
        new.__dict__["wrench_N"] = np.asarray(wrench_N, dtype=float).reshape(6)
        return new

    # --- conversions -------------------------------------------------------
    def to_object_frame(self, x: np.ndarray) -> np.ndarray:
        """Contact components x (..., N, k + 1) [unit] -> forces on the part (..., N, 3) [N]."""
        f = self.frames
        forces = x[..., 0:1] * f.normals
        if self.model.k:
            forces = forces + x[..., 1:2] * f.tangents_1 + x[..., 2:3] * f.tangents_2
        return forces * self.scale

    def from_object_frame(self, forces_N: np.ndarray, torsion_Nm=None) -> np.ndarray:
        """Forces on the part (..., N, 3) [N] -> contact components (..., N, k + 1) [unit]."""
        f = self.frames
        forces = np.asarray(forces_N, dtype=float) / self.scale
        x = np.zeros(forces.shape[:-1] + (self.size,))
        x[..., 0] = np.einsum("...j,...j->...", forces, f.normals)
        if self.model.k:
            x[..., 1] = np.einsum("...j,...j->...", forces, f.tangents_1)
            x[..., 2] = np.einsum("...j,...j->...", forces, f.tangents_2)
        if self.model.k == 3 and torsion_Nm is not None:
            x[..., 3] = np.asarray(torsion_Nm) / (self.torsion_length_m * self.scale)
        return x

    def wrench_of(self, x: np.ndarray) -> np.ndarray:
        """G f for contact components x (..., N, k + 1), in objective units (..., 6)."""
        return np.einsum("nwj,...nj->...w", self.blocks, x)

    def equilibrium_residual_N(self, x: np.ndarray) -> np.ndarray:
        """||G f - w|| with moments divided by the reference length, (...) [N]."""
        r = (self.wrench_of(x) - self.wrench) * self.scale
        r[..., 3:] /= self.reference_length_m
        return np.linalg.norm(r, axis=-1)

    def load_norm_N(self, floor_N: float = 1.0) -> float:
        """||w|| weighted like :meth:`equilibrium_residual_N` [N], at least ``floor_N``.

        The default floor of 1 N makes it a tolerance scale (a residual of 1e-9 of it means
        something at zero load); verdicts about the load itself pass ``floor_N=0`` (a load of
        1e-3 N is not "no load")."""
        w = self.wrench_N.copy()
        w[3:] /= self.reference_length_m
        return max(float(np.linalg.norm(w)), floor_N)

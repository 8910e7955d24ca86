"""One result object per solve, with scipy's field names beside the twin's own."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import TYPE_CHECKING

import numpy as np

from ..contact import cone_margin, cone_use
from ..problem import ForceProblem

if TYPE_CHECKING:
    from ..objectives.report import CapacityReport


@dataclass(frozen=True)
class Iterate:
    """What a callback sees after each iteration (raise StopIteration to stop).

    Attributes:
        iteration: Iteration number, 0 for the start.
        x: Contact components, (N, k + 1) [objective unit].
        objective: phi at x [objective unit, see ``force_unit``].
    """

    iteration: int
    x: np.ndarray
    objective: float


@dataclass
class History:
    """Per-iteration record of a solve; entry 0 is the start.

    Attributes:
        objective: phi per iterate, (K + 1,) [objective unit].
        x: Contact components per iterate, (K + 1, N, k + 1) [objective unit].
        step: Step length alpha taken to reach each iterate, (K + 1,) (0 for the start).
    """

    objective: list[float] = field(default_factory=list)
    x: list[np.ndarray] = field(default_factory=list)
    step: list[float] = field(default_factory=list)

    def append(self, x: np.ndarray, objective: float, step: float) -> None:
        self.x.append(np.array(x, copy=True))
        self.objective.append(float(objective))
        self.step.append(float(step))

    def extend(self, x: np.ndarray | None, objective: np.ndarray | None,
               step: np.ndarray | None) -> None:
        """Append K iterates at once: x (K, N, k + 1), objective (K,), step (K,) (the arrays
        become the history's own: the caller gives them up)."""
        if x is None or objective is None or step is None:
            return
        self.x.extend(x)
        self.objective.extend(objective.tolist())
        self.step.extend(step.tolist())

    def normal_forces(self, scale: float) -> np.ndarray:
        """Normal force of every clamp per iterate, (K + 1, N) [N] for ``scale`` N per unit."""
        forces: np.ndarray = np.asarray(self.x)[..., 0] * scale
        return forces


@dataclass
class ForceResult:
    """The answer of one solve.

    Attributes:
        problem: The problem solved.
        x: Contact components, (N, k + 1) [objective unit]; column 0 normal.
        objective: phi at x, in ``force_unit``.
        converged: True if the method's stopping test was met strictly inside the cones.
        status: How the solve ended, one of :data:`twin.solvers.backend.STATUSES`:
            ``"converged"``, ``"max-iterations"``, ``"stalled"``, ``"left-cone"``
            (paper-flow), ``"stopped"`` (by the callback), ``"given"`` (forces
            evaluated by :func:`~twin.solvers.result_from_forces`).
        message: Plain-words account of how the solve ended.
        iterations: Iterations taken.
        method: Solver name.
        init: Initial-value algorithm name (or ``"given"`` / ``"warm"``).
        history: Per-iteration record.
        kkt_residual: Relative KKT residual max(||P g|| / ||g||, ||G f - w|| / ||w||).
        multipliers: Lagrange multipliers of G f = w at x, (6,) [objective unit / unit].
        start_x: The start, (N, k + 1) [objective unit].
        wall_time_s: Wall time of the solve, start included [s].
        objective_kind: Which problem was solved: ``"paper"`` (Eq. 14), or a
            hardware-aware objective of :mod:`twin.objectives` (``"paper-limited"``,
            ``"min-pressure"``).
        capacity: What the arms' capacity limits said about these forces (the
            objectives' capacity report), or None when no capacity was modelled.
    """

    problem: ForceProblem
    x: np.ndarray
    objective: float
    converged: bool
    status: str
    message: str
    iterations: int
    method: str
    init: str
    history: History
    kkt_residual: float
    multipliers: np.ndarray
    start_x: np.ndarray
    wall_time_s: float = 0.0
    objective_kind: str = "paper"
    capacity: CapacityReport | None = None

    # scipy.optimize.OptimizeResult names
    @property
    def fun(self) -> float:
        return self.objective

    @property
    def success(self) -> bool:
        return self.converged

    @property
    def nit(self) -> int:
        return self.iterations

    # forces in SI
    @property
    def force_unit(self) -> str:
        return self.problem.force_unit

    @property
    def forces_N(self) -> np.ndarray:
        """Force each clamp exerts on the part, object frame, (N, 3) [N]."""
        return self.problem.to_object_frame(self.x)

    @property
    def torsion_Nm(self) -> np.ndarray | None:
        """Soft contact's moment about each normal, (N,) [N m]; None for other models."""
        if self.problem.model.k != 3:
            return None
        torsion: np.ndarray = self.x[:, 3] * self.problem.torsion_length_m * self.problem.scale
        return torsion

    @property
    def normal_forces_N(self) -> np.ndarray:
        """Normal force of each clamp, (N,) [N]."""
        normal: np.ndarray = self.x[:, 0] * self.problem.scale
        return normal

    @property
    def tangential_forces_N(self) -> np.ndarray:
        """Magnitude of each clamp's tangential force, (N,) [N]."""
        tangential: np.ndarray = np.linalg.norm(self.x[:, 1:3], axis=1) * self.problem.scale
        return tangential

    @property
    def cone_margins_N(self) -> np.ndarray:
        """mu f_z - ||t|| per clamp, (N,) [N]; positive strictly inside."""
        margins: np.ndarray = cone_margin(self.x, self.problem.mu) * self.problem.scale
        return margins

    @property
    def cone_use(self) -> np.ndarray:
        """||t|| / (mu f_z) per clamp, (N,): the share of the friction cone used."""
        return cone_use(self.x, self.problem.mu)

    @property
    def equilibrium_residual_N(self) -> float:
        """||G f - w|| (moments over the reference length) [N]."""
        return float(self.problem.equilibrium_residual_N(self.x))

    @property
    def inside_cones(self) -> bool:
        return bool(np.all(self.cone_margins_N > 0))

r"""The capacity at the pose of the answer: a fixed point of solve -> pose -> rows.

The rod-force map :math:`F_\text{cyl} = \alpha \cdot f + \gamma` of
:mod:`twin.arm.capacity` is exact at the arm pose it is taken at, and the pose moves with
the clamp force (felt compression, wrist deflection). :func:`settle` takes the map at the
pose of a start, solves with it, takes it again at the pose of the answer and repeats,
until the pressures the map predicted for its own answer equal the answer's full statics
(the map at the answer's pose) within ``rtol`` times a reference pressure. The error
shrinks by about the pose change over the lever each round (a factor of about 45 on the
paper example): 3 to 4 rounds reach the default 1e-6.

The objectives' rounds run in C (twin/native/objectives.c, the same loop and tolerance, with
warm starts from round to round); :func:`settle_many` serves the margins' rays, with the
compiled arm statics (:func:`twin.arm.capacity.equilibrium_pose`).
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any, Generic, Protocol, TypeVar

import numpy as np

from ..arm.capacity import CylinderMap, cylinder_map, cylinder_maps, equilibrium_pose

if TYPE_CHECKING:
    from ..arm import FixtureArms
    from ..problem import ForceProblem


class Answer(Protocol):
    """What a solve hands back to the pose rounds: its forces x, (N, k + 1) [objective unit]."""

    @property
    def x(self) -> np.ndarray: ...


AnswerT = TypeVar("AnswerT", bound=Answer)

PRESSURE_RTOL = 1e-6
"""Largest |p_map - p_statics| of a settled answer, relative to the reference pressure."""

MAX_ROUNDS = 12


@dataclass(frozen=True)
class Settled(Generic[AnswerT]):
    """An answer solved with the capacity taken at its own pose.

    Attributes:
        answer: What ``solve`` returned for the last map (with ``.x``).
        cmap: The map the answer was solved with.
        q: The answer's own pose, (N, 4).
        error_Pa: Largest |pressure by ``cmap`` - pressure at ``q``| over the clamps [Pa].
        rounds: Solves taken.
        converged: error_Pa within the tolerance and every pose found.
    """

    answer: AnswerT
    cmap: CylinderMap
    q: np.ndarray
    error_Pa: float
    rounds: int
    converged: bool


def settle(arms: FixtureArms, problem: ForceProblem, gravity_mps2: Any,
           solve: Callable[[CylinderMap], AnswerT], x_start: np.ndarray,
           **options: Any) -> Settled[AnswerT]:
    """Solve with the capacity re-taken at each answer's pose until it no longer moves.

    Args:
        arms: The fixture's arms (:class:`~twin.arm.FixtureArms`).
        problem: The fixture (contact frames, force unit).
        gravity_mps2: Gravity the arms feel, (3,) [m/s^2].
        solve: cmap -> an answer with ``x`` (N, k + 1) [objective unit]; called once a round.
        x_start: Forces whose pose gives the first map, (N, k + 1) [objective unit].
        options: ``reference_Pa`` (the pressure ``rtol`` is relative to: the supply),
            ``rtol`` and ``max_rounds`` of :func:`settle_many`.
    """
    return settle_many(arms, problem, gravity_mps2, [solve], x_start, **options)[0]


def settle_many(
    arms: FixtureArms,
    problem: ForceProblem,
    gravity_mps2: Any,
    solves: Sequence[Callable[[CylinderMap], AnswerT]],
    x_start: np.ndarray,
    *,
    reference_Pa: float,
    rtol: float = PRESSURE_RTOL,
    max_rounds: int = MAX_ROUNDS,
) -> list[Settled[AnswerT]]:
    """:func:`settle` for several problems on one fixture from one start, the poses of a round
    solved together (one vectorised equilibrium for every unsettled answer)."""
    arrays = arms.arrays
    q_start, _ = equilibrium_pose(arrays, problem.to_object_frame(x_start), gravity_mps2)
    first = cylinder_map(arrays, q_start, gravity_mps2)
    cmaps, poses = [first] * len(solves), [q_start] * len(solves)
    results: list[Settled[AnswerT] | None] = [None] * len(solves)
    active = list(range(len(solves)))
    for rounds in range(1, max_rounds + 1):
        answers = {i: solves[i](cmaps[i]) for i in active}
        forces = np.stack([problem.to_object_frame(answers[i].x) for i in active])
        q, found = equilibrium_pose(arrays, forces, gravity_mps2,
                                    q0=np.stack([poses[i] for i in active]))
        own = cylinder_maps(arrays, q, gravity_mps2)
        still = []
        for k, i in enumerate(active):
            error = float(np.abs(cmaps[i].pressure_Pa(forces[k])
                                 - own[k].pressure_Pa(forces[k])).max())
            done = error <= rtol * reference_Pa
            if done or not found[k].all() or rounds == max_rounds:
                results[i] = Settled(answers[i], cmaps[i], q[k], error, rounds,
                                     done and bool(found[k].all()))
            else:
                cmaps[i], poses[i] = own[k], q[k]
                still.append(i)
        active = still
        if not active:
            break
    return [r for r in results if r is not None]  # every one is set by max_rounds

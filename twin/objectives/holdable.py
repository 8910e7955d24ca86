r"""The wrenches a fixture holds within its arms' capacity, through the compiled core.

Contact i delivers :math:`x_i \in S_i = \{x_i \in K_i : lo_i \le a_i \cdot x_i \le hi_i\}`
(its friction cone cut by its arm's capacity slab, :func:`twin.arm.capacity.capacity_slabs`),
so the fixture holds exactly the wrenches of :math:`H = \{G x : x_i \in S_i\}`. On H
(``twin/native/margin.h`` has the math):

- :meth:`HoldableSet.support`: :math:`\sigma_H(u) = \max_{p \in H} u \cdot p`, in closed form
  per contact;
- :meth:`HoldableSet.ray`: :math:`s^*(d) = \max\{s : w + s d \in H\}`, the largest extra
  wrench along d on top of the load w (a barrier method);
- :meth:`HoldableSet.worst`: :math:`\min_{|W d| = 1} s^*(d)`, the distance from w to the
  boundary of H with moments weighted by W (ray-normal iteration, from the best of many
  candidate directions).

Units: x, w, d in the objective's force unit (``problem.force_unit``; moments in unit m).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from .. import core
from ..core import ffi, lib
from ..problem import ForceProblem

STATUS = {0: "ok", 1: "max-iterations", 2: "infeasible", 3: "unbounded", 4: "invalid"}
"""Names of ``twin_margin_status`` (twin/native/margin.h)."""


@dataclass(frozen=True)
class Ray:
    """The core's answer for B rays (or one worst direction, B = 1).

    Attributes:
        value: s* per ray, (B,) [objective unit per unit of d].
        x: Contact components where the ray leaves H, (B, N, k + 1) [objective unit].
        status: ``twin_margin_status`` codes, (B,); :data:`STATUS` names them.
        limiting: Contact with the largest capacity multiplier, (B,) (-1: none).
        direction: d per ray, (B, 6).
        normal: u with u . d = 1, H's supporting hyperplane where the ray leaves, (B, 6).
        gap: The barrier's bound on value - s*, (B,).
        iterations: Newton iterations, (B,).
        rounds: Ray-normal rounds (worst direction), (B,).
    """

    value: np.ndarray
    x: np.ndarray
    status: np.ndarray
    limiting: np.ndarray
    direction: np.ndarray
    normal: np.ndarray
    gap: np.ndarray
    iterations: np.ndarray
    rounds: np.ndarray

    @property
    def solved(self) -> np.ndarray:
        """True where the core reached its tolerance, (B,)."""
        solved: np.ndarray = self.status == 0
        return solved

    @classmethod
    def from_infos(cls, infos: Any, x: np.ndarray) -> Ray:
        """The rays of B ``twin_margin_info`` structs (fields read by name) and their x."""
        info = core.records(infos, "twin_margin_info")[:len(x)]
        return cls(value=info["value"], x=x, status=info["status"], limiting=info["limiting"],
                   direction=info["direction"], normal=info["normal"], gap=info["gap"],
                   iterations=info["iterations"], rounds=info["rounds"])


def margin_options(tol: float = 1e-10) -> Any:
    """``twin_margin_options`` with the core's defaults and ``tol``."""
    options = ffi.new("twin_margin_options *")
    lib.twin_margin_default_options(options)
    options.tol = float(tol)
    return options


def _doubles(a: Any) -> np.ndarray:
    return np.ascontiguousarray(a, dtype=np.float64)


@dataclass(frozen=True)
class HoldableSet:
    """H for one fixture and one capacity.

    Attributes:
        problem: The fixture (its load is not used).
        a: Capacity functional per contact, (N, k + 1) [1 / objective unit].
        lo, hi: The slab's bounds, (N,) [-].
    """

    problem: ForceProblem
    a: np.ndarray
    lo: np.ndarray
    hi: np.ndarray

    def _capacity(self) -> tuple[Any, list[Any]]:
        """The core's ``twin_capacity`` and the views it points into (keep them alive)."""
        count, size = self.problem.count, self.problem.size
        views = [core.doubles(_doubles(self.a), count * size, "a"),
                 core.doubles(_doubles(self.lo), count, "lo"),
                 core.doubles(_doubles(self.hi), count, "hi")]
        return ffi.new("twin_capacity *", dict(zip(("a", "lo", "hi"), views))), views

    def support(self, U: Any) -> tuple[np.ndarray, np.ndarray]:
        """sigma_H of each row of U (B, 6) and a maximiser, ((B,), (B, N, k + 1))."""
        U = _doubles(U).reshape(-1, 6)
        count, size = self.problem.count, self.problem.size
        sigma = np.empty(len(U))
        X = np.empty((len(U), count, size))
        fx, (capacity, _views) = core.fixture(self.problem), self._capacity()
        pu, px = core.doubles(U), core.writable(X)
        for b in range(len(U)):
            sigma[b] = lib.twin_capacity_support(fx, capacity, pu + 6 * b, px + count * size * b)
        return sigma, X

    def ray(self, w: Any, D: Any, tol: float = 1e-10) -> Ray:
        """s*(d) at the load w (6,) for each row d of D (B, 6)."""
        D = _doubles(D).reshape(-1, 6)
        count, size = self.problem.count, self.problem.size
        X = np.empty((len(D), count, size))
        infos = ffi.new("twin_margin_info[]", max(len(D), 1))
        fx, (capacity, _views) = core.fixture(self.problem), self._capacity()
        pw, pd, px = core.doubles(_doubles(w), 6, "w"), core.doubles(D), core.writable(X)
        options, work = margin_options(tol), core.margin_work(count, size)
        for b in range(len(D)):
            lib.twin_margin_ray(fx, capacity, pw, pd + 6 * b, options, px + count * size * b,
                                infos + b, work)
        return Ray.from_infos(infos, X)

    def worst(self, w: Any, weight: Any, tol: float = 1e-10, start: Any = None) -> Ray:
        """The distance from w (6,) to the boundary of H, |W d| = 1 with W = diag(weight).

        ``start``: a direction d (6,) to run the ray-normal iteration from alone (e.g. the
        answer for a nearby capacity); default: the best of the core's candidates.
        """
        count, size = self.problem.count, self.problem.size
        x = np.empty((1, count, size))
        infos = ffi.new("twin_margin_info[]", 1)
        fx, (capacity, _views) = core.fixture(self.problem), self._capacity()
        first = ffi.NULL if start is None else core.doubles(_doubles(start), 6, "start")
        lib.twin_margin_worst(fx, capacity, core.doubles(_doubles(w), 6, "w"),
                              core.doubles(_doubles(weight), 6, "weight"), first,
                              margin_options(tol), core.writable(x), infos,
                              core.margin_work(count, size))
        return Ray.from_infos(infos, x)

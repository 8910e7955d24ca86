"""Study-table columns of forward checks, and the optimizer's pressures of a base scenario.

Used by the forward study types (:mod:`twin.study.kind_forward_map`,
:mod:`twin.study.kind_common_pressure`). Column names carry their units, as in
:mod:`twin.study.table`: ``held`` (the verdict is held), ``verdict``, ``failing_side``
("under-pressure", "over-pressure" or ""), ``lambda_min``, ``lambda_max`` (NaN: unbounded,
empty or not computed), ``load_factor`` (= lambda_max), ``max_cone_use``, ``slipping_pads``,
``largest_displacement_m``, ``joints_at_stop``, and per clamp ``<clamp>.state``,
``.cone_use``, ``.normal_N``, ``.set_pressure_Pa``.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from functools import lru_cache, partial
from typing import Any

import numpy as np

from .result import HoldResult

Column = tuple[str, Any]


@lru_cache(maxsize=8)
def _design(text: str) -> tuple[Any, tuple[str, ...]] | None:
    import json

    from ..pipeline import run
    from ..scenario import scenario_from_dict

    outcome = run(scenario_from_dict(json.loads(text)))
    if not outcome.feasible:
        return None
    statics: Any = outcome.statics
    return statics.pressure_Pa.copy(), tuple(statics.chamber)


def design_pressures(scenario: Any) -> tuple[Any, tuple[str, ...]] | None:
    """The optimizer's pressures (N,) [Pa] and chambers for ``scenario``, cached per process;
    None when the optimizer cannot hold its load."""
    return _design(scenario.model_dump_json())


def _finite(value: float | None) -> float:
    return np.nan if value is None or not np.isfinite(value) else float(value)


def _state(r: HoldResult, i: int) -> str:
    return r.states[i]


def _cone_use(r: HoldResult, i: int) -> float:
    return _finite(float(r.cone_use[i]))


def _normal(r: HoldResult, i: int) -> float:
    return float(r.normal_forces_N[i])


def _pressure(r: HoldResult, i: int) -> float:
    return float(r.pressures_Pa[i])


def hold_columns(cases: Sequence[int], inputs: dict[str, Any],
                 results: Sequence[HoldResult | str],
                 clamp_names: Sequence[str]) -> dict[str, Column]:
    """Columns (name -> (kind, array)) of B forward checks (``HoldResult`` or an error text)."""
    ok = np.array([not isinstance(r, str) for r in results])
    checks = [r if isinstance(r, HoldResult) else None for r in results]
    held = np.array([r is not None and r.verdict == "held" for r in checks])

    def each(get: Callable[[HoldResult], float], default: float = np.nan) -> Any:
        return np.array([default if r is None else get(r) for r in checks], dtype=float)

    def text(get: Callable[[HoldResult], str], default: str = "") -> Any:
        return np.array([default if r is None else get(r) for r in checks], dtype=object)

    cols: dict[str, Column] = {"case": ("int", np.asarray(cases, dtype=np.int64))}
    cols.update({k: ("value", np.asarray(v, dtype=object)) for k, v in inputs.items()})
    cols["status"] = ("str", np.where(ok, np.where(held, "held", "not-held"), "invalid"))
    cols["feasible"] = ("bool", ok)
    cols["holds"] = ("bool", held)
    cols["held"] = ("bool", held)
    cols["verdict"] = ("str", text(lambda r: r.verdict, "invalid"))
    cols["failing_side"] = ("str", text(lambda r: r.failing_side or ""))
    cols["equilibrium"] = ("bool", np.array([r is not None and r.equilibrium for r in checks]))
    cols["lambda_min"] = ("float", each(lambda r: _finite(r.lambda_min)))
    cols["lambda_max"] = ("float", each(lambda r: _finite(r.lambda_max)))
    cols["load_factor"] = ("float", each(lambda r: _finite(r.load_factor)))
    cols["max_cone_use"] = ("float", each(lambda r: float(np.nanmax(
        np.where(np.isfinite(r.cone_use), r.cone_use, np.nan), initial=0.0))))
    cols["slipping_pads"] = ("float", each(lambda r: float(sum(s == "slip" for s in r.states))))
    cols["largest_displacement_m"] = ("float", each(lambda r: r.pad_displacement_m
                                                    if r.equilibrium else np.nan))
    cols["joints_at_stop"] = ("str", text(lambda r: ", ".join(r.joints_at_stop)))
    cols["message"] = ("str", np.array([r if isinstance(r, str) else r.message
                                        for r in results], dtype=object))
    for i, name in enumerate(clamp_names):
        cols[f"{name}.state"] = ("str", text(partial(_state, i=i)))
        cols[f"{name}.cone_use"] = ("float", each(partial(_cone_use, i=i)))
        cols[f"{name}.normal_N"] = ("float", each(partial(_normal, i=i)))
        cols[f"{name}.set_pressure_Pa"] = ("float", each(partial(_pressure, i=i)))
    return cols

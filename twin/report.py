"""Plain-text tables and JSON-ready dicts of results and pipeline outcomes (no I/O here).

Parts that other modules add to an :class:`~twin.pipeline.Outcome` (the objectives'
capacity report, the disturbance margin) bring their own report: ``json_fields()``
returns ``(top-level fields, per-clamp fields or None)`` and ``text_lines()`` the lines
``twin solve`` prints.
"""

from __future__ import annotations

import numpy as np

from .errors import InfeasibleLoad
from .scenario import Scenario
from .solvers.result import ForceResult
from .units import force_scale


def format_table(headers: list[str], rows: list[list[str]]) -> str:
    """Right-aligned text table with a rule under the header."""
    widths = [max(len(h), *(len(r[j]) for r in rows)) for j, h in enumerate(headers)]
    line = lambda cells: "  ".join(c.rjust(w) for c, w in zip(cells, widths))
    return "\n".join([line(headers), line(["-" * w for w in widths]), *map(line, rows)])


def clamp_table(scenario: Scenario, result: ForceResult, extra=None) -> str:
    """Per clamp: angle, normal and tangential force, cone use and margin, in the scenario's unit.

    ``extra`` is an optional (headers, rows) pair appended column-wise (e.g. arm pressures).
    """
    unit = result.force_unit
    s = force_scale(unit)
    headers = [
        "clamp", "angle [deg]", f"normal [{unit}]", f"tangential [{unit}]",
        "cone use [%]", f"margin [{unit}]",
    ]
    columns = zip(
        result.problem.names,
        scenario.angles_deg,
        result.normal_forces_N / s,
        result.tangential_forces_N / s,
        100 * result.cone_use,
        result.cone_margins_N / s,
    )
    rows = [
        [name, f"{angle:.2f}", f"{normal:.4f}", f"{tangential:.4f}", f"{use:.1f}", f"{margin:.4f}"]
        for name, angle, normal, tangential, use, margin in columns
    ]
    if extra is not None:
        extra_headers, extra_rows = extra
        headers += extra_headers
        rows = [r + e for r, e in zip(rows, extra_rows)]
    return format_table(headers, rows)


def summary_lines(result: ForceResult) -> list[str]:
    unit = result.force_unit
    s = force_scale(unit)
    return [
        f"objective phi = {result.objective:.6f} (evaluated in {unit})",
        f"method {result.method} from {result.init} start: {result.message}",
        (f"total normal force {result.normal_forces_N.sum() / s:.4f} {unit}; "
        f"equilibrium residual {result.equilibrium_residual_N:.2e} N; "
        f"wall time {1e3 * result.wall_time_s:.2f} ms"),
    ]


def result_dict(scenario: Scenario, result: ForceResult) -> dict:
    """The JSON report of a solve (SI units, names say which)."""
    frames = result.problem.frames
    columns = {
        "angle_deg": scenario.angles_deg,
        "position_m": frames.positions,
        "normal": frames.normals,
        "tangent_1": frames.tangents_1,
        "tangent_2": frames.tangents_2,
        "force_N": result.forces_N,
        "normal_force_N": result.normal_forces_N,
        "tangential_force_N": result.tangential_forces_N,
        "cone_use": result.cone_use,
        "cone_margin_N": result.cone_margins_N,
    }
    if result.torsion_Nm is not None:
        columns["torsion_Nm"] = result.torsion_Nm
    lists = {key: value.tolist() for key, value in columns.items()}  # floats, once per column
    clamps = [
        {"name": name, **{key: values[i] for key, values in lists.items()}}
        for i, name in enumerate(result.problem.names)
    ]
    return {
        "scenario": scenario.name,
        "feasible": True,
        "converged": bool(result.converged),
        "status": result.status,
        "message": result.message,
        "method": result.method,
        "init": result.init,
        "iterations": int(result.iterations),
        "objective": float(result.objective),
        "force_unit": result.force_unit,
        "kkt_residual": float(result.kkt_residual),
        "equilibrium_residual_N": float(result.equilibrium_residual_N),
        "wrench_N": result.problem.wrench_N.tolist(),
        "wall_time_s": float(result.wall_time_s),
        "clamps": clamps,
    }


def infeasible_dict(scenario: Scenario, error: InfeasibleLoad) -> dict:
    """The JSON report of a load that cannot be held."""
    return {
        "scenario": scenario.name,
        "feasible": False,
        "converged": False,
        "status": "infeasible",
        "message": str(error),
        "force_unit": scenario.force_unit,
        "wrench_N": error.wrench_N.tolist(),
        "unbalanced_wrench_N": error.unbalanced_wrench_N.tolist(),
        "min_mu": None if not np.isfinite(error.min_mu) else float(error.min_mu),
        "mu": error.mu,
        "clamps": [],
    }


def outcome_dict(outcome) -> dict:
    """The JSON report of a pipeline outcome: the solve, the arms per clamp, the extra parts."""
    if outcome.feasible:
        data = result_dict(outcome.scenario, outcome.result)
        data["objective_kind"] = outcome.objective_kind
        if outcome.statics is not None:
            from .arm import statics_json

            for i, clamp in enumerate(data["clamps"]):
                clamp.update(statics_json(outcome.statics, i))
    else:
        data = infeasible_dict(outcome.scenario, outcome.infeasible)
        data["objective_kind"] = outcome.objective_kind
    for part in _extra_parts(outcome):
        top, clamps = part.json_fields()
        data.update(top)
        if clamps is not None and data["clamps"]:
            for clamp, extra in zip(data["clamps"], clamps):
                clamp.update(extra)
    return data


def outcome_lines(outcome) -> list[str]:
    """What ``twin solve`` prints for an outcome: the table per clamp and the summaries."""
    scenario = outcome.scenario
    if not outcome.feasible:
        lines = [f"{scenario.name}: infeasible load: {outcome.infeasible}"]
    else:
        from .arm import statics_summary_lines, statics_table_columns

        statics = outcome.statics
        extra = None if statics is None else statics_table_columns(statics)
        lines = [
            (f"{scenario.name}: {scenario.count} clamps, mu = {scenario.fixture.mu:g}, "
            f"{scenario.fixture.contact_model} contact, objective {outcome.objective_kind}"),
            clamp_table(scenario, outcome.result, extra=extra),
            *summary_lines(outcome.result),
        ]
        if statics is not None:
            lines += statics_summary_lines(statics)
    for part in _extra_parts(outcome):
        lines += part.text_lines()
    return lines


def _extra_parts(outcome) -> list:
    parts = [getattr(outcome.infeasible, "report", None)]
    parts += [outcome.capacity, outcome.margin, getattr(outcome, "part", None),
              *getattr(outcome, "failures", ())]
    return [p for p in parts if p is not None]

"""Text log entries: how a solve ended, and why a load has no solution.

Entries go to the ``log`` entity on the run's timeline (``iteration`` for a
solve, the sequence's timeline otherwise), so the viewer's text log lists them
beside the plots. An infeasible load gets an ERROR entry with the solver's own
explanation, the unbalanced wrench [N, N m] and the smallest mu that would hold it.
"""

from __future__ import annotations

import numpy as np
import rerun as rr

from ..errors import InfeasibleLoad
from ..feasibility import up
from . import paths
from .scene import format_force


def infeasible_text(error: InfeasibleLoad, unit: str) -> str:
    """Why there is no solution, with numbers and units."""
    w = error.unbalanced_wrench_N
    min_mu = "none" if not np.isfinite(error.min_mu) else up(error.min_mu, 4)  # rounded up
    return (
        f"INFEASIBLE LOAD, no clamp forces exist: {error}. Unbalanced wrench: "
        f"F = ({', '.join(format_force(v, unit) for v in w[:3])}), "
        f"M = ({', '.join(format_force(v, unit) + ' m' for v in w[3:])}); "
        f"smallest mu that would hold it: {min_mu} (scenario: mu = {error.mu:g})."
    )


def solve_entries(result) -> list[tuple[int, str, str]]:
    """(iteration, level, text) entries for one solve."""
    unit = result.force_unit
    last = len(result.history.objective) - 1
    first = (
        f"start ({result.init}): phi = {result.history.objective[0]:.6f} "
        f"(evaluated in {unit}); method {result.method}"
    )
    level = "INFO" if result.converged else "WARN"
    end = (
        f"{result.status}: {result.message}; phi = {result.objective:.6f} (evaluated in {unit}); "
        f"equilibrium residual {result.equilibrium_residual_N:.2e} N; "
        f"relative KKT residual {result.kkt_residual:.1e}; "
        f"wall time {1e3 * result.wall_time_s:.2f} ms"
    )
    entries = [(0, "INFO", first), (last, level, end)]
    if not result.inside_cones:
        entries.append(
            (last, "ERROR", "the final forces are not strictly inside every friction cone")
        )
    return entries


def send_entries(rec: rr.RecordingStream, index: rr.TimeColumn, levels, texts) -> None:
    """All entries in one ``send_columns`` call, one per row of ``index``."""
    rec.send_columns(
        paths.LOG,
        indexes=[index],
        strict=True,
        columns=rr.TextLog.columns(text=list(texts), level=list(levels)),
    )


def pressure_note(statics) -> str:
    """Where the pressures in the labels come from."""
    return "pressures: " + (
        "from the arm model" if statics is not None else "n/a (no arm model given)"
    )


def limit_entries(statics) -> list[str]:
    """One line per arm limit violated: ``"clamp_3: <the arm model's message>"``."""
    if statics is None:
        return []
    return [
        f"{name}: {message}"
        for name, messages in zip(statics.names, statics.limit_messages)
        for message in messages
    ]


def log_solve(rec: rr.RecordingStream, result, statics=None, extra=()) -> None:
    """The solve's entries, then a WARN entry per arm limit violated at the optimum (and per
    ``extra`` text)."""
    last = len(result.history.objective) - 1
    warnings = [*limit_entries(statics), *extra]
    entries = solve_entries(result) + [(last, "WARN", text) for text in warnings]
    ticks, levels, texts = zip(*entries)
    send_entries(rec, rr.TimeColumn("iteration", sequence=np.array(ticks)), levels, texts)


def log_infeasible(rec: rr.RecordingStream, error: InfeasibleLoad, unit: str) -> None:
    send_entries(
        rec, rr.TimeColumn("iteration", sequence=[0]), ["ERROR"], [infeasible_text(error, unit)]
    )


def case_entry(step: str, result, unit: str, statics=None) -> tuple[str, str]:
    """(level, text) for one load case of a sequence; ``result`` a ForceResult or InfeasibleLoad."""
    if isinstance(result, InfeasibleLoad):
        return "ERROR", f"{step}: {infeasible_text(result, unit)}"
    limits = limit_entries(statics)
    level = "INFO" if result.converged and result.inside_cones and not limits else "WARN"
    text = (
        f"{step}: {result.status} after {result.iterations} iterations ({result.method}), "
        f"phi = {result.objective:.6f} (evaluated in {unit}), largest normal force "
        f"{format_force(float(np.max(result.normal_forces_N)), unit)}"
    )
    if statics is not None:
        text += f", largest pressure {np.max(statics.pressure_Pa) / 1e5:.2f} bar (gauge)"
    return level, "; ".join([text, *limits])


def scenario_markdown(scenario, lines: list[str]) -> str:
    """The scenario in a few lines of markdown, plus run-specific ``lines``."""
    w = scenario.wrench_N
    out = [
        f"# {scenario.name}",
        "",
        scenario.description or "",
        "",
        (
            f"- {scenario.count} clamps, mu = {scenario.fixture.mu:g}, "
            f"{scenario.fixture.contact_model} contact, "
            f"part radius R = {scenario.part.radius_m:g} m"
        ),
        (
            f"- w = ({', '.join(f'{v:.6g}' for v in w[:3])}) N, "
            f"({', '.join(f'{v:.6g}' for v in w[3:])}) N m (what the clamps exert on the part)"
        ),
        f"- phi is evaluated in {scenario.force_unit}",
        (
            "- 3D views: the world, Z up against gravity; the fixture in the object frame "
            "B-X0Y0Z0 [m] (X0 the part axis, its axes at the centre); arrows point into the part"
        ),
    ]
    out += [f"- {line}" for line in lines]
    if scenario.assumptions:
        out += ["", "## Assumptions", *[f"- {a}" for a in scenario.assumptions]]
    return "\n".join(out) + "\n"


def log_info(rec: rr.RecordingStream, scenario, lines: list[str]) -> None:
    rec.log(
        paths.INFO,
        rr.TextDocument(scenario_markdown(scenario, lines), media_type=rr.MediaType.MARKDOWN),
        static=True,
        strict=True,
    )

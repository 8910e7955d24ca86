"""One scenario under each objective, side by side (``twin demo``, the README's table).

Each row runs the pipeline (optimizer, full arm statics) under one objective at the
scenario's supply; when ``paper-limited`` cannot hold the load there (it exits 3), a second
``paper-limited`` row shows it at the least supply rounded up to a whole bar. This report
runs :func:`twin.pipeline.run`, so it sits above the pipeline (and above
:mod:`twin.objectives`, which the pipeline calls).
"""

from __future__ import annotations

import math

import numpy as np

from .arm import FixtureArms
from .objectives.report import BAR
from .pipeline import run
from .report import format_table
from .units import force_scale

OBJECTIVES = ("paper", "paper-limited", "min-pressure")


def _row(scenario, kind: str, outcome) -> dict:
    supply = float(outcome.arms.arrays.supply_Pa.max())
    row = {"objective": kind, "supply_pressure_Pa": supply, "feasible": outcome.feasible}
    if not outcome.feasible:
        least = getattr(outcome.infeasible, "min_supply_pressure_Pa", None)
        row.update(peak_pressure_Pa=None, total_normal_N=None, phi=None, over_supply=None,
                   min_supply_pressure_Pa=least)
        return row
    result, statics = outcome.result, outcome.statics
    row.update(
        peak_pressure_Pa=float(statics.pressure_Pa.max()),
        total_normal_N=float(result.normal_forces_N.sum()),
        phi=float(result.objective),
        over_supply=int((statics.pressure_Pa > statics.supply_pressure_Pa).sum()),
        min_supply_pressure_Pa=None,
    )
    return row


def comparison_rows(scenario) -> list[dict]:
    """Per objective: supply, peak pressure [Pa], total normal force [N], phi, clamps over supply.

    An infeasible ``paper-limited`` row carries ``min_supply_pressure_Pa`` and is followed by a
    ``paper-limited`` row at that pressure rounded up to a whole bar.
    """
    arms = FixtureArms.from_scenario(scenario)
    rows = []
    for kind in OBJECTIVES:
        rows.append(_row(scenario, kind, run(scenario, objective=kind, arms=arms)))
        least = rows[-1]["min_supply_pressure_Pa"]
        if kind == "paper-limited" and least is not None and np.isfinite(least):
            supply = math.ceil(least / BAR + 1e-9) * BAR
            richer = scenario.updated({"arm.supply_pressure_Pa": supply})
            rows.append(_row(richer, kind, run(richer, objective=kind)))
    return rows


def comparison_lines(scenario) -> list[str]:
    """``twin demo``'s table: the scenario under each objective, at its supply pressure."""
    unit = scenario.force_unit
    s = force_scale(unit)
    headers = ["objective", "supply [bar]", "peak pressure [bar]", f"total normal [{unit}]",
               f"phi [{unit}]", "clamps over supply"]
    table = []
    for row in comparison_rows(scenario):
        supply = f"{row['supply_pressure_Pa'] / BAR:.1f}"
        if not row["feasible"]:
            least = row["min_supply_pressure_Pa"]
            why = (f"exits 3: needs {least / BAR:.2f} bar" if least is not None
                   else "infeasible")
            table.append([row["objective"], supply, why, "-", "-", "-"])
            continue
        table.append([row["objective"], supply, f"{row['peak_pressure_Pa'] / BAR:.3f}",
                      f"{row['total_normal_N'] / s:.2f}", f"{row['phi']:.4g}",
                      str(row["over_supply"])])
    return [f"{scenario.name} under each objective (full arm statics; phi of Eq. 14 in {unit}):",
            *format_table(headers, table).splitlines()]

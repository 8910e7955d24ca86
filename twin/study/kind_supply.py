"""Study type ``supply``: the disturbance margin against the supply pressure or the bore.

Variables are ordinary arm fields, ``arm.supply_pressure_Pa`` and/or ``arm.bore_m`` (every
clamp; an ISO 15552 bore, the arm parameters validate it). Each case runs the standard chain
(:meth:`GroupContext.default`) and then, through :func:`twin.pipeline.run` with the arms, the
capacity (:func:`twin.objectives.capacity_report`) and the margin
(:func:`twin.objectives.disturbance_margin`). Extra columns, SI:

* ``min_supply_pressure_Pa`` (the least supply that holds the load with the case's arms),
  ``holds_at_supply``, ``safety_factor`` (the arms hold that many times the load);
* ``margin_worst_N`` (the worst direction, moments as force at the part radius) and
  ``margin_worst_clamp``; per signed axis ``margin_<fx|fy|fz>_<pos|neg>_N`` and
  ``margin_<mx|my|mz>_<pos|neg>_Nm``. Margins are missing where the load is not held.

The figure: the worst-direction margin and the safety factor against the swept variable, one
line per value of the other, the least supply pressure marked.
"""

from __future__ import annotations

import numpy as np

from ..errors import ScenarioError
from .summary import column, floats

SUPPLY, BORE = "arm.supply_pressure_Pa", "arm.bore_m"
AXIS_COLUMNS = tuple(
    f"margin_{kind}{axis}_{sign}_{'N' if kind == 'f' else 'Nm'}"
    for kind in "fm" for axis in "xyz" for sign in ("pos", "neg")
)
"""Columns of the 12 signed axes, in :data:`twin.objectives.AXES`' order."""


def _case_columns(outcome) -> dict[str, object]:
    from ..errors import SolverError
    from ..objectives import capacity_report, disturbance_margin

    try:
        least: float | None = capacity_report(outcome).min_supply_pressure_Pa
    except SolverError:  # no least supply (poses that do not settle): an empty cell, the
        least = None     # case's other columns stand
    margin = disturbance_margin(outcome)
    out = {"min_supply_pressure_Pa": least, "holds_at_supply": margin.held,
           "safety_factor": margin.safety_factor}
    for name, axis in zip(AXIS_COLUMNS, margin.axes):
        out[name] = axis.value
    out["margin_worst_N"] = None if margin.worst is None else margin.worst.value
    out["margin_worst_clamp"] = None if margin.worst is None else margin.worst.limiting_clamp
    return out


def evaluate(group):
    """The standard columns plus the capacity and margin of every feasible case."""
    from ..arm import FixtureArms
    from ..pipeline import run
    from .table import invalid_rows

    arms = None
    if group.arms:
        try:  # before the standard chain, which would raise on a bad arm field
            arms = FixtureArms.from_scenario(group.fixture)
        except ScenarioError as exc:
            return invalid_rows(group.cases, group.inputs, str(exc))
    cols = group.default()
    B = len(group.cases)
    extra = {name: np.full(B, np.nan) for name in ("min_supply_pressure_Pa", "safety_factor",
                                                   "margin_worst_N", *AXIS_COLUMNS)}
    held = np.full(B, np.nan)
    clamp = np.full(B, "", dtype=object)
    if arms is not None:
        with group.stages("margin"):
            for b in range(B):
                gravity = None if group.gravity_mps2 is None else group.gravity_mps2[b]
                outcome = run(group.fixture, wrench_N=group.wrenches_N[b], gravity_mps2=gravity,
                              arms=arms)
                if not outcome.feasible:
                    continue
                values = _case_columns(outcome)
                held[b] = float(values.pop("holds_at_supply"))
                clamp[b] = values.pop("margin_worst_clamp") or ""
                for name, value in values.items():
                    extra[name][b] = np.nan if value is None else value
    cols.update({name: ("float", value) for name, value in extra.items()})
    cols["holds_at_supply"] = ("flag", held)
    cols["margin_worst_clamp"] = ("str", clamp)
    return cols


def _axes(study) -> tuple[str | None, str | None]:
    """(x column, line column): the supply on x when swept, else the bore."""
    supply, bore = column(study, SUPPLY), column(study, BORE)
    return (supply, bore) if supply is not None else (bore, None)


def summarise(study, table) -> dict:
    """Per line (bore): the least supply pressure, the smallest swept value that holds, margins."""
    x, line = _axes(study)
    if x is None:
        raise ScenarioError("variables", f"a supply study varies {SUPPLY} or {BORE}")
    groups = [(None, table)] if line is None else list(table.groupby(line, sort=True))
    out = []
    for key, rows in groups:
        rows = rows.sort_values(x)
        xs, factor = floats(rows[x]), floats(rows["safety_factor"])
        held = [float(v) for v, f in zip(xs, factor) if f > 1.0]
        least = floats(rows["min_supply_pressure_Pa"])
        entry = {
            "x": x, "values": [float(v) for v in xs],
            "min_supply_pressure_Pa": float(np.nanmin(least)) if np.isfinite(least).any()
            else None,
            "held_from": held[0] if held else None,
            "safety_factor": [float(v) for v in factor],
            "margin_worst_N": [float(v) for v in floats(rows["margin_worst_N"])],
        }
        if line is not None:
            entry[line] = float(key.item() if hasattr(key, "item") else key)
        out.append(entry)
    return {"supply": out}


def _value_text(column_name: str, value: float) -> str:
    if column_name.endswith("supply_pressure_Pa"):
        return f"{value / 1e5:g} bar"
    return f"{1e3 * value:g} mm"


def lines(summary) -> list[str]:
    out = []
    for entry in summary.get("supply", []):
        name = next((k for k in entry if k.startswith("arm.")), None) or entry["x"]
        where = f"{name} = {_value_text(name, entry[name])}: " if name in entry else ""
        least = entry["min_supply_pressure_Pa"]
        text = where + (f"least supply pressure {least / 1e5:.3f} bar" if least is not None
                        else "no least supply pressure (no case feasible)")
        held = entry["held_from"]
        text += (f"; holds from {_value_text(entry['x'], held)}" if held is not None
                 else "; not held anywhere in the grid")
        finite = [m for m in entry["margin_worst_N"] if np.isfinite(m)]
        if finite:
            text += (f"; worst-direction margin up to {max(finite) / 1e3:.2f} kN "
                     f"(safety factor up to {np.nanmax(entry['safety_factor']):.3f})")
        out.append(text)
    return out


def plot(study, table, summary, fig):
    """Worst-direction margin [kN] and safety factor against the swept variable."""
    x, _ = _axes(study)
    scale, unit = (1e5, "bar") if x == column(study, SUPPLY) else (1e-3, "mm")
    axes = fig.subplots(2, 1, sharex=True)
    for entry in summary.get("supply", []):
        name = next((k for k in entry if k.startswith("arm.")), None)
        label = _value_text(name, entry[name]) if name else study.base.name
        xs = np.array(entry["values"]) / scale
        (lines_,) = axes[0].plot(xs, np.array(entry["margin_worst_N"]) / 1e3, marker="o",
                                 label=label)
        axes[1].plot(xs, entry["safety_factor"], marker="o", color=lines_.get_color(),
                     label=label)
        least = entry["min_supply_pressure_Pa"]
        if least is not None and unit == "bar":
            for ax in axes:
                ax.axvline(least / 1e5, color=lines_.get_color(), ls=":", lw=1.2)
    if unit == "bar":
        from ..arm.parameters import scenario_arm_parameters

        rated = max(a.rated_pressure_Pa for a in scenario_arm_parameters(study.base)) / 1e5
        for ax in axes:
            ax.axvline(rated, color="0.5", ls="--", lw=1,
                       label=f"rod rating ({rated:g} bar): the capacity above")
    axes[1].axhline(1.0, color="r", lw=1, label="holds the load (1)")
    axes[0].set_ylabel("worst-direction margin [kN]\n(moments as force at R)")
    axes[1].set_ylabel("safety factor on the load")
    axes[1].set_xlabel(f"{'supply pressure' if unit == 'bar' else 'bore'} [{unit}]"
                       + ("  (dotted: least supply pressure)" if unit == "bar" else ""))
    for ax in axes:
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7)

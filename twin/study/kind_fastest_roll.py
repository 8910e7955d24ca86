"""Study type ``fastest-roll``: the fastest roll without a pad slipping, bracketed.

Per case (any scenario variables; the map the issue asks for varies
``pneumatics.valve_C_m3_per_s_Pa`` and ``part.mass_kg``) the closed-loop roll of
:func:`twin.dynamics.roll` is run along one profile parameter that **reaches its nominal
rate**: the base scenario's ``[motion]`` profile scaled in time by c (rate c v0, acceleration
c^2 a0, jerk c^3 j0), so the profile keeps its shape and, when the base profile reaches its
peak rate, every scaled one does too (the angles of the accelerating and braking phases do not
change). The search:

1. a scan of ``SCAN`` rates, geometric from ``LOWEST`` to ``HIGHEST`` deg/s (all of them);
2. the boundary is the first slip from below: the bracket is the fastest rate that held
   below the first rate that slipped, and that rate;
3. bisection in log rate inside the bracket to ``RESOLUTION`` (5 %).

Every sample is kept; a sample that holds above a slipping one, or slips below a holding one,
is **non-monotone** and reported (the boundary is the first slip from below: the fastest rate
that holds reliably). A case that slips even at the lowest rate has a fastest rate of 0; one
that holds at every rate reports the highest (a lower bound).

Columns: ``fastest_rate_deg_per_s`` (the bracket's lower end: held, reached),
``bracket_low_deg_per_s``, ``bracket_high_deg_per_s``, ``accel_at_fastest_deg_per_s2``,
``move_s_at_fastest`` (the move's duration without the settling), ``limited_by``,
``slips_at_lowest``, ``holds_at_highest``, ``rolls``, ``non_monotone`` (how many samples),
``non_monotone_rates`` (text), ``margin_at_fastest``, ``check_Hz``.
"""

from __future__ import annotations

import numpy as np

from ..errors import TwinError
from .summary import floats

LOWEST, HIGHEST, RESOLUTION, SCAN = 5.0, 720.0, 1.05, 7


def _motion(scenario, rate: float) -> dict:
    """The base [motion] profile scaled in time so that its peak rate is ``rate`` [deg/s]."""
    from ..dynamics import motion_options

    mo = motion_options(scenario)
    c = rate / mo.rate_deg_per_s
    return {"rate_deg_per_s": rate, "accel_deg_per_s2": mo.accel_deg_per_s2 * c**2,
            "jerk_deg_per_s3": mo.jerk_deg_per_s3 * c**3}


def _roll(scenario, rate: float, arms):
    """The roll at peak rate ``rate``: (held, least margin, the result or None)."""
    from ..dynamics import roll
    from ..errors import InfeasibleLoad

    try:
        r = roll(scenario, arms=arms, motion=_motion(scenario, rate))
    except InfeasibleLoad:  # the optimizer finds no force for the dynamic load: not held
        return False, -np.inf, None
    return not (r.slipped or r.lost), r.min_margin, r


def _holds(scenario, rate: float, arms):
    """(held, least slip margin) of the roll at peak rate ``rate`` [deg/s]."""
    held, margin, _ = _roll(scenario, rate, arms)
    return held, margin


def fastest_rate(scenario, arms=None) -> dict:
    """The fastest peak rate [deg/s] of the scenario's roll without slip, bracketed (module
    doc): a dict of the columns (without ``check_Hz``) and ``samples`` [(rate, held)]."""
    from ..arm import FixtureArms

    arms = arms or FixtureArms.from_scenario(scenario)
    samples: dict[float, tuple[bool, float]] = {}

    def run(rate: float) -> bool:
        if rate not in samples:
            samples[rate] = _holds(scenario, rate, arms)
        return samples[rate][0]

    grid = np.geomspace(LOWEST, HIGHEST, SCAN)
    scanned = [run(float(r)) for r in grid]  # all of them: a hold above a slip is reported
    first_slip = next((float(r) for r, held in zip(grid, scanned) if not held), None)
    if first_slip is None:
        lo, hi = HIGHEST, np.inf
    elif first_slip == grid[0]:
        lo, hi = 0.0, float(grid[0])
    else:
        lo, hi = float(grid[grid < first_slip][-1]), first_slip
        while hi / lo > RESOLUTION:
            mid = float(np.sqrt(lo * hi))
            if run(mid):
                lo = mid
            else:
                hi = mid
    odd = sorted(r for r, (held, _) in samples.items()
                 if (held and r > hi) or (not held and 0 < r < lo))
    margin = samples[lo][1] if lo in samples else np.nan
    accel = _motion(scenario, lo)["accel_deg_per_s2"] if lo > 0 else np.nan
    return {"fastest_rate_deg_per_s": float(lo), "bracket_low_deg_per_s": float(lo),
            "bracket_high_deg_per_s": float(hi),
            "accel_at_fastest_deg_per_s2": float(accel),
            "move_s_at_fastest": _move_s(scenario, lo), "limited_by": "rate",
            "slips_at_lowest": lo == 0.0, "holds_at_highest": first_slip is None,
            "rolls": len(samples), "non_monotone": len(odd),
            "non_monotone_rates": ", ".join(
                f"{r:.4g} ({'held' if samples[r][0] else 'slipped'})" for r in odd),
            "margin_at_fastest": float(margin),
            "samples": sorted((float(r), bool(h)) for r, (h, _) in samples.items())}


def _move_s(scenario, rate: float) -> float:
    """The move's duration [s] at peak rate ``rate`` (without the settling)."""
    if rate <= 0:
        return np.nan
    from ..dynamics import motion_options
    from ..motion.profile import profile_from_options

    mo = motion_options(scenario, **_motion(scenario, rate))
    return float(profile_from_options(mo).duration_s - 2 * mo.settle_s)


def evaluate(group):
    """The fastest roll of every case of the group."""
    from ..arm import FixtureArms
    from .derived import apply_fixture

    arms = FixtureArms.from_scenario(group.fixture)
    rows = []
    with group.stages("roll"):
        for values in group.values:
            try:
                case = apply_fixture(group.base, values, {})
                row = fastest_rate(case, arms)
                row["check_Hz"] = _check_Hz(case, arms)
                rows.append(row)
            except TwinError as exc:
                rows.append(str(exc))
    B = len(group.cases)
    ok = np.array([not isinstance(r, str) for r in rows])

    def col(key, default=np.nan):
        return np.array([r[key] if isinstance(r, dict) else default for r in rows], dtype=float)

    def text(key):
        return np.array([r[key] if isinstance(r, dict) else "" for r in rows] or [""] * B,
                        dtype=object)

    cols = {"case": ("int", np.asarray(group.cases, dtype=np.int64))}
    cols.update({k: ("value", np.asarray(v, dtype=object)) for k, v in group.inputs.items()})
    fastest = col("fastest_rate_deg_per_s")
    cols["status"] = ("str", np.where(ok, "ok", "invalid"))
    cols["feasible"] = ("bool", ok)
    cols["holds"] = ("bool", ok & (np.nan_to_num(fastest) > 0))
    for key in ("fastest_rate_deg_per_s", "bracket_low_deg_per_s", "bracket_high_deg_per_s",
                "accel_at_fastest_deg_per_s2", "move_s_at_fastest", "rolls", "non_monotone",
                "margin_at_fastest", "check_Hz"):
        cols[key] = ("float", col(key))
    cols["slips_at_lowest"] = ("flag", col("slips_at_lowest"))
    cols["holds_at_highest"] = ("flag", col("holds_at_highest"))
    cols["limited_by"] = ("str", text("limited_by"))
    cols["non_monotone_rates"] = ("str", text("non_monotone_rates"))
    cols["message"] = ("str", np.array([r if isinstance(r, str) else "" for r in rows] or [""] * B))
    return cols


def _check_Hz(scenario, arms) -> float:
    """The slip check's rate the case's rolls ran at [Hz]."""
    from ..dynamics.roll import prepare_roll

    return float(prepare_roll(scenario, arms=arms, motion={"turn_deg": 1.0,
                                                           "settle_s": 0.0}).check_Hz)


def _axes(study):
    return [v.column for v in study.variables][:2]


def _value(row, key):
    return float(row[key]) if key in row and row[key] is not None else np.nan


def summarise(study, table) -> dict:
    entries = []
    for _, row in table.iterrows():
        entries.append({**{c: float(row[c]) for c in _axes(study)},
                        "fastest_rate_deg_per_s": float(row["fastest_rate_deg_per_s"]),
                        "bracket_high_deg_per_s": _value(row, "bracket_high_deg_per_s"),
                        "accel_at_fastest_deg_per_s2": _value(row,
                                                              "accel_at_fastest_deg_per_s2"),
                        "move_s_at_fastest": _value(row, "move_s_at_fastest"),
                        "non_monotone_rates": str(row.get("non_monotone_rates", "") or "")})
    return {"fastest_roll": entries, "lowest_deg_per_s": LOWEST, "highest_deg_per_s": HIGHEST,
            "resolution": RESOLUTION}


def plot(study, table, summary, fig):
    axes = _axes(study)
    ax = fig.subplots()
    fastest = floats(table["fastest_rate_deg_per_s"])
    if len(axes) == 1:
        x = floats(table[axes[0]])
        order = np.argsort(x)
        high = floats(table["bracket_high_deg_per_s"]) if "bracket_high_deg_per_s" in table \
            else fastest
        ax.fill_between(x[order], fastest[order], np.minimum(high[order], HIGHEST), alpha=0.3,
                        label="bracket (held below, slipped above)")
        ax.plot(x[order], fastest[order], "o-", label="fastest roll that held")
        ax.set_xlabel(axes[0])
        ax.legend(fontsize=8)
    else:
        xs, ys = np.unique(floats(table[axes[0]])), np.unique(floats(table[axes[1]]))
        grid = np.full((len(ys), len(xs)), np.nan)
        notes = np.full(grid.shape, "", dtype=object)
        for _, row in table.iterrows():
            j = np.searchsorted(ys, float(row[axes[1]]))
            i = np.searchsorted(xs, float(row[axes[0]]))
            grid[j, i] = float(row["fastest_rate_deg_per_s"])
            high = _value(row, "bracket_high_deg_per_s")
            accel = _value(row, "accel_at_fastest_deg_per_s2")
            odd = str(row.get("non_monotone_rates", "") or "")
            notes[j, i] = (f"{grid[j, i]:.0f}" + ("" if not np.isfinite(high) else
                                                   f"-{high:.0f}") + " deg/s"
                           + ("" if not np.isfinite(accel) else f"\n{accel:.0f} deg/s^2")
                           + ("\n(non-monotone)" if odd else ""))
        mesh = ax.pcolormesh(xs, ys, grid, shading="nearest", cmap="viridis", vmin=0)
        fig.colorbar(mesh, ax=ax, label="fastest roll without slip [deg/s] (peak rate reached)")
        for j, y in enumerate(ys):
            for i, x in enumerate(xs):
                ax.text(x, y, notes[j, i], ha="center", va="center", color="w", fontsize=7)
        labels = {v.column: v.label or v.column for v in study.variables}
        ax.set_xlabel(labels[axes[0]])
        ax.set_ylabel(labels[axes[1]])
    ax.set_title(f"fastest roll without a pad slipping: the bracket (held - slipped), the "
                 f"acceleration at it; the profile scaled in time ({LOWEST:g} to {HIGHEST:g} "
                 "deg/s)", fontsize=8)


def lines(summary) -> list[str]:
    out = []
    for e in summary.get("fastest_roll", []):
        keys = ("fastest_rate_deg_per_s", "bracket_high_deg_per_s", "accel_at_fastest_deg_per_s2",
                "move_s_at_fastest", "non_monotone_rates")
        where = ", ".join(f"{k} = {v:g}" for k, v in e.items() if k not in keys)
        rate, high = e["fastest_rate_deg_per_s"], e.get("bracket_high_deg_per_s", np.nan)
        if rate == 0:
            text = "slips even at the lowest rate"
        elif rate >= summary["highest_deg_per_s"]:
            text = f">= {rate:.0f} deg/s (no slip at the highest rate tried)"
        else:
            text = (f"fastest roll {rate:.0f} deg/s (bracket {rate:.4g} to {high:.4g} deg/s; "
                    f"{e.get('accel_at_fastest_deg_per_s2', np.nan):.4g} deg/s^2, the move "
                    f"{e.get('move_s_at_fastest', np.nan):.3g} s)")
        if e.get("non_monotone_rates"):
            text += f"; non-monotone samples: {e['non_monotone_rates']}"
        out.append(f"{where}: {text}")
    return out

"""The studies' answers: the README's table and docs/studies.md, from fresh runs of studies/*.toml.

Each study runs once per generator run (:meth:`twin.docs.runs.Runs.study`), which also writes
its figure to ``docs/figures/study_<name>.png``.
"""

from __future__ import annotations

import numpy as np

from ..compare import RESIDUALS
from ..registry import section
from .common import bar, kN, md_table

PENDING_ROWS = (
    ("| forward-map | the optimizer's pressures scaled 0.5 to 1.5, at mu 0.2 to 0.8 | at mu 0.4 "
    "they hold from x1.00 to x1.25; more pressure turns the part once only two pads stick |"),
    ("| fastest-roll | the fastest 90 deg roll without slip per valve size and part mass | 2 t: "
    "152 / 295 / >= 720 deg/s for C = 0.5 / 1.5 / 3.5 dm^3/(s bar) |"),
)
"""Rows not generated yet, kept as they were (their studies run the forward and dynamic twins,
which are being reworked): give them a function like the others when those land."""


def _angles(peaks: dict, rtol: float = 1e-6) -> tuple[float, list[int]]:
    """The highest value over the clamps and the roll angles [deg] where it is reached (every
    clamp within ``rtol`` of it: mirror clamps tie)."""
    top = max(p["max"] for p in peaks.values())
    angles = sorted({round(p["roll_deg"]) for p in peaks.values()
                     if p["max"] >= top * (1 - rtol)})
    return top, angles


def _rolling(runs) -> dict:
    _, s = runs.study("rolling")
    normal, normal_at = _angles(s["peak_normal_N"])
    pressure, pressure_at = _angles(s["peak_pressure_Pa"])
    by_clamp = sorted(s["peak_pressure_Pa"].items(), key=lambda kv: -kv[1]["max"])
    mirror = next(v["max"] for k, v in by_clamp if v["max"] < pressure * (1 - 1e-6))
    return {"normal": normal, "normal_at": normal_at, "pressure": pressure,
            "pressure_at": pressure_at, "holds": s["holds_all"], "cases": s["cases"],
            "top": [(k, v["roll_deg"]) for k, v in by_clamp if v["max"] >= pressure * (1 - 1e-6)],
            "mirror": mirror}


def _slash(angles) -> str:
    return " / ".join(str(a) for a in angles)


def _friction(runs) -> dict:
    _, s = runs.study("friction")
    parts = {int(p["part.mass_kg"]): p for p in s["parts"]}
    light, heavy = parts[min(parts)], parts[max(parts)]
    mu = np.round(np.array(light["mu"]), 6)
    k_light = int(np.argmax(light["peak_pressure_Pa"]))
    heavy_p = np.array(heavy["peak_pressure_Pa"])
    k_best = int(np.argmin(heavy_p))
    k_03 = int(np.argmin(np.abs(mu - 0.3)))
    return {"light": light, "heavy": heavy, "mu": mu, "k_light": k_light, "k_best": k_best,
            "k_03": k_03, "light_t": min(parts) / 1e3, "heavy_t": max(parts) / 1e3,
            "heavy_best": heavy_p[k_best], "smallest_mu": light["smallest_mu_cones"]}


def _failure(runs) -> dict:
    _, s = runs.study("clamp-failure")
    intact = next(f for f in s["failures"] if f["failed_clamp"] == 0)
    lost = [f for f in s["failures"] if f["failed_clamp"] != 0]
    worst = max(f["worst_pressure_Pa"]["value"] for f in lost)
    which = [f"clamp_{f['failed_clamp']}" for f in lost
             if f["worst_pressure_Pa"]["value"] >= worst * (1 - 1e-6)]
    return {"holds": all(f["holds_all"] for f in s["failures"]), "intact":
            intact["worst_pressure_Pa"]["value"], "worst": worst, "which": which,
            "cases": s["cases"]}


def _tolerance(runs) -> dict:
    _, s = runs.study("tolerance")
    rows = s["deviations"]
    p = np.array([r["peak_pressure_Pa"] for r in rows])
    dev = np.array([r["part.radius_deviation_m"] for r in rows])
    swing = max(r["max_abs_swing_rad"] for r in rows)
    return {"swing_deg": np.degrees(swing), "change": (p.max() - p.min()) / p.max(),
            "low": (dev.min(), p[np.argmin(dev)]), "high": (dev.max(), p[np.argmax(dev)]),
            "holds": s["holds_all"], "cases": s["cases"]}


def _layout(runs) -> dict:
    _, s = runs.study("layout")
    search = s["search"]
    return {"base": search["base_layout"], "grid": search["grid_best"],
            "refined": search["refined"], "even": search["candidates"][0],
            "cases": s["cases"], "layouts": search["layouts"], "valid": search["valid_layouts"]}


def _supply(runs) -> list[dict]:
    _, s = runs.study("supply")
    out = []
    for row in s["supply"]:
        factors = np.array(row["safety_factor"])
        values = np.array(row["values"])
        flat = values[np.flatnonzero(np.isclose(factors, factors[-1], rtol=1e-9))[0]]
        out.append({"bore_mm": round(1e3 * row["arm.bore_m"]),
                    "least": row["min_supply_pressure_Pa"], "flat_from": flat})
    return out


def _common(runs) -> dict:
    _, s = runs.study("common-pressure")
    rows = s["common_pressure"]
    held = [r for r in rows if r["common_pressure_Pa"] is not None]
    above = [r["common_pressure_Pa"] / r["optimizer_peak_pressure_Pa"] - 1 for r in held]
    air = [r["common_pressure_Pa"] / r["optimizer_mean_pressure_Pa"] for r in held]
    masses = [r["part.mass_kg"] / 1e3 for r in held]
    never = [r["part.mass_kg"] / 1e3 for r in rows if r["common_pressure_Pa"] is None]
    return {"above": (min(above), max(above)) if held else None,
            "air": (min(air), max(air)) if held else None,
            "masses": (min(masses), max(masses)) if held else None,
            "never": min(never) if never else None, "rows": rows}


def _common_answer(com: dict) -> str:
    parts = []
    if com["masses"] is not None:
        parts.append(f"{_range(com['masses'], 'g')} t: "
                     f"{_range(tuple(100 * a for a in com['above']), '.0f')} % above the "
                     f"optimizer's peak, {_range(com['air'], '.1f')} x its mean air")
    if com["never"] is not None:
        parts.append(f"from {com['never']:g} t on no common pressure holds (the part moves)")
    return "; ".join(parts)


def _range(pair, spec: str) -> str:
    lo, hi = format(pair[0], spec), format(pair[1], spec)
    return lo if lo == hi else f"{lo} to {hi}"


@section("studies-table")
def studies_table(runs) -> str:
    """The README's table of the shipped studies and their answers."""
    r, f, c = _rolling(runs), _friction(runs), _failure(runs)
    t, lay, sup, com = _tolerance(runs), _layout(runs), _supply(runs), _common(runs)
    light = f["light"]
    held_everywhere = light["smallest_mu_held_in_grid"] == float(f["mu"][0])
    rows = [
        ["rolling", ("forces and pressures as the ring rolls the part 0 to 360 deg "
         "(quasi-static)"),
         (f"peak normal force {kN(r['normal']):.1f} kN at {_slash(r['normal_at'])} deg, peak "
         f"pressure {bar(r['pressure']):.2f} bar at {_slash(r['pressure_at'])} deg")],
        ["friction", (f"mu {f['mu'][0]:g} to {f['mu'][-1]:g} for the {f['light_t']:g} t and "
         f"{f['heavy_t']:g} t parts"),
         (f"{f['light_t']:g} t holds at every mu ({bar(light['peak_pressure_Pa'][0]):.1f} bar at "
          f"mu = {f['mu'][0]:g})" if held_everywhere else
          f"{f['light_t']:g} t holds from mu = {light['smallest_mu_held_in_grid']:g}")
         + f"; {f['heavy_t']:g} t needs at least {bar(f['heavy_best']):.1f} bar, so never at "
         "6 bar; with force closure any mu > 0 holds on friction alone: the supply pressure, "
         "not mu, is the limit"],
        ["clamp-failure", "each clamp lost in turn, over a full roll",
         (f"{'always holds' if c['holds'] else 'does not always hold'}; worst pressure "
         f"{bar(c['worst']):.2f} bar ({bar(c['intact']):.2f} bar intact)")],
        ["tolerance", "radius -5 to +5 mm, 5 mm oval",
         (f"the swing joint takes it up (up to {t['swing_deg']:.1f} deg); pressure changes by "
         f"{100 * t['change']:.1f} %")],
        ["layout", "clamp angles minimising the peak pressure over a full roll",
         (f"({lay['even']['a_deg']:g} deg, {lay['even']['b_deg']:g} deg) evenly spaced: "
         f"{bar(lay['even']['worst']):.2f} bar, against {bar(lay['base']['worst']):.2f} bar for "
         "the paper's layout")],
        ["supply", "the paper example's margin against the supply pressure and the bore",
         ", ".join(f"{s['bore_mm']} mm{' bores hold 15 t' if k == 0 else ''} from "
                   f"{bar(s['least']):.2f} bar" for k, s in enumerate(sup))
         + f"; above {bar(sup[0]['flat_from']):g} bar the rod rating, not the supply, limits"],
        PENDING_ROWS[0],
        ["common-pressure", ("one pressure on every clamp (shop practice) against the "
         "optimizer's distribution"),
         _common_answer(com)],
        PENDING_ROWS[1],
    ]
    lines = ["| study | question | answer (2 t part unless said, default arms, 6 bar supply) |",
             "|---|---|---|"]
    lines += [row if isinstance(row, str) else "| " + " | ".join(row) + " |" for row in rows]
    return "\n".join(lines) + "\n"


@section("study-rolling")
def study_rolling(runs) -> str:
    """docs/studies.md: the rolling study's answer."""
    r = _rolling(runs)
    top = "; ".join(f"{k} at {v:g} deg" for k, v in r["top"])
    return (
        f"The 2 t part rolled through 0..360 deg in 1 deg steps ({r['cases']} cases): the "
        "quasi-static force distribution the paper names as future work. The weight moves from "
        "clamp to clamp; whenever it points between the paired clamps 1/2 and 7/8 one clamp "
        f"carries nearly all of it: highest normal force {kN(r['normal']):.1f} kN (at "
        f"{_slash(r['normal_at'])} deg, mirror clamps alike), highest pressure "
        f"{bar(r['pressure']):.2f} bar ({top}), "
        f"{'below the 6 bar supply at every angle' if r['holds'] else 'not held everywhere'}. "
        "The arms' own weight and their pivot side make the pressures of mirror clamps differ "
        f"slightly ({bar(r['pressure']):.3f} vs {bar(r['mirror']):.3f} bar)."
    )


@section("study-friction", tolerance=RESIDUALS)
def study_friction(runs) -> str:
    """docs/studies.md: the friction study's answer."""
    f = _friction(runs)
    light, heavy, mu = f["light"], f["heavy"], f["mu"]
    return (
        f"mu from {mu[0]:g} to {mu[-1]:g} for the {f['light_t']:g} t and the {f['heavy_t']:g} t "
        "part, with the paper's Section 4 load per unit mass (0.667 m/s^2 axial, 3.333 m/s^2 "
        "lateral) on top of gravity. With force closure the cones alone hold any load at any "
        f"mu > 0 (`twin.feasibility.smallest_mu` gives {f['smallest_mu']:.1e}: the squeeze just "
        "grows as mu falls), so what decides is the supply pressure. The "
        f"{f['light_t']:g} t part holds at every mu of the grid (peak "
        f"{bar(light['peak_pressure_Pa'][0]):.1f} bar at mu = {mu[0]:g}, "
        f"{bar(light['peak_pressure_Pa'][f['k_03']]):.1f} bar at mu = {mu[f['k_03']]:g}); the "
        f"{f['heavy_t']:g} t part needs {bar(f['heavy_best']):.1f} bar at best (mu = "
        f"{mu[f['k_best']]:g}) and {bar(heavy['peak_pressure_Pa'][0]):.1f} bar at mu = "
        f"{mu[0]:g}, so it is not held at 6 bar with these arms at any mu. The optimum of Eq. 14 "
        "is not the pressure optimum: its W_p mu f_z term makes the peak force rise again above "
        f"mu = {mu[f['k_best']]:g}."
    )


@section("study-clamp-failure")
def study_clamp_failure(runs) -> str:
    """docs/studies.md: the clamp-failure study's answer."""
    c = _failure(runs)
    return (
        f"Each clamp lost in turn, with the 2 t part rolled every 15 deg ({c['cases']} cases). "
        f"The remaining seven hold in {'every case' if c['holds'] else 'not every case'}; the "
        f"worst pressure rises from {bar(c['intact']):.2f} bar (all clamps) to "
        f"{bar(c['worst']):.2f} bar ({' or '.join(c['which'])} lost), carried by the neighbour "
        "of the lost clamp."
    )


@section("study-tolerance")
def study_tolerance(runs) -> str:
    """docs/studies.md: the tolerance study's answer."""
    t = _tolerance(runs)
    (d_lo, p_lo), (d_hi, p_hi) = t["low"], t["high"]
    return (
        f"Radius deviation {1e3 * d_lo:g}..+{1e3 * d_hi:g} mm, round and 5 mm out of round, 2 t "
        f"part under gravity ({t['cases']} cases). The deviation is taken up by the swing joint "
        f"(up to {t['swing_deg']:.1f} deg); the adapt, tilt and felt deflections are set by the "
        f"forces and do not change; the peak pressure changes by {100 * t['change']:.1f} % "
        f"({bar(p_lo):.3f} bar at {1e3 * d_lo:+g} mm to {bar(p_hi):.3f} bar at "
        f"{1e3 * d_hi:+g} mm): within this range the tolerance does not matter for the valves."
    )


@section("study-layout")
def study_layout(runs) -> str:
    """docs/studies.md: the layout search's answer."""
    lay = _layout(runs)
    base, grid, refined, even = lay["base"], lay["grid"], lay["refined"], lay["even"]
    gain = 1 - even["worst"] / base["worst"]
    return (
        "Searched: the paper's mirror-symmetric family, clamps at a, 180 + a, 180 - a, 360 - a "
        "and b, 180 + b, 180 - b, 360 - b (deg), on a 5 deg grid (a = 10..80, b = 10..85: "
        f"{lay['layouts']} layouts, {lay['valid']} with clamps at least 10 deg apart), each "
        "evaluated over a full roll (24 load cases, every 15 deg) with the worst peak pressure "
        "as objective; a layout counts only if it holds every case. Then "
        "`scipy.optimize.minimize` (Nelder-Mead, bounded, simplex one grid step wide) from the "
        f"three best distinct grid layouts, {refined['evaluations']} evaluations at most. The "
        f"paper's layout ({base['a_deg']:.2f}, {base['b_deg']:.2f}) needs "
        f"{bar(base['worst']):.2f} bar; the grid finds {bar(grid['worst']):.3f} bar at "
        f"({grid['a_deg']:g}, {grid['b_deg']:g}) and its mirror twin ({grid['b_deg']:g}, "
        f"{grid['a_deg']:g}); the refinement reaches {bar(refined['worst']):.3f} bar at "
        f"({refined['a_deg']:.2f}, {refined['b_deg']:.2f}), next to the evenly spaced layout "
        f"({even['a_deg']:g}, {even['b_deg']:g}), {bar(even['worst']):.3f} bar: for a part that "
        "rolls all the way round, evenly spaced clamps beat the paper's layout by "
        f"{100 * gain:.0f} % in peak pressure."
    )


@section("study-speed")
def study_speed(runs) -> str:
    """docs/studies.md: the study runner's speed (benchmarks/study_speed.py)."""
    t = runs.timings
    rows, machine = [], ""
    serial = t.span("study_speed", "serial [cases/s]")
    for key, label in (("serial", "serial, per case (`twin.solve` + `FixtureArms.statics`)"),
                       ("batched", "batched, 1 process"),
                       ("processes", "process pool, 2 workers"),
                       ("dask", "Dask LocalCluster, 2 workers")):
        rate = t.span("study_speed", f"{key} [cases/s]")
        wall = t.span("study_speed", f"{key} wall [s]")
        machine = rate.machine
        rows.append([label, wall.text(".1f"), rate.text(".0f"),
                     type(rate)(rate.low / serial.high, rate.high / serial.low, 0, "").text(
                         ".1f")])
    compute = t.span("study_speed", "batched optimizer+arms [cases/s]")
    table = md_table(["run", "wall [s]", "cases/s", "x serial"], rows, "|---|---:|---:|---:|")
    return (
        f"`python benchmarks/study_speed.py --save` times a 10,000-case rolling study (one "
        "fixture, 8 clamps, arms included) against the loop a user would write, `twin.solve` + "
        f"`FixtureArms.statics` per case. Ranges over {serial.runs} runs on {machine} (shared "
        "with other jobs; `x serial` spans the extremes of both):\n\n"
        f"{table}\n"
        f"Batched, the optimizer and the arms together run {compute.text('.0f')} cases/s "
        "(aim: at least 1000 cases/s). On two shared cores the process pool and Dask gain "
        "little over one batched process for this study: the work per case is already small, "
        "and writing the results stays in the main process. They are there for larger machines "
        "and clusters (`--scheduler ADDRESS`)."
    )

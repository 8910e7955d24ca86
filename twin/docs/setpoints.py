"""docs/setpoints.md: its numbers measured here, its words in a template.

    python -m twin.docs.setpoints [--samples 2000] [--quick] [--out docs/setpoints.md]

runs every measurement the page shows (the hold setpoints against the optimizer's pressures
on hold-2t: the forward check, the roll, the holding probability; paper-15t; the compliance
case; the holding probability against the friction safety, drawn to
``docs/figures/setpoints_probability.png``; the scenario approach's N) and renders
``twin/data/templates/setpoints/setpoints.md.j2``. ``--quick``: few samples, a coarse roll (a
check of the generator, not the page's numbers).
"""

from __future__ import annotations

import argparse
import tempfile
import time
from pathlib import Path

import numpy as np

BAR = 1e5
ROOT = Path(__file__).resolve().parents[2]
TEMPLATE = "setpoints/setpoints.md.j2"
SAFETIES = (1.0, 1.05, 1.1, 1.15, 1.2, 1.25, 1.3, 1.4, 1.5)


def _check(scenario, pressures, arms, tolerance_m=None):
    """The forward twin at the pressures on the static load: a row of the table (its verdict
    at ``tolerance_m`` when given: the tolerance the setpoints are for)."""
    from ..forward import hold
    from ..setpoints.options import with_tolerance

    if tolerance_m is not None:
        scenario = with_tolerance(scenario, tolerance_m)
    r = hold(scenario, pressures, arms=arms)
    return {
        "held": bool(r.held), "verdict": getattr(r, "verdict", "held" if r.held else "not held"),
        "slipping": int(sum(s == "slip" for s in r.states)),
        "displacement_mm": 1e3 * r.pad_displacement_m, "cone_use": float(np.max(r.cone_use)),
    }


def _roll(scenario, pneumatics=None, feedforward=None):
    from ..dynamics import roll

    r = roll(scenario, pneumatics=pneumatics, feedforward=feedforward)
    return {
        "slipped": bool(r.slipped), "margin": float(r.min_margin),
        "first_slip_s": r.first_slip_time_s, "first_slip_clamp": r.first_slip_clamp,
        "first_slip_deg": (None if r.first_slip_time_s is None else float(np.degrees(
            r.series["angle_rad"][np.searchsorted(r.series["time_s"], r.first_slip_time_s)]))),
        "peak_chamber_bar": float(np.nanmax(r.series["pressure_Pa"]) / BAR),
        "realtime": float(r.realtime_factor),
    }


def _mc(scenario, pressures, samples, seed, label):
    from ..setpoints.montecarlo import monte_carlo

    m = monte_carlo(scenario, pressures, samples, seed=seed, label=label)
    return {"samples": m.samples, "held": m.held, "share": m.held_share,
            "lower": m.held_share_lower_95, "fast": int((m.table["path"] == "stick").sum()),
            "rate": m.samples_per_second, "verdicts": m.table["verdict"].value_counts().to_dict()}


def hold_2t(samples: int, seed: int, step: float | None, rolls: bool = True) -> dict:
    """hold-2t: the optimizer's pressures (paper, min-pressure) against the hold setpoints."""
    import twin

    from ..arm import FixtureArms
    from ..dynamics.feedforward import roll_feedforward
    from ..pipeline import run
    from ..setpoints.solve import solve_setpoints

    scenario = twin.load_scenario(ROOT / "scenarios" / "hold-2t.toml")
    arms = FixtureArms.from_scenario(scenario)
    over = {} if step is None else {"roll_step_deg": step}
    t0 = time.perf_counter()
    constant = solve_setpoints(scenario, arms=arms, **over)
    schedule = solve_setpoints(scenario, arms=arms, schedule=True, **over)
    rows = []
    for kind in ("paper", "min-pressure"):
        outcome = run(scenario, objective=kind, arms=arms)
        p = outcome.statics.pressure_Pa
        row = {"name": f"optimizer ({kind})", "peak_bar": p.max() / BAR,
               "total_bar": p.sum() / BAR, "roll": None, "mc": None,
               **_check(scenario, p, arms)}
        if rolls:
            row["roll"] = _roll(scenario, pneumatics={"objective": kind})
        row["mc"] = _mc(scenario, p, samples, seed, kind)
        rows.append(row)
    if rolls:  # the optimizer with roll-2t's old 2 bar squeeze, for comparison
        squeezed = _roll(scenario, pneumatics={"objective": "paper", "squeeze_Pa": 2e5})
    p = constant.pressures_Pa
    row = {"name": "hold setpoints", "peak_bar": p.max() / BAR, "total_bar": p.sum() / BAR,
           "roll": None, "mc": None, **_check(scenario, p, arms)}
    if rolls:
        row["roll"] = _roll(scenario, feedforward=roll_feedforward(scenario, arms,
                                                                   result=constant))
    row["mc"] = _mc(scenario, p, samples, seed, "hold")
    rows.append(row)
    ps = schedule.schedule_Pa
    row = {"name": "hold schedule", "peak_bar": ps.max() / BAR,
           "total_bar": ps[0].sum() / BAR, "roll": None, "mc": None,
           **_check(scenario, ps[0], arms)}
    if rolls:
        row["roll"] = _roll(scenario, feedforward=roll_feedforward(scenario, arms,
                                                                   result=schedule))
    rows.append(row)
    return {
        "rows": rows, "squeezed": squeezed if rolls else None,
        "constant": _summary(constant), "schedule": _summary(schedule),
        "pressures_bar": (constant.pressures_Pa / BAR).tolist(),
        "schedule_peak_bar": float(ps.max() / BAR), "schedule_angles": len(ps),
        "cases": len(constant.case_names), "solve_s": time.perf_counter() - t0,
    }


def _summary(r) -> dict:
    worst = int(np.argmin(r.cone_margins))
    far = int(np.argmax(r.displacements_m))
    return {
        "feasible": r.feasible, "message": r.message, "binding_case": r.binding_case,
        "binding_constraint": r.binding_constraint, "agreement": r.agreement,
        "rounds": r.rounds, "least_margin": float(r.cone_margins[worst]),
        "least_margin_case": r.case_names[worst], "displacement_mm": 1e3 * r.displacements_m[far],
        "displacement_case": r.case_names[far],
        "min_supply_bar": None if r.min_supply_pressure_Pa is None
        else r.min_supply_pressure_Pa / BAR,
        "peak_bar": None if r.pressures_Pa is None else float(r.pressures_Pa.max() / BAR),
    }


def paper_15t() -> dict:
    """paper-15t: the optimizer's pressures, the hold setpoints with 160 and 250 mm bores."""
    import twin

    from ..arm import FixtureArms
    from ..pipeline import run
    from ..setpoints.solve import solve_setpoints

    base = twin.load_scenario(ROOT / "scenarios" / "paper-15t.toml")
    big = base.updated({"arm": {"bore_m": 0.25}})
    out = {}
    outcome = run(base)
    out["optimizer"] = {"peak_bar": outcome.statics.pressure_Pa.max() / BAR,
                        **_check(base, outcome.statics.pressure_Pa, outcome.arms)}
    for key, scenario, tol in (("bore160_tol25", base, 0.025), ("bore250_tol25", big, 0.025),
                               ("bore250_tol2", big, 0.002)):
        r = solve_setpoints(scenario, position_tolerance_m=tol)
        entry = _summary(r)
        arms = FixtureArms.from_scenario(scenario)
        entry["check"] = _check(scenario, r.pressures_Pa, arms, tol)
        if not r.feasible and r.binding_constraint == "supply":
            again = solve_setpoints(scenario, position_tolerance_m=tol,
                                    supply_pressure_Pa=1.01 * r.min_supply_pressure_Pa)
            entry["at_least_supply"] = {"feasible": again.feasible,
                                        **_check(scenario, again.pressures_Pa, arms, tol)}
        out[key] = entry
    return out


def compliance(step: float | None) -> dict:
    """hold-2t with a 1 mm tolerance: the arms' compliance binds."""
    import twin

    from ..setpoints.solve import solve_setpoints

    scenario = twin.load_scenario(ROOT / "scenarios" / "hold-2t.toml")
    over = {} if step is None else {"roll_step_deg": step}
    r = solve_setpoints(scenario, position_tolerance_m=0.001, **over)
    c = r.compliance
    return {"message": r.message, "least_mm": 1e3 * c.least_displacement_m, "case": c.case,
            "factor": c.wrist_factor,
            "stiffness": None if c.wrist_stiffness_Nm_per_rad is None
            else float(c.wrist_stiffness_Nm_per_rad[0, 0])}


def probability_curve(samples: int, seed: int, step: float | None) -> list[dict]:
    """The holding probability of hold-2t's setpoints designed at each friction safety."""
    import twin

    from ..arm import FixtureArms
    from ..setpoints.montecarlo import monte_carlo
    from ..setpoints.solve import solve_setpoints

    scenario = twin.load_scenario(ROOT / "scenarios" / "hold-2t.toml")
    arms = FixtureArms.from_scenario(scenario)
    over = {} if step is None else {"roll_step_deg": step}
    points = []
    for s in SAFETIES:
        r = solve_setpoints(scenario, arms=arms, friction_safety=s, **over)
        m = monte_carlo(scenario, r.pressures_Pa, samples, seed=seed)
        points.append({"safety": s, "peak_bar": float(r.pressures_Pa.max() / BAR),
                       "feasible": r.feasible, "share": m.held_share,
                       "lower": m.held_share_lower_95})
    return points


def draw_probability(points: list[dict], samples: int, path: Path) -> Path:
    from matplotlib.figure import Figure

    fig = Figure(figsize=(7.5, 4.2), layout="constrained")
    ax = fig.subplots()
    s = np.array([p["safety"] for p in points])
    share = np.array([p["share"] for p in points])
    lower = np.array([p["lower"] for p in points])
    ax.plot(s, 100 * share, "o-", color="C0", label="held share")
    ax.plot(s, 100 * lower, "v--", color="C0", alpha=0.6,
            label="95 % lower bound (Clopper-Pearson)")
    ax.axhline(99, color="0.5", lw=0.8, ls=":")
    ax.set_xlabel("friction safety s of the design (cone use <= 1/s at mu = 0.4)")
    ax.set_ylabel("held in the Monte Carlo [%]")
    twin_ax = ax.twinx()
    twin_ax.plot(s, [p["peak_bar"] for p in points], "s-", color="C3", lw=1.0,
                 label="peak pressure")
    twin_ax.set_ylabel("peak set pressure [bar]", color="C3")
    ax.set_title(f"hold-2t, {samples} samples: mu 0.32-0.48, mass +-5 %, centre of mass "
                 "+-10 mm,\nregulator +-0.05 bar, clamp angles +-0.2 deg", fontsize=9)
    lines = ax.get_legend_handles_labels()
    more = twin_ax.get_legend_handles_labels()
    ax.legend(lines[0] + more[0], lines[1] + more[1], loc="lower right", fontsize=8)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=110)
    return path


def fmu_cosim(out_dir: Path) -> dict:
    """hold-2t's optimizer FMU under objective_kind 3, co-simulated with the plant's roll."""
    from ..fmu import build_optimizer_fmu
    from ..fmu.cosim import run_cosim

    path = build_optimizer_fmu(ROOT / "scenarios" / "hold-2t.toml", out_dir / "hold-2t.fmu")
    r = run_cosim(path, ROOT / "fmu" / "plant.fmu", 10.0, 0.01,
                  optimizer_values={"objective_kind": 3})
    c = r.columns
    return {"steps": r.steps, "feasible": int((c["feasible"] == 1).sum()),
            "rows": len(r.time_s), "turn_deg": float(np.degrees(np.ptp(c["roll_angle"]))),
            "peak_bar": float(c["max_pressure"].max() / BAR),
            "min_margin_N": float(c["min_cone_margin"].min()),
            "ms_per_step": 1e3 * r.wall_time_s / max(r.steps, 1)}


def speeds(repeats: int = 10, samples: int = 2000) -> dict:
    """The benchmark's measurements (benchmarks/setpoint_speed.py prints the same), each
    against its baseline in the same run."""
    import twin

    from ..arm import FixtureArms
    from ..arm.compliance import actuator_torque_Nm
    from ..forward import forward_fixture, forward_options, hold, solve_forward
    from ..setpoints import native
    from ..setpoints.montecarlo import ChunkJob, _full, draw_samples, evaluate_chunk
    from ..setpoints.montecarlo import _arms as mc_arms
    from ..setpoints.options import hold_spec
    from ..setpoints.solve import solve_setpoints
    from ..timings import times_ms

    def times(fn, count):  # the median [s]
        return float(np.median(times_ms(fn, count))) / 1e3

    def forward(scenario, arms, pressures, wrench=None, gravity=None):
        options = forward_options(scenario)
        fx = forward_fixture(scenario, arms, actuator_torque_Nm(arms.arrays, pressures), wrench,
                             gravity, options)
        return lambda: solve_forward(fx, options)

    static = twin.load_scenario(ROOT / "scenarios" / "experiment-2t.toml")
    arms = FixtureArms.from_scenario(static)
    answer = solve_setpoints(static, arms=arms)
    out = {"native": native.available(),
           "static_s": times(lambda: solve_setpoints(static, arms=arms), repeats),
           "forward_s": times(forward(static, arms, answer.pressures_Pa), repeats),
           "static_rounds": answer.rounds}
    rolled = twin.load_scenario(ROOT / "scenarios" / "hold-2t.toml")
    arms2 = FixtureArms.from_scenario(rolled)
    answer = solve_setpoints(rolled, arms=arms2)
    cases = answer.extra["setup"].cases
    out["roll_s"] = times(lambda: solve_setpoints(rolled, arms=arms2), max(repeats // 3, 1))
    per_case = [forward(rolled, arms2, answer.pressures_Pa, cases.wrench_N[k],
                        cases.gravity_mps2[k]) for k in range(cases.count)]
    t0 = time.perf_counter()
    for fn in per_case:
        fn()
    out.update(per_case_s=time.perf_counter() - t0, cases=cases.count,
               angles=len(cases.roll_angles_deg), roll_rounds=answer.rounds)
    spec = hold_spec(rolled, arms2)
    table = draw_samples(rolled, spec, samples, seed=0)
    job = ChunkJob(rolled, answer.pressures_Pa, table, spec.position_tolerance_m, 0.02)
    t0 = time.perf_counter()
    result = evaluate_chunk(job)
    out.update(mc_s=time.perf_counter() - t0, mc_samples=samples,
               mc_fast=int((result["path"] == "stick").sum()))
    few = min(20, samples)
    marms = mc_arms(rolled)
    t0 = time.perf_counter()
    for k in range(few):
        _full(rolled, marms, answer.pressures_Pa, table.iloc[k], spec.position_tolerance_m)
    out["per_sample_s"] = (time.perf_counter() - t0) / few
    assert hold(rolled, answer.pressures_Pa, arms=arms2).held
    return out


def measure(samples: int = 2000, seed: int = 0, curve_samples: int = 1000,
            step: float | None = None, rolls: bool = True) -> dict:
    """Every number of the page."""
    from ..setpoints.confidence import scenario_sample_size

    exact, explicit = scenario_sample_size(0.01, 1e-6, 8)
    return {
        "samples": samples, "seed": seed, "curve_samples": curve_samples,
        "hold_2t": hold_2t(samples, seed, step, rolls), "paper_15t": paper_15t(),
        "compliance": compliance(step),
        "curve": probability_curve(curve_samples, seed, step),
        "fmu": fmu_cosim(Path(tempfile.mkdtemp(prefix="twin-setpoints-"))),
        "speed": speeds(3 if step is not None else 10, 200 if step is not None else samples),
        "scenario_n": {"exact": exact, "explicit": explicit, "epsilon": 0.01, "beta": 1e-6,
                       "d": 8},
    }


def saved_speeds(numbers: dict) -> dict:
    """The page's speeds from the latest ``python benchmarks/setpoint_speed.py --save`` run on
    this machine (benchmarks/figures.json), so that the page quotes the benchmark and not the
    load of the run that wrote it; the rounds and counts stay the page's own. Unchanged when
    no run was saved."""
    from ..timings import Timings

    runs = Timings().runs("setpoint_speed")
    if not runs:
        return numbers
    run, f = runs[-1], runs[-1]["figures"]
    speed = dict(numbers["speed"])
    speed.update(static_s=f["static setpoint solve [ms]"] / 1e3,
                 forward_s=f["forward solve [ms]"] / 1e3,
                 roll_s=f["roll setpoint solve [ms]"] / 1e3,
                 per_case_s=f["forward per case [ms]"] / 1e3,
                 mc_s=speed["mc_samples"] / f["monte carlo [samples/s]"],
                 per_sample_s=1.0 / f["hold per sample [samples/s]"],
                 source=f"the latest `python benchmarks/setpoint_speed.py --save` on "
                        f"{run['machine']} ({run['date']}, 1-minute load average "
                        f"{run['load_average']:g})")
    return {**numbers, "speed": speed}


def render(numbers: dict) -> str:
    from ..templating import render as render_template

    return render_template(TEMPLATE, **numbers)


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--samples", type=int, default=2000)
    parser.add_argument("--curve-samples", type=int, default=1000)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--quick", action="store_true")
    parser.add_argument("--out", default=str(ROOT / "docs" / "setpoints.md"))
    parser.add_argument("--figures", default=str(ROOT / "docs" / "figures"))
    parser.add_argument("--numbers", default=None, metavar="NUMBERS.json",
                        help="also keep every number measured in this JSON")
    parser.add_argument("--reuse", default=None, metavar="NUMBERS.json",
                        help="take the numbers of an earlier run and measure the speeds again")
    args = parser.parse_args(argv)
    import json

    if args.reuse:
        numbers = json.loads(Path(args.reuse).read_text())
        numbers["speed"] = speeds(10, numbers["samples"])
    elif args.quick:
        numbers = measure(40, args.seed, 20, step=45.0, rolls=False)
    else:
        numbers = measure(args.samples, args.seed, args.curve_samples)
    if args.numbers:
        from ..io import write_json

        write_json(args.numbers, numbers)
    numbers = saved_speeds(numbers)
    figure = draw_probability(numbers["curve"], numbers["curve_samples"],
                              Path(args.figures) / "setpoints_probability.png")
    from ..io import atomic_write_text

    atomic_write_text(args.out, render(numbers))
    print(f"{args.out}, {figure}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

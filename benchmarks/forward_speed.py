"""Speed of the forward statics: one solve for 8 clamps at the optimizer's pressures.

    python benchmarks/forward_speed.py [--repeats 50] [--quick]

For both shipped scenarios (8 clamps) at the pressures of their optimum (most pads slip): the
forward solve (touch state + Newton with the Coulomb return map and the swings' end stops,
:func:`twin.forward.solve_forward`); the 2 t part at 4 bar on every clamp (every pad sticks);
the admissible interval [lambda_min, lambda_max] (two cone programs,
:func:`twin.forward.limits.admissible_interval`) and the whole check with its verdict
(:func:`twin.hold`); and in the same run the optimizer (``twin.solve`` from its default start)
as a baseline, so the ratio compares like with like on a noisy, shared machine. Aim: a forward
solve under 5 ms. ``--quick`` (CI): 5 repeats, seconds.
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np
from tqdm import tqdm

import twin
from twin import timings
from twin.arm.compliance import actuator_torque_Nm
from twin.forward import forward_fixture, forward_options, hold, limits, solve_forward
from twin.pipeline import run

SCENARIOS = Path(__file__).resolve().parents[1] / "scenarios"
AIM_MS = 5.0




def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=50)
    parser.add_argument("--quick", action="store_true", help="5 repeats (CI)")
    timings.add_save_argument(parser)
    args = parser.parse_args()
    repeats = 5 if args.quick else args.repeats
    rows = []
    for name in tqdm(("experiment-2t", "paper-15t"), desc="scenarios"):
        scenario = twin.load_scenario(SCENARIOS / f"{name}.toml")
        outcome = run(scenario)
        arms, statics = outcome.arms, outcome.statics
        clamping = np.array([c == "clamping" for c in statics.chamber])
        torque = actuator_torque_Nm(arms.arrays, statics.pressure_Pa, clamping)
        options = forward_options(scenario)
        fx = forward_fixture(scenario, arms, torque, options=options)
        common = actuator_torque_Nm(arms.arrays, np.full(arms.count, 4e5))
        light = forward_fixture(scenario, arms, common, options=options)
        touched, _, out = solve_forward(fx, options)
        _, _, out_light = solve_forward(light, options)
        slipping = int(out.slipping.sum())
        forward = timings.times_ms(lambda fx=fx, o=options: solve_forward(fx, o), repeats)
        stick = timings.times_ms(lambda fx=light, o=options: solve_forward(fx, o), repeats)
        g = touched.gravity_mps2[0]
        interval = timings.times_ms(lambda fx=touched, f=out.state.f, a=arms, g=g:
                          limits.admissible_interval(fx, a, g, fx.torque_Nm, f),
                          max(repeats // 5, 2))
        pressures, chambers = statics.pressure_Pa, statics.chamber
        check = hold(scenario, pressures, chambers=chambers, arms=arms)
        whole = timings.times_ms(lambda s=scenario, p=pressures, c=chambers, a=arms:
                       hold(s, p, chambers=c, arms=a), max(repeats // 5, 2))
        problem = scenario.problem()
        optimizer = timings.times_ms(lambda p=problem: twin.solve(p), repeats)
        rows.append((name, out.converged, slipping, forward, out_light, stick, optimizer,
                     interval, check, whole))
    print(f"forward solve, 8 clamps, {repeats} repeats (min / median ms); aim < {AIM_MS} ms")
    for name, converged, slipping, forward, light, stick, optimizer, interval, check, whole \
            in rows:
        print(f"{name}: at the optimizer's pressures ({'equilibrium' if converged else 'none'}, "
              f"{slipping} of 8 pads slip): {forward.min():.2f} / {np.median(forward):.2f} ms "
              f"({'meets' if np.median(forward) < AIM_MS else 'misses'} the aim)")
        print(f"  admissible interval {check.interval_text} (two cone programs): "
              f"{interval.min():.2f} / {np.median(interval):.2f} ms; the whole check "
              f"(twin.hold, verdict {check.verdict}): {whole.min():.1f} / "
              f"{np.median(whole):.1f} ms")
        print(f"  4 bar on every clamp ({'held' if light.converged else 'not held'}, "
              f"{int(light.slipping.sum())} pads slip): {stick.min():.2f} / "
              f"{np.median(stick):.2f} ms")
        print(f"  optimizer (twin.solve, same run): {optimizer.min():.2f} / "
              f"{np.median(optimizer):.2f} ms; forward / optimizer = "
              f"{np.median(forward) / np.median(optimizer):.2f}")
    figures = {}
    for name, _, _, forward, _, stick, optimizer, interval, _, whole in rows:
        figures[f"{name} forward [ms]"] = float(np.median(forward))
        figures[f"{name} forward 4 bar [ms]"] = float(np.median(stick))
        figures[f"{name} optimizer [ms]"] = float(np.median(optimizer))
        figures[f"{name} admissible interval [ms]"] = float(np.median(interval))
        figures[f"{name} hold [ms]"] = float(np.median(whole))
    timings.save(args, "forward_speed", figures)


if __name__ == "__main__":
    main()

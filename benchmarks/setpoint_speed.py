"""Speed of the hold setpoints: the static solve, the roll's solve, the Monte Carlo.

    python benchmarks/setpoint_speed.py [--repeats 10] [--samples 2000] [--quick]

Each against a baseline in the same run (a shared machine's timings are noisy; the ratios are
what carries over), by :func:`twin.docs.setpoints.speeds` (docs/setpoints.md shows the
same measurements):

- **static** setpoint solve, 8 clamps, one case (experiment-2t; aim <= 10 ms), against one
  forward solve of the forward twin at the answer (``twin.forward.solve_forward``);
- **roll** setpoint solve, 8 clamps, the roll's 72 angles (hold-2t: 145 cases with the
  Newton-Euler vertices; aim <= 100 ms), against the forward twin solved once per case at the
  answer (what checking the answer case by case costs);
- **Monte Carlo** on one core (aim >= 1,000 forward samples per second), against
  ``twin.hold`` per sample on the same samples.

``--quick`` (CI): 3 repeats, 200 samples.
"""

from __future__ import annotations

import argparse

from twin import timings
from twin.docs.setpoints import speeds

AIMS_MS = {"static": 10.0, "roll": 100.0}
AIM_SAMPLES_PER_S = 1000.0


def _verdict(value: float, aim: float, unit: str, at_most: bool = True) -> str:
    meets = value <= aim if at_most else value >= aim
    return f"{'meets' if meets else 'misses'} the {aim:g} {unit} aim"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=10)
    parser.add_argument("--samples", type=int, default=2000)
    parser.add_argument("--quick", action="store_true", help="3 repeats, 200 samples (CI)")
    timings.add_save_argument(parser)
    args = parser.parse_args()
    repeats, samples = (3, 200) if args.quick else (args.repeats, args.samples)
    s = speeds(repeats, samples)
    core = "compiled core" if s["native"] else "numpy (no compiled sticking solve in this build)"
    print(f"sticking solve: {core}")
    ms = 1e3 * s["static_s"]
    print(f"static setpoint solve, 8 clamps, 1 case: {ms:.1f} ms "
          f"({_verdict(ms, AIMS_MS['static'], 'ms')}); one forward solve "
          f"{1e3 * s['forward_s']:.2f} ms: the solve costs {s['static_s'] / s['forward_s']:.1f} "
          f"forward solves ({s['static_rounds']} re-linearisations)")
    ms = 1e3 * s["roll_s"]
    print(f"roll setpoint solve, 8 clamps, {s['angles']} angles ({s['cases']} cases): "
          f"{ms:.0f} ms ({_verdict(ms, AIMS_MS['roll'], 'ms')}); the forward twin once per case "
          f"at the answer {1e3 * s['per_case_s']:.0f} ms: {s['per_case_s'] / s['roll_s']:.1f} x "
          f"the solve ({s['roll_rounds']} re-linearisations)")
    rate = s["mc_samples"] / s["mc_s"]
    print(f"Monte Carlo, one core: {s['mc_samples']} samples in {s['mc_s']:.2f} s = {rate:.0f} "
          f"samples/s ({_verdict(rate, AIM_SAMPLES_PER_S, 'samples/s', at_most=False)}; "
          f"{s['mc_fast']} on the batched stick path); twin.hold per sample "
          f"{1e3 * s['per_sample_s']:.1f} ms = {1 / s['per_sample_s']:.0f} samples/s: "
          f"{rate * s['per_sample_s']:.1f} x faster")
    timings.save(args, "setpoint_speed", {
        "static setpoint solve [ms]": 1e3 * s["static_s"],
        "forward solve [ms]": 1e3 * s["forward_s"],
        "roll setpoint solve [ms]": 1e3 * s["roll_s"],
        "forward per case [ms]": 1e3 * s["per_case_s"],
        "roll cases": s["cases"],
        "monte carlo [samples/s]": rate,
        "hold per sample [samples/s]": 1 / s["per_sample_s"]})


if __name__ == "__main__":
    main()

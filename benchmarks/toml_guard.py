"""Cost of the TOML guard (twin.io.check_toml_text) against the parser it protects.

    python benchmarks/toml_guard.py [--clamps 5000] [--quick]

Measured in one run, so the ratios compare like with like on this (noisy, shared) machine:

- a scenario of N named clamps: the guard's time and ``tomllib.loads``'s, and their ratio (the
  guard runs before every parse; it should cost a small share of it);
- the attack the guard exists for, a dotted key of K parts (K = 100,000 in issue 22: 13 GB in
  2 min): the guard's time to refuse it, and tomllib's on a hundredth of it (K / 100 parts;
  quadratic in K), times 10^4 as the estimate of what parsing the whole would have cost.

``--quick`` (500 clamps, K = 20,000) runs in a second, for CI.
"""

from __future__ import annotations

import argparse
import tomllib

from twin import timings
from twin.errors import ScenarioError
from twin.io import check_toml_text


def _best(fn, repeats: int = 5) -> float:
    """The fastest of ``repeats`` calls of fn() [s] (no warm-up call)."""
    return float(timings.times_ms(fn, repeats, warm_up=False).min()) / 1e3


def _scenario(clamps: int) -> str:
    lines = ['name = "guard"', "[part]", "radius_m = 100.0", "[fixture]", "mu = 0.4"]
    for i in range(clamps):
        lines += ["[[fixture.clamps]]", f"angle_deg = {i * 359.0 / clamps!r}",
                  f'name = "clamp {i}"  # a comment [with brackets] and a.b.c']
    return "\n".join(lines) + "\n"


def _refused(text: str) -> None:
    try:
        check_toml_text(text, "attack")
    except ScenarioError:
        return
    raise AssertionError("the guard let the attack through")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--clamps", type=int, default=5000, help="clamps of the scenario")
    parser.add_argument("--parts", type=int, default=100_000, help="parts of the dotted key")
    parser.add_argument("--quick", action="store_true", help="500 clamps, 20,000 parts (CI)")
    args = parser.parse_args()
    if args.quick:
        args.clamps, args.parts = 500, 20_000

    text = _scenario(args.clamps)
    guard = _best(lambda: check_toml_text(text, "scenario"))
    parse = _best(lambda: tomllib.loads(text))
    print(f"scenario of {args.clamps} clamps ({len(text) / 1e3:.0f} kB): guard "
          f"{1e3 * guard:.2f} ms, tomllib {1e3 * parse:.2f} ms: the guard costs "
          f"{guard / parse:.1%} of the parse")

    attack = ".".join(["a"] * args.parts) + " = 1\n"
    small = ".".join(["a"] * (args.parts // 100)) + " = 1\n"
    refuse = _best(lambda: _refused(attack))
    part = _best(lambda: tomllib.loads(small))
    print(f"dotted key of {args.parts} parts ({len(attack) / 1e3:.0f} kB): refused in "
          f"{1e3 * refuse:.2f} ms; tomllib takes {1e3 * part:.1f} ms for {args.parts // 100} "
          f"parts, so about {part * 1e4:.0f} s for all of them (quadratic)")


if __name__ == "__main__":
    main()

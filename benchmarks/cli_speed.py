"""Wall time of the command line, imports included: what a user waits for.

    python benchmarks/cli_speed.py [--repeats 5] [--clamps 2048] [--quick]

Each command runs in a fresh process (best of ``--repeats``), beside two baselines measured in
the same run: the bare interpreter (``python -c pass``) and ``python -c "import numpy"``, the
floor of any numerical command. Measured:

- ``twin --help`` (aim: under 0.2 s);
- ``twin solve scenarios/paper-15t.toml`` (aim: under 0.5 s);
- ``twin solve`` with ``--json`` on a generated scenario of ``--clamps`` clamps (rings of 16,
  0.1 m apart: every pad at least 5 cm from the next), and the JSON's size.

``--quick`` (one repeat, 256 clamps) runs in seconds, for CI.
"""

from __future__ import annotations

import argparse
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from twin import timings

ROOT = Path(__file__).resolve().parents[1]
TWIN = [sys.executable, "-m", "twin.cli"]


def wall(command: list[str], repeats: int) -> float:
    """Best wall time of ``command`` over ``repeats`` fresh processes [s]."""
    best = float("inf")
    for _ in range(repeats):
        start = time.perf_counter()
        subprocess.run(command, check=True, stdout=subprocess.DEVNULL, cwd=ROOT)
        best = min(best, time.perf_counter() - start)
    return best


def ring_scenario(path: Path, clamps: int) -> Path:
    """A scenario of ``clamps`` clamps on rings of 16, 0.1 m apart, carrying the paper's load."""
    rings = clamps // 16
    lines = ['name = "rings"', 'force_unit = "kN"', "[part]", "radius_m = 0.7",
             "[fixture]", "mu = 0.4"]
    for r in range(rings):
        for k in range(16):
            angle = 22.5 * k + (11.25 if r % 2 else 0.0)
            lines += ["[[fixture.clamps]]", f"angle_deg = {angle}",
                      f"axial_m = {0.1 * r - 0.05 * rings:.3f}"]
    lines += ["[load]", "wrench = [10e3, 50e3, -147e3, 2e3, -8e3, 5e3]"]
    path.write_text("\n".join(lines) + "\n", encoding="utf-8")
    return path


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=5)
    parser.add_argument("--clamps", type=int, default=2048)
    parser.add_argument("--quick", action="store_true", help="one repeat, 256 clamps (for CI)")
    timings.add_save_argument(parser)
    args = parser.parse_args()
    if args.quick:
        args.repeats, args.clamps = 1, 256
    python = wall([sys.executable, "-c", "pass"], args.repeats)
    numpy = wall([sys.executable, "-c", "import numpy"], args.repeats)
    rows = [("python -c pass (baseline)", python), ("python -c 'import numpy' (baseline)", numpy)]
    rows.append(("twin --help", wall([*TWIN, "--help"], args.repeats)))
    rows.append(("twin solve scenarios/paper-15t.toml",
                 wall([*TWIN, "solve", "scenarios/paper-15t.toml"], args.repeats)))
    with tempfile.TemporaryDirectory() as tmp:
        scenario = ring_scenario(Path(tmp) / "rings.toml", args.clamps)
        out = Path(tmp) / "rings.json"
        rows.append((f"twin solve {args.clamps} clamps --json",
                     wall([*TWIN, "solve", str(scenario), "--json", str(out)],
                          max(1, args.repeats // 2))))
        size = out.stat().st_size
    print(f"{'command':48s} {'wall [s]':>9s} {'x numpy import':>15s}")
    for label, seconds in rows:
        print(f"{label:48s} {seconds:9.3f} {seconds / numpy:15.1f}")
    print(f"JSON of {args.clamps} clamps: {size / 2**20:.2f} MiB")
    keys = ("python -c pass [s]", "import numpy [s]", "twin --help [s]", "twin solve paper [s]",
            f"twin solve {args.clamps} clamps json [s]")
    timings.save(args, "cli_speed", {k: seconds for k, (_, seconds) in zip(keys, rows)})


if __name__ == "__main__":
    main()

"""Every binary of the shipped optimizer FMUs, run on its own platform from this machine.

    python benchmarks/fmu_platforms.py [--quick]

The paper example's cross-check input (101 communication points, the build-time check's
signal) through each binary of ``fmu/paper-15t.fmu`` (FMI 2.0) and ``fmu/paper-15t-fmi3.fmu``
(FMI 3.0), loaded and stepped by the plain C master of :mod:`twin.fmu.platforms`: wine for
Windows, qemu-user for aarch64-linux, Debian 11's glibc 2.31 loader and this machine for
linux64. Prints one Markdown row per binary and host: the largest deviation of the forces
and pressures from the Python API (relative to the largest value), and the master's wall
time against the native run's in the same run (emulator start-up included). Mac binaries
have no host here. ``--quick`` (CI): FMI 2.0 only.
"""

from __future__ import annotations

import argparse
import tempfile
from pathlib import Path

import twin
from twin.errors import FmuError
from twin.fmu.crosscheck import _optimizer_reference, optimizer_signal, platform_folders
from twin.fmu.models import OPTIMIZER_EXPERIMENT, _times
from twin.fmu.platforms import build_masters, deviation, hosts, native_host, run_binary
from twin.fmu.variables import optimizer_variables

ROOT = Path(__file__).resolve().parents[1]
FMUS = {2: ROOT / "fmu" / "paper-15t.fmu", 3: ROOT / "fmu" / "paper-15t-fmi3.fmu"}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="FMI 2.0 only (CI)")
    args = parser.parse_args()
    scenario = twin.load_scenario(ROOT / "scenarios" / "paper-15t.toml")
    variables = optimizer_variables(scenario)
    times = _times(OPTIMIZER_EXPERIMENT)
    inputs = optimizer_signal(scenario, variables, times)
    reference = _optimizer_reference(scenario, variables, inputs, scenario.count)
    outputs = [n for n in reference if n != "feasible"] + ["feasible", "status"]
    print("| binary | host | result | forces, pressures vs the API | wall, vs native |")
    print("|---|---|---|---|---|")
    with tempfile.TemporaryDirectory(prefix="twin_platforms_") as tmp:
        tmp = Path(tmp)
        try:
            masters = build_masters(tmp)
        except FmuError as exc:
            print(f"| all | - | not run: {exc} | | |")
            return
        for fmi in (2,) if args.quick else (2, 3):
            fmu = FMUS[fmi]
            if not fmu.is_file():
                print(f"| {fmu.name} | - | not built (sh fmu/build.sh) | | |")
                continue
            native_wall = None
            native_first = ("linux64", "x86_64-linux")
            for folder in sorted(platform_folders(fmu), key=lambda f: f not in native_first):
                candidates = [hosts().get(folder)]
                if folder in ("linux64", "x86_64-linux"):
                    candidates = [native_host(), *candidates]
                for host in candidates:
                    label = f"`{fmu.name}` `{folder}`"
                    if host is None:
                        print(f"| {label} | none here | not run (no macOS host; exports "
                              "checked) | | |")
                        continue
                    if host.missing:
                        print(f"| {label} | {host.name} | not run: {host.missing} | | |")
                        continue
                    where = tmp / f"{fmi}-{folder}-{host.master}-{len(host.prefix)}"
                    where.mkdir()
                    try:
                        run = run_binary(fmu, folder, host, masters, where, inputs, outputs,
                                         times)
                    except FmuError as exc:
                        print(f"| {label} | {host.name} | FAILED: {exc} | | |")
                        continue
                    if host.name == "native":
                        native_wall = run.wall_s
                    ratio = (f", {run.wall_s / native_wall:.0f} x" if native_wall else "")
                    ok = run.status.max() <= 1
                    print(f"| {label} | {host.name} | {'runs' if ok else 'ERROR status'} | "
                          f"{deviation(run, reference, '_force'):.1e}, "
                          f"{deviation(run, reference, 'pressure'):.1e} | "
                          f"{run.wall_s:.2f} s{ratio} |")


if __name__ == "__main__":
    main()

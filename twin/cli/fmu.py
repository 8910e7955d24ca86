"""``twin fmu build|plant|ssp|cross-check|validate|info``: build the FMUs and the system
package, check them, list their variables."""

from __future__ import annotations

import argparse
import sys
import zipfile
from pathlib import Path

from . import EXIT_BAD_INPUT, EXIT_OK, number_option

OUT = Path("out") / "fmu"
"""Where the builds go unless told ``-o`` (the shipped ``fmu/*.fmu`` are rebuilt by
``fmu/build.sh`` or an explicit ``-o fmu/...``)."""

PLATFORMS_HELP = ("binaries to build: native (this machine's, default), all (linux64, win64, "
                  "aarch64-linux, darwin64, aarch64-darwin), or a comma list of those; other "
                  "than this machine's they need the ziglang wheel")


def add_parser(subparsers) -> None:
    p = subparsers.add_parser("fmu", help="build and check the optimizer and plant FMUs",
                              description="Build and check the native FMI 2.0 / 3.0 FMUs "
                              "(no Python on the importing host) and their system package.")
    verbs = p.add_subparsers(dest="fmu_command", required=True, metavar="VERB")

    b = verbs.add_parser("build", help="the optimizer of a scenario as a co-simulation FMU")
    b.add_argument("scenario", help="scenario TOML file (bundled into the FMU)")
    b.add_argument("-o", "--output", metavar="OUT.fmu",
                   help=f"target (default {OUT}/<scenario name>.fmu, -fmi3 for --fmi 3); its "
                        "file name gives the model identifier")
    _common(b)
    b.set_defaults(run=run)

    pl = verbs.add_parser("plant", help="the plant model (vehicle, road, rolling ring) as an FMU")
    pl.add_argument("-o", "--output", metavar="OUT.fmu", default=None,
                    help=f"target (default {OUT}/plant.fmu, {OUT}/plant-fmi3.fmu for --fmi 3)")
    _common(pl)
    pl.set_defaults(run=run)

    s = verbs.add_parser("ssp", help="the optimizer and plant FMUs wired as `twin cosim` wires "
                         "them, as an SSP 1.0 system package")
    s.add_argument("scenario", help="scenario TOML file (its parameters become the SSP's "
                   "parameter set)")
    s.add_argument("-o", "--output", metavar="OUT.ssp",
                   help=f"target (default {OUT}/<scenario name>.ssp)")
    s.add_argument("--fmi", type=int, choices=(2, 3), default=2,
                   help="FMI version of the two FMUs inside: 2 or 3 (default 2)")
    s.add_argument("--platforms", default="native", metavar="LIST", help=PLATFORMS_HELP)
    s.add_argument("--stop-time", type=number_option, default=10.0, metavar="S",
                   help="the system's default experiment: end time [s] (default 10)")
    s.add_argument("--step", type=number_option, default=0.01, metavar="S",
                   help="communication step [s] of the default experiment (default 0.01)")
    s.add_argument("--quiet", action="store_true",
                   help="no progress lines (default: one per build stage on stderr)")
    s.set_defaults(run=run)

    c = verbs.add_parser("cross-check", help="lay native FMUs out as the FMI Cross-Check "
                         "repository expects and validate it (exit 2 on any problem)")
    c.add_argument("fmus", nargs="+", metavar="FMU", help="native twin FMUs (FMI 2.0 or 3.0)")
    c.add_argument("-o", "--output", required=True, metavar="DIR",
                   help="root of the layout (required): "
                        "DIR/fmus/<fmi>/cs/<platform>/twin/<version>/<Model>/, one per platform "
                        "of each FMU; then fmpy.cross_check.validate_vendor_repo DIR")
    c.set_defaults(run=run)

    v = verbs.add_parser("validate", help="fmpy's validation of FMUs (exit 2 on any problem, "
                         "a missing file or one that is not an FMU)")
    v.add_argument("fmus", nargs="+", metavar="FMU", help="FMU files to validate")
    v.set_defaults(run=run)

    i = verbs.add_parser("info",
                         help="the variables of an FMU: causality, unit, start, description, "
                              "and its platforms (exit 2 if it is not an FMU)")
    i.add_argument("fmu", metavar="FMU", help="the FMU file")
    i.set_defaults(run=run)


def _common(parser) -> None:
    parser.add_argument("--fmi", type=int, choices=(2, 3), default=2,
                        help="FMI version: 2 or 3 (default 2)")
    parser.add_argument("--platforms", default="native", metavar="LIST", help=PLATFORMS_HELP)
    parser.add_argument("--quiet", action="store_true",
                        help="no progress lines (default: one per build stage on stderr)")


def _progress(args):
    if getattr(args, "quiet", False):
        return None
    return lambda text: print(f"twin fmu: {text}", file=sys.stderr, flush=True)


def run(args: argparse.Namespace) -> int:
    from ..fmu import build_optimizer_fmu, build_plant_fmu

    suffix = "-fmi3" if getattr(args, "fmi", 2) == 3 else ""
    if args.fmu_command == "build":
        from .. import load_scenario

        scenario = load_scenario(args.scenario)
        output = args.output or OUT / f"{scenario.name}{suffix}.fmu"
        path = build_optimizer_fmu(args.scenario, output, fmi=args.fmi,
                                   platforms=args.platforms, progress=_progress(args))
        print(f"{path}: FMI {args.fmi}.0 co-simulation FMU of '{scenario.name}' "
              f"({scenario.count} clamps), {_size(path)}, {_platform_text(path)}, "
              "cross-checked against the Python API, fmpy validation: 0 problems")
        return EXIT_OK
    if args.fmu_command == "plant":
        path = build_plant_fmu(args.output or OUT / f"plant{suffix}.fmu", fmi=args.fmi,
                               platforms=args.platforms, progress=_progress(args))
        print(f"{path}: FMI {args.fmi}.0 co-simulation FMU of the plant model, "
              f"{_size(path)}, {_platform_text(path)}, cross-checked against the Python API, "
              "fmpy validation: 0 problems")
        return EXIT_OK
    if args.fmu_command == "ssp":
        return _ssp(args)
    if args.fmu_command == "cross-check":
        return _cross_check(args.fmus, args.output)
    if args.fmu_command == "validate":
        return _validate(args.fmus)
    return _info(args.fmu)


def not_an_fmu(path: str) -> str | None:
    """Why ``path`` cannot be an FMU (missing, a folder, not a zip, no modelDescription.xml),
    or None."""
    p = Path(path)
    if not p.exists():
        return f"{path}: no such file"
    if not p.is_file():
        return f"{path}: not a file"
    try:
        with zipfile.ZipFile(p) as z:
            if "modelDescription.xml" not in z.namelist():
                return f"{path}: not an FMU (a zip without modelDescription.xml)"
    except (zipfile.BadZipFile, OSError) as exc:
        return f"{path}: not an FMU (not a zip file: {exc})"
    return None


def _validate(fmus: list[str]) -> int:
    from ..fmu import validate

    worst = EXIT_OK
    for fmu in fmus:
        problem = not_an_fmu(fmu)
        if problem:
            print(f"twin: bad input: {problem}", file=sys.stderr)  # a refusal: on stderr
            worst = EXIT_BAD_INPUT
            continue
        problems = validate(fmu)
        print(f"{fmu}: {len(problems)} problem(s)")
        for text in problems:
            print(f"  - {text}")
        worst = worst if not problems else EXIT_BAD_INPUT
    return worst


def _platform_text(path) -> str:
    from ..fmu.crosscheck import platform_folders

    return "binaries " + ", ".join(platform_folders(path))


def _ssp(args) -> int:
    from .. import load_scenario
    from ..fmu.ssp import write_ssp

    scenario = load_scenario(args.scenario)
    output = args.output or OUT / f"{scenario.name}.ssp"
    path = write_ssp(args.scenario, output, fmi=args.fmi, platforms=args.platforms,
                     stop_time=args.stop_time, step=args.step, progress=_progress(args))
    print(f"{path}: SSP 1.0 system package: the optimizer of '{scenario.name}' and the plant, "
          f"FMI {args.fmi}.0, {_size(path)}, validated against the SSP 1.0 schemas")
    return EXIT_OK


def _cross_check(fmus: list[str], root: str) -> int:
    from fmpy.cross_check.validate_vendor_repo import validate_repo, validate_test_fmu

    from ..fmu.crosscheck import export_cross_check

    problems = []
    for fmu in fmus:
        problem = not_an_fmu(fmu)
        if problem:
            print(f"twin: bad input: {problem}", file=sys.stderr)
            return EXIT_BAD_INPUT
        for model_dir in export_cross_check(fmu, root):
            found = validate_test_fmu(str(model_dir))
            print(f"{model_dir}: fmpy validate_test_fmu: {len(found)} problem(s)")
            problems += found
    count, _, found = validate_repo(str(Path(root).resolve()))
    print(f"{root}: fmpy validate_vendor_repo: {count} FMU folder(s) of FMI 1.0/2.0 validated, "
          f"{len(found)} problem(s)")
    problems += found
    for text in problems:
        print(f"  - {text}")
    return EXIT_BAD_INPUT if problems else EXIT_OK


def _size(path) -> str:
    return f"{Path(path).stat().st_size / 1024:.0f} kB"


def _info(fmu: str) -> int:
    from fmpy import read_model_description

    from ..fmu.crosscheck import platform_folders

    problem = not_an_fmu(fmu)
    if problem:
        print(f"twin: bad input: {problem}", file=sys.stderr)
        return EXIT_BAD_INPUT
    try:
        md = read_model_description(fmu)
    except Exception as exc:  # noqa: BLE001 - fmpy raises bare Exceptions for a bad description
        print(f"{fmu}: not a valid FMU: {exc}", file=sys.stderr)
        return EXIT_BAD_INPUT
    print(f"{fmu}: {md.modelName}, FMI {md.fmiVersion}, {len(md.modelVariables)} variables, "
          f"binaries: {', '.join(platform_folders(fmu)) or 'none'}")
    if md.description:
        print(md.description)
    width = max((len(v.name) for v in md.modelVariables), default=4)
    print(f"{'name':{width}}  {'causality':11} {'type':8} {'unit':7} {'start':>12}  description")
    for v in md.modelVariables:
        start = "" if v.start is None else str(v.start)
        print(f"{v.name:{width}}  {v.causality:11} {v.type:8} {v.unit or '':7} {start:>12}  "
              f"{v.description or ''}")
    return EXIT_OK

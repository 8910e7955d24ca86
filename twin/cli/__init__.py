"""The ``twin`` command: verb-first subcommands, each in its own module.

Each module ``twin/cli/<verb>.py`` defines ``add_parser(subparsers)`` and
``run(args) -> int``; only the module of the verb given is imported (and every
heavy package inside its ``run``), so ``twin --help`` and the parsing of a verb
cost no numerical imports. Exit codes: 0 done, 1 a solver did not converge,
2 bad input (the message names the field, the file or the output), 3 the load
cannot be held, 130 interrupted.
"""

from __future__ import annotations

import os
import signal
import sys

EXIT_OK, EXIT_NOT_CONVERGED, EXIT_BAD_INPUT, EXIT_INFEASIBLE = 0, 1, 2, 3
EXIT_INTERRUPTED = 130


def _interrupted_at_start_up(signum, frame):
    """Ctrl-C while the program starts (before main's own handling): one line, exit 130."""
    sys.stderr.write("twin: interrupted\n")
    os._exit(EXIT_INTERRUPTED)


_PROCESSES = sys.modules.get("multiprocessing")  # a study's worker imports this module too
if (sys.argv[:1] == ["-m"] or os.path.basename(sys.argv[0] if sys.argv else "") == "twin") and (
        _PROCESSES is None or _PROCESSES.parent_process() is None):
    signal.signal(signal.SIGINT, _interrupted_at_start_up)  # the program, not a library user


VERBS: dict[str, tuple[str, str]] = {
    "demo": ("demo", "the paper's example end to end (forces, pressures, recording, FMU)"),
    "solve": ("solve", "optimal clamp forces and arm pressures for a scenario"),
    "reproduce": ("reproduce", "the paper's study: every start, every method, tables and figures"),
    "check-forces": ("check_forces", "what share of the load given normal forces can hold"),
    "fmu": ("fmu", "build and check the optimizer and plant FMUs"),
    "cosim": ("cosim", "co-simulate the plant FMU and an optimizer FMU"),
    "study": ("study", "a what-if study: parameter sweep to tables, plots and recordings"),
    "record": ("record", "regenerate the Rerun recordings of the shipped scenarios"),
    "hold": ("hold", "is the part held at the set pressures? (the forward twin)"),
    "roll": ("roll", "roll the part with inertia, valves and force control: does a pad slip?"),
}
"""Verb -> (module in this package, one-line help), in the order ``twin --help`` lists them."""


def build_parser(verb: str | None = None):
    """The ``argparse`` parser; the full sub-parser only for ``verb`` (the others are listed by
    name)."""
    import argparse
    import importlib

    parser = argparse.ArgumentParser(
        prog="twin", description="Digital twin of a ring pneumatic fixture."
    )
    subparsers = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")
    for name, (module, summary) in VERBS.items():
        if name == verb:
            importlib.import_module(f"{__name__}.{module}").add_parser(subparsers)
        else:
            subparsers.add_parser(name, help=summary, add_help=False)
    return parser


def _verb(argv: list[str]) -> str | None:
    """The verb of a command line: its first argument that is a known verb."""
    return next((a for a in argv if not a.startswith("-")), None) if argv else None


def main(argv: list[str] | None = None) -> int:
    """Parse and run; every error of ours becomes a message and an exit code, never a traceback."""
    from ..errors import InfeasibleLoad, OutputError, ScenarioError, TwinError

    argv = sys.argv[1:] if argv is None else argv
    if signal.getsignal(signal.SIGINT) is _interrupted_at_start_up:
        signal.signal(signal.SIGINT, signal.default_int_handler)  # KeyboardInterrupt from here
    try:
        verb = _verb(argv)
        args = build_parser(verb if verb in VERBS else None).parse_args(argv)
        from ..io import plan_outputs

        plan_outputs(args)  # every output validated before anything is written
        return args.run(args)
    except ScenarioError as exc:
        print(f"twin: bad input: {exc}", file=sys.stderr)
        return EXIT_BAD_INPUT
    except InfeasibleLoad as exc:
        print(f"twin: infeasible load: {exc}", file=sys.stderr)
        return EXIT_INFEASIBLE
    except OutputError as exc:
        print(f"twin: cannot write {exc}", file=sys.stderr)
        return EXIT_BAD_INPUT
    except TwinError as exc:
        print(f"twin: {exc}", file=sys.stderr)
        return EXIT_BAD_INPUT
    except KeyboardInterrupt:
        print("twin: interrupted", file=sys.stderr)
        return EXIT_INTERRUPTED
    except BrokenPipeError:
        # the reader went away (twin ... | head): not an error of ours
        sys.stderr.close()
        return EXIT_OK


if __name__ == "__main__":
    sys.exit(main())

"""The ``twin`` command: verb-first subcommands, each in its own module.

Each module ``twin/cli/<verb>.py`` defines ``add_parser(subparsers)`` and
``run(args) -> int``; only the module of the verb given is imported (and every
heavy package inside its ``run``), so ``twin --help`` and the parsing of a verb
cost no numerical imports. Exit codes: 0 done, 1 a solver did not converge,
2 bad input (the message names the field, the file or the output), 3 the load
cannot be held, 130 interrupted.

Shared by every verb (:func:`build_parser`): help that states each option's default
(:class:`DefaultsFormatter`), ``--quiet`` (no progress output: the verbs' bars and the
still-working line of :class:`Heartbeat`), and ``twin --version``.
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

# after the handler: a Ctrl-C from here on is one line and exit 130
import argparse
import importlib
import threading
import time
from typing import Self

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
    "window": ("window", "the pressure window per clamp: what holds, what skin, wall, arm allow"),
    "roll": ("roll", "roll the part with inertia, valves and force control: does a pad slip?"),
    "docs": ("docs", "regenerate the numbers, tables and figures the docs quote, from runs"),
}
"""Verb -> (module in this package, one-line help), in the order ``twin --help`` lists them."""


class DefaultsFormatter(argparse.HelpFormatter):
    """Help that ends each option's line with its default, ``(default: newton)``, unless the
    help already says it; flags (``store_true``) and options without a default say nothing."""

    def _get_help_string(self, action: argparse.Action) -> str:
        text = action.help or ""
        default = action.default
        shown = (
            not any(default is v for v in (None, False, True, argparse.SUPPRESS))
            and default != []
            and not isinstance(action, (argparse._HelpAction, argparse._VersionAction))
            and (action.option_strings or action.nargs in ("?", "*"))
            and "default" not in text.lower()
        )
        if shown:
            text = f"{text} (default: %(default)s)" if text else "default: %(default)s"
        return text


class Parser(argparse.ArgumentParser):
    """An ArgumentParser whose help states the defaults (its sub-parsers inherit the class)."""

    def __init__(self, *args, **kwargs):
        kwargs.setdefault("formatter_class", DefaultsFormatter)
        super().__init__(*args, **kwargs)

    def add_argument(self, *args, **kwargs):
        # an option without help text still says its default (argparse skips empty help)
        default = kwargs.get("default")
        if kwargs.get("help") is None and not any(
            default is v for v in (None, False, True, argparse.SUPPRESS)
        ):
            kwargs["help"] = "default: %(default)s"
        return super().add_argument(*args, **kwargs)


QUIET_HELP = "no progress output (bars and the still-working line on stderr)"


def _version() -> str:
    from importlib.metadata import PackageNotFoundError, version

    try:
        return version("twin")
    except PackageNotFoundError:  # a source tree that is not installed
        return "unknown (not installed)"


def number_option(text: str) -> float:
    """A number option's argparse ``type=``: as strict as ``--pressures-bar``
    (:func:`twin.validation.parse_number`: ``1_0``, ``２``, ``inf`` refused); argparse then exits
    2 with ``argument --rate: '1_0' is not a number ...``. The validation module (pydantic) is
    imported only when such an option is given."""
    from ..errors import ScenarioError
    from ..validation import parse_number

    try:
        return parse_number(text, "")
    except ScenarioError as exc:
        raise argparse.ArgumentTypeError(exc.reason) from None


def _add_quiet(parser: argparse.ArgumentParser) -> None:
    """``--quiet`` on a verb, unless the verb has its own."""
    if not any("--quiet" in a.option_strings for a in parser._actions):
        parser.add_argument("--quiet", action="store_true", help=QUIET_HELP)


def build_parser(verb: str | None = None) -> argparse.ArgumentParser:
    """The parser; the full sub-parser only for ``verb`` (the others are listed by name)."""
    parser = Parser(
        prog="twin", description="Digital twin of a ring pneumatic fixture.",
        epilog="Exit codes: 0 done, 1 a solver did not converge, 2 bad input, 3 the load "
        "cannot be held, 130 interrupted. `twin COMMAND --help` for a command's options.",
    )
    parser.add_argument("--version", action="version", version=f"twin {_version()}")
    parser.add_argument("--quiet", dest="quiet_everywhere", action="store_true",
                        help=QUIET_HELP)
    subparsers = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")
    for name, (module, summary) in VERBS.items():
        if name == verb:
            importlib.import_module(f"{__name__}.{module}").add_parser(subparsers)
            _add_quiet(subparsers.choices[name])
        else:
            subparsers.add_parser(name, help=summary, add_help=False)
    return parser


class Heartbeat:
    """``twin solve: working, 4 s`` on a terminal's stderr while a verb runs longer than
    ``delay_s`` and shows no progress bar of its own; the line is cleared before anything is
    printed to stdout and when the verb ends. Only on a terminal: a pipe or a log gets the
    verb's own output alone."""

    def __init__(self, label: str, stream=None, delay_s: float = 2.0, every_s: float = 1.0):
        self.label, self.delay_s, self.every_s = label, delay_s, every_s
        self.stream = sys.stderr if stream is None else stream
        self._stop = threading.Event()
        self._lock = threading.Lock()
        self._shown = False
        self._thread = threading.Thread(target=self._run, name="twin-heartbeat", daemon=True)
        self._stdout = None

    def _bars_live(self) -> bool:
        tqdm = sys.modules.get("tqdm.std")
        instances = getattr(getattr(tqdm, "tqdm", None), "_instances", ()) if tqdm else ()
        return any(not getattr(b, "disable", False) for b in list(instances))

    def clear(self) -> None:
        with self._lock:
            if self._shown:
                self.stream.write("\r\033[K")
                self.stream.flush()
                self._shown = False

    def _run(self) -> None:
        start = time.monotonic()
        if self._stop.wait(self.delay_s):
            return
        while not self._stop.is_set():
            if self._bars_live():
                self.clear()
            else:
                with self._lock:
                    self.stream.write(f"\r\033[K{self.label}: working, "
                                      f"{time.monotonic() - start:.0f} s")
                    self.stream.flush()
                    self._shown = True
            self._stop.wait(self.every_s)

    def __enter__(self) -> Self:
        self._stdout = sys.stdout
        sys.stdout = _ClearingStream(self._stdout, self)
        self._thread.start()
        return self

    def __exit__(self, *exc) -> None:
        self._stop.set()
        self._thread.join(timeout=1.0)
        self.clear()
        sys.stdout = self._stdout


class _ClearingStream:
    """stdout that clears the heartbeat's line before each write (the answer starts a fresh
    line)."""

    def __init__(self, stream, heartbeat: Heartbeat):
        self._stream, self._heartbeat = stream, heartbeat

    def write(self, text: str) -> int:
        self._heartbeat.clear()
        return self._stream.write(text)

    def __getattr__(self, name):
        return getattr(self._stream, name)


def _quiet(args: argparse.Namespace) -> bool:
    """Apply ``--quiet``: the progress switch and the verbs' own (``--no-progress``)."""
    from ..progress import quiet, set_quiet

    on = getattr(args, "quiet", False) or getattr(args, "quiet_everywhere", False) or quiet()
    if on:
        set_quiet(True)
        for name in ("no_progress", "quiet"):
            if hasattr(args, name):
                setattr(args, name, True)
    return on


def _run_verb(args: argparse.Namespace) -> int:
    before = {k: os.environ.get(k) for k in ("TWIN_QUIET", "TQDM_DISABLE")}
    try:
        quiet = _quiet(args)
        if quiet or not _is_terminal(sys.stderr) or os.environ.get("TWIN_NO_HEARTBEAT"):
            return args.run(args)
        with Heartbeat(f"twin {args.command}"):
            return args.run(args)
    finally:  # main() called from Python (a test) leaves the environment as it was
        for key, value in before.items():
            if value is None:
                os.environ.pop(key, None)
            else:
                os.environ[key] = value


def _is_terminal(stream) -> bool:
    try:
        return stream.isatty()
    except (AttributeError, ValueError):
        return False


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
        return _run_verb(args)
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

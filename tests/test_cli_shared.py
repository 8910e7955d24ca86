"""What every verb shares: `twin --version`, help that states each option's default, --quiet,
and the still-working line on a terminal for waits over about 2 s."""

from __future__ import annotations

import argparse
import io
import os
import re
import subprocess
import sys
import time

import pytest

from twin.cli import VERBS, Heartbeat, build_parser, main
from twin.progress import bar, quiet


def test_version(capsys):
    with pytest.raises(SystemExit) as done:
        main(["--version"])
    assert done.value.code == 0
    assert re.fullmatch(r"twin \d+\.\d+\.\d+\S*\n", capsys.readouterr().out)


def _sub(verb: str) -> argparse.ArgumentParser:
    parser = build_parser(verb)
    action = next(a for a in parser._actions if isinstance(a, argparse._SubParsersAction))
    return action.choices[verb]


def _options(parser):
    for action in parser._actions:
        if isinstance(action, argparse._SubParsersAction):
            for sub in action.choices.values():
                yield from _options(sub)
        else:
            yield parser, action


HELP_TEXT_VERBS = ("demo", "solve", "reproduce", "check-forces", "record", "docs", "study")
"""Verbs whose every option has help text (the others' owners are adding theirs)."""


@pytest.mark.parametrize("verb", list(VERBS))
def test_every_option_states_its_default(verb):
    """Every option and optional positional of every verb (and of the fmu sub-verbs) with a
    default states it (`default: ...`) in `--help` (one formatter for all verbs); those of the
    verbs in HELP_TEXT_VERBS also say what they do."""
    for parser, action in _options(_sub(verb)):
        if isinstance(action, (argparse._HelpAction, argparse._VersionAction)):
            continue
        if action.help is None and action.default is None and not action.option_strings:
            continue  # a required positional named by its metavar
        if verb in HELP_TEXT_VERBS:
            assert action.help, f"{parser.prog} {action.dest}: no help text"
        if action.help is None:
            continue
        shown = parser.formatter_class(parser.prog)._get_help_string(action) % {
            "default": action.default, "prog": parser.prog}
        has_default = not any(action.default is v for v in (None, False, True, argparse.SUPPRESS))
        if has_default and action.default != []:
            assert "default" in shown.lower(), f"{parser.prog} {action.dest}: {shown!r}"


def test_every_verb_takes_quiet():
    for verb in VERBS:
        assert any("--quiet" in a.option_strings for a in _sub(verb)._actions), verb


def test_quiet_turns_progress_off_for_the_command_only(tmp_path, root, capsys):
    assert not quiet()
    code = main(["solve", str(root / "scenarios" / "experiment-2t.toml"), "--quiet"])
    assert code == 0 and "objective phi" in capsys.readouterr().out
    assert not quiet() and "TQDM_DISABLE" not in os.environ


def test_a_bar_shows_only_after_the_delay_and_not_when_quiet(monkeypatch):
    stream = io.StringIO()
    with bar(total=3, desc="short", file=stream) as b:
        b.update(3)
    assert "short" not in stream.getvalue()
    monkeypatch.setattr("twin.progress.DELAY_S", 0.0)
    stream = io.StringIO()
    with bar(total=3, desc="long", file=stream) as b:
        b.update(3)
    assert "long" in stream.getvalue()
    monkeypatch.setenv("TWIN_QUIET", "1")
    stream = io.StringIO()
    with bar(total=3, desc="quiet", file=stream) as b:
        b.update(3)
    assert stream.getvalue() == ""


def test_the_heartbeat_appears_after_its_delay_and_clears_before_output(monkeypatch):
    stream = io.StringIO()
    with Heartbeat("twin solve", stream, delay_s=0.05, every_s=0.02):
        time.sleep(0.3)
        assert "twin solve: working" in stream.getvalue()
        print("the answer")
    text = stream.getvalue()
    assert text.endswith("\r\033[K")  # cleared when the verb ends
    with Heartbeat("twin solve", stream := io.StringIO(), delay_s=5.0):
        pass
    assert stream.getvalue() == ""  # a short command shows nothing


def test_no_heartbeat_when_stderr_is_not_a_terminal(root):
    """Piped or logged, stderr gets the verb's own output only."""
    done = subprocess.run([sys.executable, "-m", "twin.cli", "solve",
                           str(root / "scenarios" / "paper-15t.toml"), "--method", "safe-flow"],
                          capture_output=True, text=True, timeout=600, check=False)
    assert done.returncode == 0 and "working" not in done.stderr


@pytest.mark.parametrize("verb, option, default", [
    ("reproduce", "out", "out/reproduce"), ("record", "out", "out/recordings"),
    ("demo", "out", "out/quickstart")])
def test_outputs_go_under_out_unless_told_otherwise(verb, option, default):
    """The verbs that write files write under the ignored out/ by default (`--out docs/` or
    `--out recordings` rewrites the committed ones)."""
    args = build_parser(verb).parse_args([verb])
    assert getattr(args, option) == default


@pytest.mark.parametrize("argv, option, text", [
    (["roll", "scenarios/roll-2t.toml", "--rate", "1_0"], "--rate", "1_0"),
    (["roll", "scenarios/roll-2t.toml", "--turn", "\uff12"], "--turn", "\uff12"),
    (["roll", "scenarios/roll-2t.toml", "--accel", "inf"], "--accel", "inf"),
    (["cosim", "fmu/experiment-2t.fmu", "--stop-time", "inf", "-o", "o.csv"], "--stop-time", "inf"),
    (["cosim", "fmu/experiment-2t.fmu", "--wrench", "0", "0", "nan", "0", "0", "0", "-o", "o.csv"],
     "--wrench", "nan"),
    (["fmu", "ssp", "scenarios/experiment-2t.toml", "--step", "1_0", "-o", "o.ssp"], "--step",
     "1_0"),
])
def test_number_options_are_as_strict_as_pressures_bar(argv, option, text, capsys):
    """Every number option parses like --pressures-bar (twin.validation.parse_number): argparse
    exits 2 naming the option and the text, before anything runs or is written."""
    with pytest.raises(SystemExit) as done:
        main(argv)
    assert done.value.code == 2
    assert f"argument {option}: {text!r} is not a number" in capsys.readouterr().err

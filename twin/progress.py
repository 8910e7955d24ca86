"""Progress on long waits: bars that show only once a wait passes :data:`DELAY_S`, and one switch
that silences them all.

``twin --quiet`` (or ``TWIN_QUIET=1`` in the environment, which child processes inherit)
turns every bar of :func:`bar` off; the command line also turns off the bars of verbs that
have their own switch (``--no-progress``). Bars write to stderr, so stdout stays the
command's answer. No numerical module imports this: only the I/O layers (recorders, the
command line) do.
"""

from __future__ import annotations

import os
from typing import Self

DELAY_S = 2.0
"""A bar appears only after this long [s]: short waits stay silent."""

QUIET_VARIABLE = "TWIN_QUIET"


def quiet() -> bool:
    """Whether progress output is off (``TWIN_QUIET=1``)."""
    return os.environ.get(QUIET_VARIABLE, "") not in ("", "0")


def set_quiet(on: bool = True) -> None:
    """Turn progress output off (or on) for this process and the processes it starts."""
    if on:
        os.environ[QUIET_VARIABLE] = "1"
        os.environ["TQDM_DISABLE"] = "1"  # bars of libraries that read tqdm's own switch
    else:
        os.environ.pop(QUIET_VARIABLE, None)
        os.environ.pop("TQDM_DISABLE", None)


def bar(total: float | None = None, desc: str = "", unit: str = "it", **options):
    """A tqdm bar on stderr that appears after :data:`DELAY_S` and vanishes when closed; off
    when :func:`quiet`."""
    from tqdm.auto import tqdm

    options.setdefault("leave", False)
    return tqdm(total=total, desc=desc, unit=unit, delay=DELAY_S, disable=quiet(), **options)


class Stages:
    """Named stages of one piece of work on one bar (``with Stages("recording", 5) as s:
    s("arms")``): the bar counts stages and names the current one."""

    def __init__(self, desc: str, total: int):
        self._bar = bar(total=total, desc=desc, unit="stage")
        self._started = False

    def __call__(self, name: str) -> None:
        if self._started:
            self._bar.update(1)
        self._started = True
        self._bar.set_postfix_str(name, refresh=False)

    def __enter__(self) -> Self:
        return self

    def __exit__(self, *exc) -> None:
        self._bar.close()

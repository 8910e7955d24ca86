"""The benchmarks' figures, kept over runs, so the docs quote timings as ranges with the machine.

``python benchmarks/<name>.py --save`` appends the run's figures (a flat dict, the unit in each
key: ``"newton cold [ms]"``) to :data:`FIGURES_FILE` with the date and :func:`machine`; the
last :data:`KEEP` runs per benchmark and machine are kept. The docs generator reads them
(:class:`Timings`) and quotes each figure as the range over the kept runs of one machine,
naming it: a timing is never a bare claim, and it changes only when a benchmark is rerun
with ``--save`` (so the docs-consistency test compares it exactly). ``--quick`` runs are
never saved (too few repeats to quote).
"""

from __future__ import annotations

import datetime as _dt
import json
import os
import platform
from dataclasses import dataclass
from pathlib import Path

FIGURES_FILE = Path(__file__).resolve().parents[1] / "benchmarks" / "figures.json"
"""``benchmarks/figures.json`` of the source tree: benchmark -> list of runs."""
KEEP = 5
"""Runs kept per benchmark and machine: the ranges are over these."""


def machine() -> str:
    """This machine in a few words: CPU model, core count, OS and architecture."""
    model = platform.processor() or platform.machine()
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                model = " ".join(line.split(":", 1)[1].split())
                break
    except OSError:
        pass
    return f"{model}, {os.cpu_count()} cores, {platform.system()} {platform.machine()}"


def times_ms(fn, repeats: int, warm_up: bool = True):
    """The wall times of ``fn()`` over ``repeats`` calls, after one warm-up call (imports,
    first-call allocations) unless ``warm_up`` is False, as an array (repeats,) [ms]: the
    benchmarks' one stopwatch."""
    import time

    import numpy as np

    if warm_up:
        fn()
    out = []
    for _ in range(repeats):
        start = time.perf_counter()
        fn()
        out.append(time.perf_counter() - start)
    return 1e3 * np.array(out)


def add_save_argument(parser) -> None:
    """``--save``: append the run's figures to benchmarks/figures.json (not with --quick)."""
    parser.add_argument("--save", action="store_true",
                        help="append this run's figures to benchmarks/figures.json, which the "
                        "docs quote (twin docs); not with --quick")


def save(args, benchmark: str, figures: dict[str, float], path: Path = FIGURES_FILE) -> None:
    """Append one run of ``benchmark`` when ``args.save`` (and not ``args.quick``)."""
    if not getattr(args, "save", False):
        return
    if getattr(args, "quick", False):
        print("figures not saved: a --quick run is not quoted")
        return
    data = json.loads(path.read_text()) if path.is_file() else {}
    here = machine()
    run = {"date": _dt.date.today().isoformat(), "machine": here,
           "load_average": round(os.getloadavg()[0], 2),
           "figures": {k: float(v) for k, v in figures.items()}}
    runs = [r for r in data.get(benchmark, []) if r["machine"] == here][-(KEEP - 1):]
    data[benchmark] = [r for r in data.get(benchmark, []) if r["machine"] != here] + runs + [run]
    path.write_text(json.dumps(data, indent=1, sort_keys=True) + "\n")
    print(f"saved {len(figures)} figures of {benchmark} to {path}")


class MissingFigure(KeyError):
    """A figure the docs quote that no saved run of its benchmark holds."""


@dataclass(frozen=True)
class Span:
    """One figure over the kept runs: its least and largest value, how many runs, where."""

    low: float
    high: float
    runs: int
    machine: str
    load: tuple[float, float] | None = None  # the machine's 1-minute load average over the runs

    def text(self, spec: str = ".2f", unit: str = "") -> str:
        """``0.23 to 0.32 ms`` (one value when both print alike)."""
        lo, hi = format(self.low, spec), format(self.high, spec)
        return (lo if lo == hi else f"{lo} to {hi}") + (f" {unit}" if unit else "")


class Timings:
    """The saved figures (``benchmarks/figures.json``); :meth:`span` quotes one."""

    def __init__(self, path: Path = FIGURES_FILE):
        self.path = Path(path)
        self.data = json.loads(self.path.read_text()) if self.path.is_file() else {}

    def runs(self, benchmark: str) -> list[dict]:
        """The kept runs of one benchmark on its latest machine."""
        runs = self.data.get(benchmark, [])
        if not runs:
            raise MissingFigure(f"no saved run of benchmarks/{benchmark}.py "
                                f"(run it with --save)")
        latest = runs[-1]["machine"]
        return [r for r in runs if r["machine"] == latest]

    def span(self, benchmark: str, figure: str) -> Span:
        runs = [r for r in self.runs(benchmark) if figure in r["figures"]]
        if not runs:
            raise MissingFigure(f"benchmarks/{benchmark}.py has no saved figure {figure!r}")
        values = [r["figures"][figure] for r in runs]
        loads = [r["load_average"] for r in runs if "load_average" in r]
        load = (min(loads), max(loads)) if loads else None
        return Span(min(values), max(values), len(values), runs[-1]["machine"], load)

    def derived(self, benchmark: str, value) -> Span:
        """A figure computed per run from that run's figures (``value(figures) -> float``, e.g.
        a ratio of two timings of one run), over the kept runs."""
        runs = self.runs(benchmark)
        values = []
        for r in runs:
            try:
                values.append(float(value(r["figures"])))
            except KeyError:
                continue
        if not values:
            raise MissingFigure(f"benchmarks/{benchmark}.py: no saved run has what is asked")
        return Span(min(values), max(values), len(values), runs[-1]["machine"])

    def load(self) -> tuple[float, float] | None:
        """The least and largest load average over every kept run."""
        loads = [r["load_average"] for b in self.data for r in self.runs(b)
                 if "load_average" in r]
        return (min(loads), max(loads)) if loads else None

    def machines(self, benchmarks=None) -> list[str]:
        """The machines the quoted runs were measured on (one, normally)."""
        names = benchmarks or list(self.data)
        return sorted({self.runs(b)[-1]["machine"] for b in names if self.data.get(b)})

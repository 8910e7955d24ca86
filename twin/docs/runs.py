"""Every run the docs quote, computed once per generator run and shared by the sections.

:class:`Runs` is what a section function receives. Each method computes on first use and
caches (keyed by its arguments), so when two sections quote the same figure they quote the
same run: the README's objectives table and the prose under it read one solve. Runs read
the source tree (``root``: ``scenarios/``, ``studies/``) and write figures into the target
tree (``out``: ``docs/figures/``); a study's working files go under ``out/out/docs/`` (the
target's ignored ``out/``).
"""

from __future__ import annotations

import functools
from pathlib import Path

from ..progress import bar
from ..timings import Timings

STUDY_FIGURES = {"common-pressure": "forward_common_pressure.png",
                 "forward-map": "forward_map.png", "fastest-roll": "dynamics_fastest_roll.png"}
"""The figure each study writes into docs/figures (default ``study_<name>.png``)."""


def cached(method):
    """Cache a method's result per instance and arguments (keyword arguments sorted)."""

    @functools.wraps(method)
    def wrapper(self, *args, **kwargs):
        key = (method.__name__, args, tuple(sorted(kwargs.items())))
        if key not in self._cache:
            self._tell(f"{method.__name__} {' '.join(map(str, args))}".strip())
            self._cache[key] = method(self, *args, **kwargs)
        return self._cache[key]

    return wrapper


class Runs:
    """The runs behind the docs; ``root`` the source tree, ``out`` where files are written."""

    def __init__(self, root: Path, out: Path, progress: bool = True):
        self.root, self.out = Path(root), Path(out)
        self._cache: dict = {}
        self._bar = bar(desc="twin docs", unit="run") if progress else None

    def _tell(self, what: str) -> None:
        if self._bar is not None:
            self._bar.set_postfix_str(what[:60], refresh=False)
            self._bar.update(1)

    def close(self) -> None:
        if self._bar is not None:
            self._bar.close()

    # --- where files go -------------------------------------------------------------------

    def figure(self, name: str) -> Path:
        """``docs/figures/<name>`` in the target tree (its folder made)."""
        path = self.out / "docs" / "figures" / name
        path.parent.mkdir(parents=True, exist_ok=True)
        return path

    @property
    def work(self) -> Path:
        """Working files (study stores): the target tree's ignored ``out/docs``."""
        return self.out / "out" / "docs"

    # --- the runs -------------------------------------------------------------------------

    @cached
    def scenario(self, name: str):
        """``scenarios/<name>.toml``, loaded."""
        from .. import load_scenario

        return load_scenario(self.root / "scenarios" / f"{name}.toml")

    @cached
    def outcome(self, name: str, **options):
        """``twin.pipeline.run`` of a shipped scenario, capacity included (as ``twin solve``);
        ``updates`` (a tuple of (field, value)) changes the scenario first."""
        from ..pipeline import run

        updates = dict(options.pop("updates", ()))
        scenario = self.scenario(name)
        if updates:
            scenario = scenario.updated(updates)
        options.setdefault("capacity", True)
        return run(scenario, **options)

    @cached
    def solve(self, name: str, **options):
        """``twin.solve`` of a shipped scenario (``method=``, ``init=``)."""
        from .. import solve

        return solve(self.scenario(name), **options)


    @cached
    def study(self, name: str):
        """``studies/<name>.toml`` run afresh: (the run, its summary); its figure is written to
        ``docs/figures/`` under the name the docs use (:data:`STUDY_FIGURES`)."""
        from ..study import load_study, run_study
        from ..study.report import finish

        study = load_study(self.root / "studies" / f"{name}.toml")
        result = run_study(study, self.work / "studies" / name, restart=True)
        figure = STUDY_FIGURES.get(name, f"study_{name}.png")
        summary = finish(result, self.figure(figure))
        return result, summary

    @cached
    def hold_from_solve(self, name: str):
        """``twin hold scenarios/<name>.toml --from-solve``: the forward twin at the optimizer's
        pressures, compared with its targets."""
        from ..forward import hold

        o = self.outcome(name)
        return hold(o.scenario, o.statics.pressure_Pa, chambers=o.statics.chamber, arms=o.arms,
                    targets_N=o.result.forces_N)

    @cached
    def shipped(self, item):
        """The outcomes a shipped recording (:class:`twin.record.shipped.Shipped`) records."""
        from ..record.shipped import outcomes

        return outcomes(item, self.root / "scenarios")

    @cached
    def reproduction(self):
        """``twin reproduce``'s run (the paper's study), nothing written."""
        from ..paper.reproduce import reproduce

        return reproduce(self.scenario("paper-15t"), self.scenario("experiment-2t"), out=None,
                         progress=False)

    @property
    def timings(self) -> Timings:
        """The benchmarks' saved figures (``benchmarks/figures.json`` of the source tree)."""
        if "timings" not in self._cache:
            self._cache["timings"] = Timings(self.root / "benchmarks" / "figures.json")
        return self._cache["timings"]

r"""The committed recordings of the shipped scenarios, and how to regenerate them.

=============================== ==================== =========================================
file (in ``recordings/``)        scenario             what
=============================== ==================== =========================================
``paper-15t.rrd``                ``paper-15t``        newton from the squeeze start
``paper-15t-safe-flow.rrd``      ``paper-15t``        the paper's flow (safeguarded), every
                                                      iteration: Figures 8 to 11, in the viewer
``experiment-2t.rrd``            ``experiment-2t``    newton from the squeeze start
``experiment-2t-rolling.rrd``    ``experiment-2t``    the ring rolls the part 0 to 360 deg in
                                                      5 deg steps (``angle_deg`` timeline), newton
                                                      from the squeeze start at every angle
=============================== ==================== =========================================

Rolling: the ring turns the part by +theta about X0, so gravity (fixed in the
world, the scenario's g0 at theta = 0) reads :math:`g(\theta) = R_x(-\theta) g_0`
in the object frame and the clamps hold w = wrench - (m g, c x m g). The arms are posed
and their pressures computed with the same g(theta) (:func:`twin.pipeline.rolling_loads`);
the recording turns the fixture by theta in the world, gravity stays down.

Every solve runs its arms under the gravity the recording draws
(:func:`twin.record.world.reference_gravity`): paper-15t states none, its wrench implies
+Z0, so its arms feel +Z0 here (12.33 bar at clamp 5 instead of 12.26 with the arm model's
default -Z0, docs/arm.md "Gravity").
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..pipeline import rolling_loads, run, run_many
from ..scenario import load_scenario
from .sequence import record_sequence
from .solve import record_solve
from .world import reference_gravity


@dataclass(frozen=True)
class Shipped:
    """One committed recording: ``file`` from ``scenario`` (a file in the scenarios folder)."""

    file: str
    scenario: str
    method: str = "newton"
    rolling_step_deg: float | None = None
    screenshot_at: tuple[str, int] | None = None  # (timeline, tick) of its screenshot

    @property
    def figure(self) -> str:
        """File name of its screenshot: ``rec_<file stem>.png``."""
        return f"rec_{Path(self.file).stem}.png"


SHIPPED = (
    Shipped("paper-15t.rrd", "paper-15t.toml"),
    Shipped("paper-15t-safe-flow.rrd", "paper-15t.toml", method="safe-flow",
            screenshot_at=("iteration", 40)),
    Shipped("experiment-2t.rrd", "experiment-2t.toml"),
    Shipped("experiment-2t-rolling.rrd", "experiment-2t.toml", rolling_step_deg=5.0,
            screenshot_at=("angle_deg", 135)),
)


def angles(item: Shipped) -> np.ndarray:
    """A rolling recording's angles [deg], 0 to 360 in its steps."""
    return np.arange(0.0, 360.0 + 1e-9, item.rolling_step_deg)


def outcomes(item: Shipped, scenarios_dir: Path) -> list:
    """What one shipped recording records: its outcomes (one, or one per angle), computed."""
    scenario = load_scenario(Path(scenarios_dir) / item.scenario)
    if item.rolling_step_deg is not None:
        return run_many(scenario, rolling_loads(scenario, angles(item)), method=item.method)
    return [run(scenario, method=item.method, gravity_mps2=reference_gravity(scenario)[0])]


def regenerate(item: Shipped, scenarios_dir: Path, out_dir: Path) -> tuple[Path, list]:
    """Write one shipped recording; returns (path, the outcomes recorded)."""
    found = outcomes(item, scenarios_dir)
    target = Path(out_dir) / item.file
    if item.rolling_step_deg is not None:
        steps = angles(item)
        return record_sequence(target, "angle", steps, found, roll_deg=steps), found
    return record_solve(target, found[0]), found


def render(items, recordings_dir: Path, figures_dir: Path) -> list[Path]:
    """Screenshots of the recordings ``items`` in ``recordings_dir`` into ``figures_dir``."""
    from .screenshots import Shot, screenshots

    return screenshots(
        [
            Shot(Path(recordings_dir) / i.file, Path(figures_dir) / i.figure, i.screenshot_at)
            for i in items
        ]
    )


def regenerate_all(
    scenarios_dir: Path,
    out_dir: Path,
    items=SHIPPED,
    report: Callable[[Path, list], None] | None = None,
) -> list[tuple[Path, list]]:
    """Regenerate ``items`` in order, calling ``report(path, outcomes)`` after each."""
    done = []
    for item in items:
        done.append(regenerate(item, scenarios_dir, out_dir))
        if report is not None:
            report(*done[-1])
    return done

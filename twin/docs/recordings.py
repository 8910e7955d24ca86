"""Refresh the committed recordings and the screenshots the docs show (``twin docs --recordings``).

The shipped recordings (:data:`twin.record.shipped.SHIPPED`) are rewritten into
``recordings/`` of the target tree; the forward check and the roll the docs show
(:data:`EXTRA_SHOTS`) are recorded into the target's ignored ``out/docs/recordings``; all of them
are rendered by one headless viewer into ``docs/figures``.
"""

from __future__ import annotations

from pathlib import Path

EXTRA_SHOTS = (
    ("forward_hold_2t.png", "hold-2t.rrd", None),
    ("dynamics_roll_2t.png", "roll-2t.rrd", ("time", 19_650_000_000)),
)
"""(figure, recording, time cursor) of the recordings the docs show that are not committed."""


def _extra(root: Path, where: Path) -> dict[str, Path]:
    """``twin hold experiment-2t --from-solve --rrd`` and ``twin roll roll-2t --rrd``."""
    from ..dynamics import roll
    from ..forward import hold
    from ..pipeline import run
    from ..record.hold import record_hold
    from ..record.roll import record_roll
    from ..scenario import load_scenario

    where.mkdir(parents=True, exist_ok=True)
    experiment = load_scenario(root / "scenarios" / "experiment-2t.toml")
    o = run(experiment, capacity=True)
    held = hold(experiment, o.statics.pressure_Pa, chambers=o.statics.chamber, arms=o.arms,
                targets_N=o.result.forces_N)
    rolled = roll(load_scenario(root / "scenarios" / "roll-2t.toml"))
    return {"hold-2t.rrd": record_hold(where / "hold-2t.rrd", held),
            "roll-2t.rrd": record_roll(where / "roll-2t.rrd", rolled)}


def refresh(root: Path, out: Path) -> list[Path]:
    """Rewrite ``out/recordings/*.rrd`` from ``root/scenarios``, record the docs' forward check
    and roll, and render each into ``out/docs/figures`` with the headless viewer; returns the
    committed files written."""
    from ..record.screenshots import Shot, screenshots
    from ..record.shipped import SHIPPED, regenerate_all

    root, out = Path(root), Path(out)
    recordings = out / "recordings"
    figures = out / "docs" / "figures"
    written = [path for path, _ in regenerate_all(root / "scenarios", recordings)]
    extra = _extra(root, out / "out" / "docs" / "recordings")
    shots = [Shot(recordings / s.file, figures / s.figure, s.screenshot_at) for s in SHIPPED]
    shots += [Shot(extra[rrd], figures / png, at) for png, rrd, at in EXTRA_SHOTS]
    return written + screenshots(shots)

"""Refresh the committed recordings and their screenshots (``twin docs --recordings``)."""

from __future__ import annotations

from pathlib import Path


def refresh(root: Path, out: Path) -> list[Path]:
    """Rewrite ``out/recordings/*.rrd`` from ``root/scenarios`` and render each into
    ``out/docs/figures`` with the headless viewer; returns the files written."""
    from ..record.shipped import SHIPPED, regenerate_all, render

    recordings = Path(out) / "recordings"
    written = [path for path, _ in regenerate_all(Path(root) / "scenarios", recordings)]
    return written + render(SHIPPED, recordings, Path(out) / "docs" / "figures")

"""Regulator groups: clamps with the same ``[[fixture.clamps]] group`` share one pressure.

A clamp without a group is a group of its own (named after the clamp). The paper's layout
groups the clamps 180 deg apart in pairs (``group = "A"`` on clamps 1 and 2, ...).
"""

from __future__ import annotations

import numpy as np


def clamp_groups(scenario) -> tuple[np.ndarray, tuple[str, ...]]:
    """(each clamp's group index (N,), the groups' names (G,)) in order of first appearance."""
    names: list[str] = []
    index = []
    for clamp, name in zip(scenario.fixture.clamps, scenario.clamp_names):
        group = getattr(clamp, "group", None) or name
        if group not in names:
            names.append(group)
        index.append(names.index(group))
    return np.array(index, dtype=int), tuple(names)

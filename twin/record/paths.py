"""Where things live in a recording: entity paths that read like the fixture.

::

    /                                the world W (RIGHT_HAND_Z_UP, gravity along -Z), the 3D views
    world/gravity                    gravity as it acts (world frame), exact gravity_mps2
    world/legend                     the force-arrow scale: an arrow of a round force
    fixture                          object frame B-X0Y0Z0: its rotation R_WB in the world, axes
    fixture/part                     the part: cylinder about X0 (perspective view)
    fixture/part_displaced           a forward check's displaced part (exaggerated): its
                                     outline (perspective view) and section
    fixture/section                  its outline in the clamps' plane (end-on view)
    fixture/ring                     the ring plate behind the arms
    fixture/load                     the load on the part, L = -w (force part), at the c.o.m.
    fixture/<clamp>/contact          contact frame [t1 t2 z] at r_i (its axes)
    fixture/<clamp>/contact/cone     friction cone, in the contact frame, coloured by cone use
    fixture/<clamp>/force            optimal force f_i (arrow, colour = cone use) + exact values
    fixture/<clamp>/start_force      start force of the solve (arrow, hidden) + exact force_N
    fixture/<clamp>/iterate_force    the iterate over the ``iteration`` timeline
    fixture/<clamp>/label            "clamp_3 62.6 kN"
    fixture/<clamp>/arm/<body>       the arm's bodies (lever_bar, cylinder_body, ..., felt)
    fixture/<clamp>/patch            the felt's pressure on the skin (twin.record.part)
    fixture/part_deformed/<k>        the wall's section k, distortion exaggerated (its label)
    charts/window/<low|high>/<clamp> twin window's ends per clamp [bar]
    charts/pressure/<series>         bar chart: pressure per clamp [bar], supply level
    charts/normal_force/<series>     bar chart: normal force per clamp [force unit]
    signals/objective                phi per iteration (or per load case)
    signals/iterations               solver iterations per load case (sequences)
    signals/normal_force/<group>/<clamp>   [N], group "upper" or "lower" (above or below the
                                           part axis in the world, see twin.record.world)
    signals/pressure/<group>/<clamp>       [Pa] (with arms)
    clamps                           per-clamp table (markdown): forces, cone use, pressures
    log                              text log (why a load is infeasible, solver messages)
    info                             the scenario, as a markdown document
    verdict                          the recording's answer (markdown; the first view shows it)

Every ``fixture/...`` entity without a transform of its own is in the object frame [m].
"""

from __future__ import annotations

import re

import numpy as np

FIXTURE = "fixture"
WORLD = "world"
GRAVITY = f"{WORLD}/gravity"
PART = f"{FIXTURE}/part"
DISPLACED = f"{FIXTURE}/part_displaced"
SECTION = f"{FIXTURE}/section"
RING = f"{FIXTURE}/ring"
LEGEND = f"{WORLD}/legend"
LOAD = f"{FIXTURE}/load"
CHARTS = "charts"
SIGNALS = "signals"
CLAMPS = "clamps"
LOG = "log"
INFO = "info"
VERDICT = "verdict"
GROUPS = ("upper", "lower")


def entity_names(names: tuple[str, ...] | list[str]) -> list[str]:
    """Clamp names as single entity-path parts (characters outside [A-Za-z0-9_-] -> '_'), unique."""
    out: list[str] = []
    for name in names:
        part = re.sub(r"[^A-Za-z0-9_-]", "_", str(name)) or "clamp"
        candidate, k = part, 2
        while candidate in out:
            candidate, k = f"{part}_{k}", k + 1
        out.append(candidate)
    return out


def clamp(name: str) -> str:
    return f"{FIXTURE}/{name}"


def contact(name: str) -> str:
    return f"{FIXTURE}/{name}/contact"


def cone(name: str) -> str:
    return f"{FIXTURE}/{name}/contact/cone"


def label(name: str) -> str:
    return f"{FIXTURE}/{name}/label"


def chart(kind: str, series: str) -> str:
    return f"{CHARTS}/{kind}/{series}"


def groups(positions_m: np.ndarray, up=(0.0, 0.0, 1.0)) -> list[str]:
    """'upper' for a contact above the part axis (r . up > 0), else 'lower', (N,)."""
    height = np.asarray(positions_m, dtype=float) @ np.asarray(up, dtype=float)
    return ["upper" if h > 1e-12 else "lower" for h in height]


def normal_force(group: str, name: str) -> str:
    return f"{SIGNALS}/normal_force/{group}/{name}"


def pressure(group: str, name: str) -> str:
    return f"{SIGNALS}/pressure/{group}/{name}"

"""The pad and the part in a recording (issue 23): the felt patch's pressure on each pad, the
wall's deformed sections, the pressure window's bars.

Entities (object frame [m], static)::

    fixture/<clamp>/patch        the pad's footprint on the skin, coloured by the felt's pressure
                                 (dark blue 0, yellow half the peak, red the largest of all pads)
    fixture/part_deformed/<k>    station k's section displaced radially by its distortion times
                                 the exaggeration in the recording's title, coloured by it
                                 (blue inward, grey none, red outward)
    charts/window/<low|high>/<clamp>   the window's ends per clamp [bar]

The patch is drawn 4 mm inside the skin (the arm's felt body covers the outside).
"""

from __future__ import annotations

from typing import Any

import numpy as np
import rerun as rr

from . import paths
from .charts import BAR_WIDTH, clamp_numbers
from .colors import _ramp

PRESSURE_STOPS = ((0.0, (30, 40, 110)), (0.5, (240, 210, 40)), (1.0, (215, 40, 30)))
DEFLECTION_STOPS = ((-1.0, (40, 90, 220)), (0.0, (190, 190, 190)), (1.0, (220, 50, 40)))
PATCH_INSET_M = 0.004
"""The patch is drawn this far inside the skin (the arm's felt body covers the outside) [m]."""
GRID = (9, 25)
"""Axial by circumferential points of a patch mesh."""
EXAGGERATE_TO = 0.15
"""The largest drawn displacement, as a share of the radius."""


def patch_grid(pad: Any, felt: Any, radius_m: float, approach_m: float, n_u: int = GRID[0],
               n_s: int = GRID[1]) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(u, s) grid over the pad (n_u, n_s) [m] and the untilted felt's pressure there [Pa]:
    p(d - c s^2), c = (1/R - 1/R_p) / 2 (:mod:`twin.contact.patch`)."""
    u = np.linspace(-pad.length_m / 2, pad.length_m / 2, n_u)
    s = np.linspace(-pad.width_m / 2, pad.width_m / 2, n_s)
    uu, ss = np.meshgrid(u, s, indexing="ij")
    c = float(pad.curvature_mismatch(radius_m))
    return uu, ss, felt.pressure(approach_m - c * ss * ss)


def _grid_triangles(n_u: int, n_s: int) -> np.ndarray:
    tris = []
    for i in range(n_u - 1):
        for j in range(n_s - 1):
            a, b, c, d = i * n_s + j, i * n_s + j + 1, (i + 1) * n_s + j + 1, (i + 1) * n_s + j
            tris += [[a, b, c], [a, c, d]]
    return np.asarray(tris, dtype=np.uint32)


def log_patches(rec: rr.RecordingStream, scenario: Any, names: Any, report: Any) -> float:
    """The felt's pressure on every pad; returns the largest pressure drawn [Pa]."""
    patch = report.patch
    pad, felt = scenario.pad(), scenario.felt()
    radii = scenario.contact_radii_m
    angles = np.radians(scenario.angles_deg)
    axial = np.array([c.axial_m for c in scenario.fixture.clamps])
    grids = [patch_grid(pad, felt, float(radii[i]), float(patch.approach_m[i]))
             for i in range(len(names))]
    top = max(float(g[2].max()) for g in grids) or 1.0
    tris = _grid_triangles(*GRID)
    for i, name in enumerate(names):
        uu, ss, p = grids[i]
        r = radii[i] - PATCH_INSET_M
        theta = angles[i] + ss / radii[i]
        v = np.stack([axial[i] + uu, r * np.cos(theta), r * np.sin(theta)], axis=-1)
        rec.log(f"{paths.FIXTURE}/{name}/patch",
                rr.Mesh3D(vertex_positions=v.reshape(-1, 3), triangle_indices=tris,
                          vertex_colors=_ramp(p.ravel() / top, PRESSURE_STOPS)),
                static=True, strict=True)
    return top


def exaggeration(report: Any, forces_N: Any, angles_rad: Any, radius_m: float) -> float | None:
    """The factor that draws the largest section distortion at EXAGGERATE_TO of the radius."""
    rings = _rings(report, forces_N, angles_rad)
    if rings is None:
        return None
    peak = float(np.abs(rings).max())
    return EXAGGERATE_TO * radius_m / peak if peak > 0 else 1.0


def _rings(report: Any, forces_N: Any, angles_rad: Any) -> np.ndarray | None:
    inf = report.bounds.influence
    if inf is None:
        return None
    from ..wall.influence import to_wall_basis

    f = to_wall_basis(forces_N, angles_rad).ravel()
    d = inf.ring_distortion_m_per_N
    rings: np.ndarray = d.reshape(d.shape[:2] + (-1,)) @ f  # (S, T) [m]
    return rings


def log_deformed_wall(rec: rr.RecordingStream, scenario: Any, report: Any, forces_N: Any,
                      factor: float) -> None:
    """Each clamp station's section displaced by factor x its distortion, coloured by it."""
    inf = report.bounds.influence
    rings = _rings(report, forces_N, np.radians(scenario.angles_deg))
    if rings is None:
        return
    radius = scenario.part.radius_m
    theta = inf.ring_angles_rad
    peak = float(np.abs(rings).max()) or 1.0
    k_max, j_max = np.unravel_index(int(np.argmax(np.abs(rings))), rings.shape)
    r_max = radius + factor * rings[k_max, j_max]
    rec.log(f"{paths.FIXTURE}/part_deformed/label",
            rr.Points3D([[inf.stations_m[k_max], r_max * np.cos(theta[j_max]),
                          r_max * np.sin(theta[j_max])]], radii=0.01 * radius,
                        colors=[(230, 230, 230)],
                        labels=[(f"wall distortion x{factor:.0f} "
                                 f"({1e3 * rings[k_max, j_max]:+.3f} mm here; blue in, red out)")]),
            static=True, strict=True)
    for k, (x, w) in enumerate(zip(inf.stations_m, rings)):
        r = radius + factor * w
        pts = np.stack([np.full_like(theta, x), r * np.cos(theta), r * np.sin(theta)], axis=-1)
        ends = np.roll(pts, -1, axis=0)
        segments = np.stack([pts, ends], axis=1)
        mid = 0.5 * (w + np.roll(w, -1))
        rec.log(f"{paths.FIXTURE}/part_deformed/{k}",
                rr.LineStrips3D(segments, colors=_ramp(mid / peak, DEFLECTION_STOPS),
                                radii=0.008 * radius),
                static=True, strict=True)


def log_window(rec: rr.RecordingStream, names: Any, window: Any, static: bool = True) -> None:
    """The window as two bars per clamp: the least pressure that holds (green) and the greatest
    allowed (blue), [bar]; an empty window's high bar red."""
    numbers, _ = clamp_numbers(list(names))
    width = 0.8 * BAR_WIDTH / 2
    for number, name, lo, hi in zip(numbers, names, window.low, window.high):
        empty = lo.pressure_Pa > hi.pressure_Pa
        for kind, value, offset, rgb in (
                ("low", lo.pressure_Pa, -width / 2, (60, 170, 80)),
                ("high", hi.pressure_Pa, width / 2, (215, 40, 30) if empty else (60, 110, 200))):
            rec.log(paths.chart("window", f"{kind}/{name}"),
                    rr.BarChart([value / 1e5], abscissa=[number + offset - width / 2],
                                widths=[width], color=rgb),
                    static=static, strict=True)


def record_window(path: Any, scenario: Any, window: Any) -> Any:
    """The pressure window as a recording: two bars per clamp (low green, high blue; an empty
    window's high red) and the table as text. Returns the path written."""
    from pathlib import Path

    import rerun.blueprint as rrb

    from .blueprint import bar_chart
    from .writer import open_recording

    layout = rrb.Blueprint(rrb.Vertical(
        bar_chart("window", "Pressure window per clamp [bar] (x: clamp number; green: the least "
                            "that holds, blue: the greatest the skin, wall and arm allow)"),
        rrb.TextDocumentView(origin=paths.LOG, name="window"), row_shares=[3, 2]),
        collapse_panels=True)
    with open_recording(path, name=f"{scenario.name}: pressure window", blueprint=layout,
                        application_id=f"twin {scenario.name} window") as rec:
        rec.set_time("window", sequence=0)  # one instant: the viewer wants a timeline
        log_window(rec, scenario.clamp_names, window, static=False)
        rec.log(paths.LOG, rr.TextDocument("\n".join(["```", *window.lines(), "```"]),
                                           media_type=rr.MediaType.MARKDOWN),
                static=True, strict=True)
    return Path(path)

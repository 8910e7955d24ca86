"""The layout a recording opens with, its own identity, and cameras that frame the fixture.

Few, large views at 1600 x 900 (as Rerun's robotics examples have them). Left, two thirds of
the width: the **verdict** (``verdict``, :mod:`twin.record.verdict`) over the large end-on 3D
view along -X0 (the part's outline in the clamps' plane, the arms around it, the forces in
their cones, the clamps' labels: the paper's Figure 7). The verdict is data, not a view title:
the viewer keeps the first blueprint it saw per application id, so a title could show another
file's verdict, a logged text never does. Right: the perspective 3D view (the part and the
arms; no labels, so none overlap), then the bar charts in tabs (pressure per clamp with the
supply, normal force, and a forward check's cone use and tangential forces), then the plots in
tabs (a solve: the objective and the normal forces of the upper and lower clamps per iteration,
the paper's Figures 8 to 11; a sequence: normal forces, pressures, objective and solver
iterations; a roll: delivered and target normal forces, chamber pressures, the least slip
margin, the slip) with the clamp table, the text log and the scenario. Plots show their legends
(the clamps by name) and their whole timeline. The blueprint and selection panels start
collapsed (the selection panel holds a clicked clamp's numbers), the time panel compact.

Rerun keeps one blueprint per application id, so every kind of recording has its own
(:func:`application_id`, e.g. ``twin_paper-15t_solve-newton``): files opened side by side
keep their layouts and cameras.
"""

from __future__ import annotations

import re
from dataclasses import dataclass

import numpy as np
import rerun as rr
import rerun.blueprint as rrb

from . import paths

FOV_RAD = np.deg2rad(60.0)  # the viewer's vertical field of view (its default)


def application_id(scenario_name: str, kind: str) -> str:
    """``twin_<scenario>_<kind>`` (characters other than [A-Za-z0-9-] as '-'): the blueprint
    identity of one kind of recording, e.g. ``twin_paper-15t_solve-newton``."""
    clean = lambda text: re.sub(r"[^A-Za-z0-9-]+", "-", text).strip("-") or "x"
    return f"twin_{clean(scenario_name)}_{clean(kind)}"


@dataclass(frozen=True)
class Frame:
    """What the cameras must show, world frame [m]: the clamps' plane and the fixture's size."""

    axial_m: float  # X_W of the clamps' plane
    reach_m: float  # radius that holds the ring and the arms
    half_length_m: float  # half the part's length

    def end_on(self) -> rrb.EyeControls3D:
        """Looking along -X from the +X side, Z up, the ring filling the view."""
        distance = 1.42 * self.reach_m / np.tan(FOV_RAD / 2)
        return rrb.EyeControls3D(
            kind=rrb.Eye3DKind.Orbital,
            position=[self.axial_m + distance, 0.0, 0.0],
            look_target=[self.axial_m, 0.0, 0.0],
            eye_up=[0.0, 0.0, 1.0],
        )

    def perspective(self) -> rrb.EyeControls3D:
        """From above, in front of the ring and to one side: the ring, arms and part."""
        direction = np.array([0.55, -0.62, 0.56])
        distance = 1.6 * self.reach_m / np.tan(FOV_RAD / 2)
        target = np.array([self.axial_m, 0.0, -0.1 * self.reach_m])
        return rrb.EyeControls3D(
            kind=rrb.Eye3DKind.Orbital,
            position=target + distance * direction / np.linalg.norm(direction),
            look_target=target,
            eye_up=[0.0, 0.0, 1.0],
        )

    def grid(self) -> rrb.LineGrid3D:
        """The floor: a grid 1.1 reach below the part axis."""
        return rrb.LineGrid3D(
            visible=True, spacing=0.1,
            plane=rr.components.Plane3D.XY.with_distance(1.1 * self.reach_m),
        )


def views_3d(frame: Frame, names: list[str], scale: str = "", note: str = "",
             headline: str = "") -> list[rrb.Spatial3DView]:
    """The end-on view (the main one) and the perspective view.

    ``names``: the clamps' entity names; ``scale``: the arrows' scale, ``note`` more words
    (``"part displaced x20"``), for the titles. The perspective view shows no labels (the
    end-on view has them, placed radially where none overlaps). Start forces are hidden in
    both (tick them visible in the blueprint panel); the iterate of a solve moves in both.
    """
    scale = (f", arrows {scale}" if scale else "") + (f", {note}" if note else "")
    start = [f"/{paths.clamp(n)}/start_force" for n in names]
    hidden = {e: rrb.EntityBehavior(visible=False) for e in start}
    return [
        rrb.Spatial3DView(
            origin="/",
            contents=[
                f"+ /{paths.FIXTURE}/**",
                f"+ /{paths.WORLD}/**",
                f"- /{paths.PART}/**",
                f"- /{paths.DISPLACED}/outline",
                *(f"- {e}" for e in start),
            ],
            name=f"End-on, looking along -X0 [m]{scale}",
            eye_controls=frame.end_on(),
            line_grid=rrb.LineGrid3D(visible=False),
        ),
        rrb.Spatial3DView(
            origin="/",
            contents=[f"+ /{paths.FIXTURE}/**", f"+ /{paths.WORLD}/**", f"- /{paths.SECTION}",
                      *(f"- /{paths.label(n)}" for n in names), f"- /{paths.LEGEND}"],
            name=f"Perspective (Z up) [m]{scale}",
            eye_controls=frame.perspective(),
            line_grid=frame.grid(),
            overrides={**hidden, f"/{paths.LOAD}":
                       rr.Arrows3D.from_fields(show_labels=False).visualizer()},
        ),
    ]


def bar_chart(kind: str, name: str) -> rrb.BarChartView:
    """The bar chart of ``charts/<kind>`` (x: the clamp's number), without a legend."""
    return rrb.BarChartView(origin=f"{paths.CHARTS}/{kind}", name=name,
                            plot_legend=rrb.PlotLegend(visible=False))


PRESSURE_CHART = "Pressure per clamp [bar] (x: clamp number; grey: up to the supply)"


def bar_charts(force_unit: str, with_pressure: bool) -> list[rrb.BarChartView]:
    charts = [bar_chart("normal_force", f"Normal force per clamp [{force_unit}] (x: clamp "
                                        "number, colour: cone use)")]
    if with_pressure:
        charts.insert(0, bar_chart("pressure", PRESSURE_CHART))
    return charts


def _series(kind: str, unit: str, title: str) -> list[rrb.TimeSeriesView]:
    where = {"upper": "upper clamps", "lower": "lower clamps"}
    return [
        _plot(f"{paths.SIGNALS}/{kind}/{group}", f"{title}, {where[group]} [{unit}]")
        for group in paths.GROUPS
    ]


def _whole_timeline() -> rrb.TimeAxis:
    """A time axis that shows the whole run, not a window around the cursor."""
    every = rr.TimeRange(start=rr.TimeRangeBoundary.infinite(), end=rr.TimeRangeBoundary.infinite())
    return rrb.TimeAxis(link="Independent", view_range=every)


def _plot(origin: str, name: str, legend: bool = True, contents=None) -> rrb.TimeSeriesView:
    return rrb.TimeSeriesView(
        origin=origin, name=name, axis_x=_whole_timeline(),
        contents=contents if contents is not None else "$origin/**",
        plot_legend=rrb.PlotLegend(rrb.components.Corner2D.RightTop, visible=legend),
    )


def _all_clamps(kind: str, title: str) -> rrb.TimeSeriesView:
    return _plot(f"{paths.SIGNALS}/{kind}", title)


def _documents(table: bool = True) -> list:
    return [
        *([rrb.TextDocumentView(origin=paths.CLAMPS, name="Clamps")] if table else []),
        rrb.TextLogView(origin=paths.LOG, name="Log"),
        rrb.TextDocumentView(origin=paths.INFO, name="Scenario"),
    ]


VERDICT_SHARES = [3, 10]
"""Heights of the verdict and the main 3D view in the left column."""


def verdict_view() -> rrb.TextDocumentView:
    return rrb.TextDocumentView(origin=paths.VERDICT, name="Verdict")


def _layout(frame: Frame, names, scale: str, plots: list, bars: list, timeline: str,
            headline: str, note: str = "", table: bool = True) -> rrb.Blueprint:
    end_on, perspective = views_3d(frame, names, scale, note, headline)
    left = rrb.Vertical(verdict_view(), end_on, row_shares=VERDICT_SHARES)
    right = [perspective]
    shares = [4]
    if bars:
        right.append(rrb.Tabs(*bars, active_tab=0))
        shares.append(3)
    right.append(rrb.Tabs(*plots, *_documents(table), active_tab=0))
    shares.append(3)
    return rrb.Blueprint(
        rrb.Horizontal(left, rrb.Vertical(*right, row_shares=shares), column_shares=[3, 2]),
        rrb.BlueprintPanel(state="collapsed"),
        rrb.SelectionPanel(state="collapsed"),
        rrb.TimePanel(timeline=timeline, state="collapsed"),
    )


def run_blueprint(
    timeline: str,
    force_unit: str,
    with_pressure: bool = False,
    frame: Frame | None = None,
    names: list[str] = (),
    scale: str = "",
    headline: str = "",
) -> rrb.Blueprint:
    """Layout for a solve (``timeline="iteration"``) or a sequence of load cases.

    ``frame`` places the cameras (default: a 1.5 m fixture at X0 = 0); ``names`` are the clamps'
    entity names (their start and iterate arrows are left out of the end-on view); ``scale``
    the arrows' scale in words (``"1 m = 200 kN"``) and ``headline`` the verdict, in the main
    view's title.
    """
    frame = frame or Frame(0.0, 1.5, 1.0)
    objective = _plot(
        f"{paths.SIGNALS}/objective", f"Objective phi (evaluated in {force_unit})", legend=False
    )
    if timeline == "iteration":
        plots = [*_series("normal_force", "N", "Normal force"), objective]
    else:
        plots = [_all_clamps("normal_force", "Normal force per clamp [N]")]
        if with_pressure:
            plots.append(_all_clamps("pressure", "Cylinder pressure (gauge) per clamp [Pa]"))
        plots += [objective,
                  _plot(f"{paths.SIGNALS}/iterations", "Solver iterations", legend=False)]
    return _layout(frame, list(names), scale, plots, bar_charts(force_unit, with_pressure),
                   timeline, headline)


def hold_blueprint(frame: Frame, names: list[str], scale: str, force_unit: str,
                   exaggeration: float, with_targets: bool = True,
                   headline: str = "") -> rrb.Blueprint:
    """Layout for a forward check (no timeline): the 3D views (the displaced part's factor in
    their titles); the set pressures, the normal forces (actual, and the targets beside them),
    the cone use (magenta: the pad slips) and the tangential forces in tabs; the tabs."""
    pair = ": actual | target (cyan)" if with_targets else " (colour: cone use)"
    bars = [
        bar_chart("pressure", "Set pressure [bar] (x: clamp number; grey: up to the supply)"),
        bar_chart("normal_force", f"Normal force [{force_unit}]{pair}"),
        bar_chart("cone_use", "Cone use [%] (magenta: the pad slips)"),
        bar_chart("tangential_force", f"Tangential force [{force_unit}]{pair}"),
    ]
    return _layout(frame, list(names), scale, [], bars, "step", headline,
                   f"part displaced x{exaggeration:g}")


def roll_blueprint(frame: Frame, names: list[str], scale: str, force_unit: str,
                   headline: str = "") -> rrb.Blueprint:
    """Layout for a roll over ``time``: the 3D views (the fixture turning), the chamber
    pressures and the delivered normal forces at the time cursor in tabs; the delivered and
    target normal forces, chamber pressures, the least slip margin and the slip over the whole
    roll in tabs with the log and the scenario."""
    bars = [
        bar_chart("pressure", "Chamber pressure per clamp [bar] (grey: up to the supply)"),
        bar_chart("normal_force", f"Delivered normal force per clamp [{force_unit}] (colour: "
                                  "cone use)"),
    ]
    normal = f"{paths.SIGNALS}/normal_force"
    plots = [
        _plot(normal, "Delivered normal force per clamp [N]",
              contents=[f"+ /{normal}/{n}/delivered" for n in names]),
        _plot(normal, "Normal force: target (thin) and delivered [N]", legend=False),
        _plot(f"{paths.SIGNALS}/pressure", "Chamber pressure (gauge) per clamp [Pa]"),
        _plot(f"{paths.SIGNALS}/slip_margin", "Least slip margin over the pads (1 - cone use)",
              legend=False),
        _plot(f"{paths.SIGNALS}/slip", "Slip of each pad since the roll began [mm]"),
    ]
    return _layout(frame, list(names), scale, plots, bars, "time", headline, table=False)


def infeasible_blueprint(frame: Frame | None = None, names: list[str] = (),
                         headline: str = "") -> rrb.Blueprint:
    """Layout for a load with no solution: the verdict, the fixture and the log saying why."""
    frame = frame or Frame(0.0, 1.5, 1.0)
    end_on, perspective = views_3d(frame, list(names), headline=headline)
    return rrb.Blueprint(
        rrb.Horizontal(
            rrb.Vertical(verdict_view(), end_on, row_shares=VERDICT_SHARES),
            rrb.Vertical(perspective, rrb.Tabs(*_documents(table=False), active_tab=0),
                         row_shares=[1, 1]),
            column_shares=[3, 2]),
        rrb.BlueprintPanel(state="collapsed"),
        rrb.SelectionPanel(state="collapsed"),
        rrb.TimePanel(timeline="iteration", state="collapsed"),
    )

"""``record_setpoints``: the hold setpoint solve (:class:`twin.setpoints.SetpointResult`).

Built on :class:`~twin.record.setting.Setting` and the shared pieces, one tick per case on the
``case`` timeline (the static load first, then the roll's angles and vertices):

- the fixture turned by the case's roll angle in the world (gravity stays down), the load on
  the part, the forward twin's forces at the setpoints (coloured by cone use) in their cones;
- the arms as bodies, posed by the arm statics of those forces under the case's gravity,
  coloured by the set pressure against the supply; their pads (``pad_plate``, ``felt``)
  coloured by their **margin**: the cone use over the bound 1 / friction_safety on the cone-use
  ramp (green: far from the bound, red: at it);
- short labels (``clamp_4 9.0 kN``), the case's least margin on the binding case's labels;
- the series over the cases: the least cone margin (1 - cone use) and its bound, the largest
  pad displacement and the tolerance; the **binding case** marked (a point on both series, an
  entry in the log, ``binding`` on its labels);
- the set pressures (with the supply) as bars, the schedule's pressures per case when there is
  one;
- with a Monte Carlo: its samples as a scatter over mu and mass (``monte_carlo/<label>/held``
  green, ``.../failed`` red), the share held and its lower bound in the log.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import rerun as rr
import rerun.blueprint as rrb

from . import arms as arm_log
from . import blueprint, charts, colors, forces, paths, scene, series, textlog, world
from .setting import Setting
from .timeline import sequence_timeline
from .verdict import log_verdict, verdict
from .writer import open_recording

MONTE_CARLO = "monte_carlo"
BINDING_RGB = [250, 190, 40]
HELD_RGB, FAILED_RGB = [40, 175, 80], [220, 45, 45]


def margin_rgb(cone_use, bound: float) -> np.ndarray:
    """A pad's colour by its margin: cone use over the bound on the cone-use ramp, (..., 3)."""
    u = np.asarray(cone_use, dtype=float)
    return colors.cone_use_rgb((u / bound).ravel()).reshape(u.shape + (3,))


def _angles(result) -> np.ndarray:
    a = np.asarray(result.case_angles_deg, dtype=float)
    return np.where(np.isfinite(a), a, 0.0)


def _pressures(result) -> np.ndarray:
    """The set pressures of every case (C, N) [Pa]: constant, or the schedule's at its angle."""
    C, N = result.cone_use.shape
    if result.schedule_Pa is None:
        return np.broadcast_to(result.pressures_Pa, (C, N)).copy()
    from ..dynamics.feedforward import pressures_at

    return pressures_at(result, np.radians(_angles(result)))


def _layout(setting: Setting, scale: str, unit: str, with_mc: bool,
            headline: str) -> rrb.Blueprint:
    frame = setting.frame
    left = rrb.Vertical(
        blueprint.verdict_view(),
        rrb.Horizontal(*blueprint.views_3d(frame, setting.names, scale, headline=headline),
                       column_shares=[1, 1]),
        rrb.Horizontal(
            blueprint.bar_chart("pressure", "Set pressure per clamp [bar] (grey: up to the "
                                "supply)"),
            blueprint.bar_chart("normal_force", f"Normal force per clamp [{unit}] (colour: "
                                "cone use)")),
        row_shares=[1, 5, 2],
    )
    every = rr.TimeRange(start=rr.TimeRangeBoundary.infinite(),
                         end=rr.TimeRangeBoundary.infinite())
    axis = rrb.TimeAxis(link="Independent", view_range=every)
    right = [
        rrb.TimeSeriesView(origin=f"{paths.SIGNALS}/cone_margin", axis_x=axis,
                           name="Least cone margin per case (1 - cone use; bound dashed)"),
        rrb.TimeSeriesView(origin=f"{paths.SIGNALS}/displacement", axis_x=axis,
                           name="Largest pad displacement per case [mm] (tolerance)"),
    ]
    if with_mc:
        right.append(rrb.Spatial2DView(origin=MONTE_CARLO,
                                       name="Monte Carlo: held (green) and failed (red) over "
                                            "mu (x) and mass [t] (y)"))
    right.append(rrb.Tabs(rrb.TextLogView(origin=paths.LOG, name="Log"),
                          rrb.TextDocumentView(origin=paths.INFO, name="Scenario")))
    return rrb.Blueprint(
        rrb.Horizontal(left, rrb.Vertical(*right), column_shares=[5, 2]),
        rrb.BlueprintPanel(state="collapsed"),
        rrb.SelectionPanel(state="collapsed"),
        rrb.TimePanel(timeline="case", state="collapsed"),
    )


def _log_monte_carlo(rec, runs) -> list[str]:
    """Each run's samples over (mu, mass [t]): held and failed as two point sets."""
    lines = []
    for run in runs:
        t = run.table
        label = run.label or "pressures"
        mass = t["mass_kg"].to_numpy(dtype=float)
        mass = np.where(np.isfinite(mass), mass, 0.0) / 1e3
        xy = np.column_stack([t["mu"].to_numpy(dtype=float), mass])
        held = t["held"].to_numpy(dtype=bool)
        # a dot 1.5 % of the mu range wide (mu spans about 0.1, the mass about 0.2 t)
        size = 0.015 * max(float(np.ptp(xy[:, 0])), 1e-3)
        base = f"{MONTE_CARLO}/{paths.entity_names([label])[0]}"
        for name, mask, rgb in (("held", held, HELD_RGB), ("failed", ~held, FAILED_RGB)):
            rec.log(f"{base}/{name}", rr.Points2D(xy[mask], colors=[rgb], radii=size),
                    rr.AnyValues(samples=t["sample"].to_numpy()[mask]), static=True,
                    strict=True)
        lines.append(f"Monte Carlo ({label}): {run.held} of {run.samples} held "
                     f"({100 * run.held_share:.2f} %, at least {100 * run.held_share_lower_95:.2f}"
                     f" % with 95 % confidence), seed {run.seed}")
    return lines


def record_setpoints(path, result, monte_carlo=()) -> Path:
    """Write the recording of a hold setpoint solve to ``path`` (``.rrd``), safely.

    Args:
        path: Target file; replaced only by a complete recording.
        result: A :class:`twin.setpoints.SetpointResult` with pressures.
        monte_carlo: :class:`twin.setpoints.montecarlo.MonteCarloResult` runs to scatter.

    Returns:
        The path written.
    """
    from ..arm import FixtureArms
    from ..errors import RecordingInputError

    if result.forces_N is None:
        raise RecordingInputError("result", "no setpoints to record: " + result.message)
    runs = [monte_carlo] if hasattr(monte_carlo, "table") else list(monte_carlo)
    scenario = result.scenario
    problem = scenario.problem()
    arms = FixtureArms.from_scenario(scenario)
    s = result.extra.get("setup")
    gravity = (s.cases.gravity_mps2 if s is not None
               else np.broadcast_to(arms.default_gravity_mps2, (len(result.case_names), 3)))
    wrench = s.cases.wrench_N if s is not None else None
    C = len(result.case_names)
    batch = arms.statics_batch(result.forces_N, np.asarray(gravity, dtype=float))
    pressures = _pressures(result)
    bound = 1.0 / result.friction_safety
    pads = margin_rgb(result.cone_use, bound)
    supply = arms.arrays.supply_Pa
    poses = [arm_log.Pose(batch.q[k], pressures[k], supply,
                          dict.fromkeys(arm_log.PAD_BODIES, pads[k])) for k in range(C)]
    setting = Setting(scenario, problem, arms, poses[result.static_index])
    names, unit = setting.names, scenario.force_unit
    scale = forces.Scale.for_forces(result.forces_N.reshape(-1, 3), setting.radius)
    found = verdict("setpoints", result, pressures, supply)
    layout = _layout(setting, forces.scale_text(scale, unit), unit, bool(runs), found.title())
    line = sequence_timeline("case", np.arange(C), C)
    index = line.column()
    binding = (result.case_names.index(result.binding_case)
               if result.binding_case in result.case_names else None)
    margins, shown = result.cone_margins, result.displacements_m
    normal = np.einsum("mk,cmk->cm", problem.frames.normals, result.forces_N)
    notes = np.full((C, len(names)), "", dtype=object)
    if binding is not None:
        notes[binding] = "binding"
    title = f"{scenario.name}: hold setpoints ({found.headline})"
    with open_recording(path, name=title, blueprint=layout,
                        application_id=blueprint.application_id(scenario.name, "setpoints")
                        ) as rec:
        log_verdict(rec, found)
        setting.log_world(rec, rotate=False)
        world.log_roll(rec, index, setting.gravity, _angles(result))
        scene.log_fixture(rec, scenario, problem, names, setting.reach, cones_later=True)
        if wrench is not None:
            forces.log_load(rec, scenario, wrench, index)
        arm_log.log_sequence(rec, index, setting.bodies, poses)
        scene.log_cone_colours(rec, index, names, result.cone_use)
        forces.log_force_sequence(rec, index, problem, names, result.forces_N, result.cone_use,
                                  scale)
        scene.log_label_sequence(rec, index, problem, names, normal, unit, setting.label_reach,
                                 {"set_pressure_Pa": pressures, "cone_use": result.cone_use,
                                  "displacement_m": result.pad_displacement_m}, notes)
        forces.log_legend(rec, scenario, scale, setting.legend_at())
        charts.log_supply(rec, names, supply)
        charts.log_bar_sequence(rec, line, "pressure", names,
                                [charts.pressure_bars(pressures[k], supply) for k in range(C)])
        charts.log_bar_sequence(rec, line, "normal_force", names, [
            charts.force_bars(normal[k], result.cone_use[k], unit) for k in range(C)])
        grey = [235, 235, 235]
        series.send_series(rec, f"{paths.SIGNALS}/cone_margin/least", [index], margins,
                           "least cone margin [-]", [90, 140, 200])
        series.send_series(rec, f"{paths.SIGNALS}/cone_margin/bound", [index],
                           np.full(C, 1.0 - bound), "bound 1 - 1/s [-]", grey, width=1.0)
        series.send_series(rec, f"{paths.SIGNALS}/displacement/largest", [index], 1e3 * shown,
                           "largest pad displacement [mm]", [90, 140, 200])
        series.send_series(rec, f"{paths.SIGNALS}/displacement/tolerance", [index],
                           np.full(C, 1e3 * result.position_tolerance_m), "tolerance [mm]",
                           grey, width=1.0)
        entries, levels, ticks = [" ".join(result.lines())], ["INFO"], [0]
        if binding is not None:
            for kind, value in (("cone_margin", margins[binding]),
                                ("displacement", 1e3 * shown[binding])):
                rec.log(f"{paths.SIGNALS}/{kind}/binding",
                        rr.SeriesPoints(names="binding case", colors=[BINDING_RGB],
                                        markers="diamond", marker_sizes=6.0),
                        static=True, strict=True)
                rec.send_columns(f"{paths.SIGNALS}/{kind}/binding",
                                 indexes=[rr.TimeColumn("case", sequence=[binding])],
                                 columns=rr.Scalars.columns(scalars=[value]), strict=True)
            entries.append(f"binding case {result.case_names[binding]!r} "
                           f"({result.binding_constraint}): least cone margin "
                           f"{margins[binding]:.4f}, largest displacement "
                           f"{1e3 * shown[binding]:.3f} mm")
            levels.append("WARN")
            ticks.append(binding)
        mc_lines = _log_monte_carlo(rec, runs)
        entries += mc_lines
        levels += ["INFO"] * len(mc_lines)
        ticks += [0] * len(mc_lines)
        textlog.send_entries(rec, rr.TimeColumn("case", sequence=np.array(ticks)), levels,
                             entries)
        case_list = "; ".join(f"{k}: {n}" for k, n in enumerate(result.case_names[:200]))
        textlog.log_info(rec, scenario, [
            *result.lines(), *mc_lines,
            ("one tick per case on the case timeline (" + case_list
             + ("; ..." if C > 200 else "") + "); pads coloured by their margin (cone use over "
             f"the bound {bound:.3f}: green far, red at it); arrows: the forward twin's forces "
             "at the setpoints, coloured by cone use"),
            f"gravity: {setting.gravity_source}",
        ])
    return Path(path)

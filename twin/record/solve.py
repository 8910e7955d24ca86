"""``record_solve``: one solve (or one infeasible load) as one recording.

What the file holds (entity paths in :mod:`twin.record.paths`), all static but the iterates:
the world with gravity (:mod:`~twin.record.world`), the part, its section, the ring, the
contact frames and friction cones, the arms as bodies posed by the arm statics and coloured by
pressure against the supply, the optimal forces (coloured by cone use) and the start forces,
short labels, the force scale, the load; the bar charts of pressures and normal forces and the
clamp table; on the ``iteration`` timeline the objective and the normal forces of the upper and
lower clamps, the iterate's arrows (at most ``MAX_ITERATE_ROWS`` iterations, log-spaced) and
the text log; a blueprint of its own. For an infeasible load the forces are absent, the arms
carry no clamp force, and the text log says why.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import rerun as rr

from ..errors import RecordingInputError
from ..progress import Stages
from . import arms as arm_log
from . import blueprint, charts, forces, scene, series, textlog
from . import part as part_log
from .setting import Setting, gravity_note
from .verdict import log_verdict, verdict
from .writer import open_recording

MAX_ITERATE_ROWS = 300
"""Iterations drawn as moving arrows; the series keep every iteration."""


def iterate_rows(count: int, limit: int = MAX_ITERATE_ROWS) -> np.ndarray:
    """Iterations 0..count-1 to draw: all if few, else log-spaced with the first and the last."""
    if count <= limit:
        return np.arange(count)
    spaced = np.rint(np.geomspace(1, count - 1, limit - 1)).astype(np.int64)
    return np.unique(np.concatenate([[0], spaced]))


def check_result(scenario, result) -> None:
    if result.problem.count != scenario.count:
        raise RecordingInputError(
            "result", f"has {result.problem.count} clamps, the scenario {scenario.count}"
        )
    history = np.asarray(result.history.x)
    if not (
        np.all(np.isfinite(result.x))
        and np.all(np.isfinite(history))
        and np.all(np.isfinite(result.history.objective))
    ):
        raise RecordingInputError("result", "holds NaN or inf forces or objective values")


def _pose(outcome, count: int):
    """The statics (at zero clamp force when the load is infeasible), or None without arms."""
    if outcome.arms is None:
        return None
    if outcome.statics is not None:
        return outcome.statics
    forces_N = outcome.result.forces_N if outcome.result is not None else np.zeros((count, 3))
    return outcome.arms.statics(forces_N, gravity_mps2=outcome.gravity_mps2)


def _log_result(rec, setting: Setting, result, statics, scale: forces.Scale) -> None:
    problem, names, unit = setting.problem, setting.names, result.force_unit
    start = problem.to_object_frame(result.start_x)
    history = problem.to_object_frame(np.asarray(result.history.x))
    forces.log_forces(rec, problem, names, result.forces_N, scale, cone_use=result.cone_use)
    forces.log_forces(rec, problem, names, start, scale, "start_force", forces.START_RGB)
    scene.log_labels(rec, problem, names, result.normal_forces_N, unit, setting.label_reach,
                     charts.clamp_details(result, statics))
    forces.log_legend(rec, setting.scenario, scale, setting.legend_at())
    rows = iterate_rows(len(result.history.x))
    forces.log_iterates(rec, rr.TimeColumn("iteration", sequence=rows), problem, names,
                        history[rows], scale)
    if statics is not None:
        charts.log_supply(rec, names, statics.supply_pressure_Pa)
        charts.log_bars(rec, "pressure", names,
                        charts.pressure_bars(statics.pressure_Pa, statics.supply_pressure_Pa))
    bars = charts.force_bars(result.normal_forces_N, result.cone_use, unit)
    charts.log_bars(rec, "normal_force", names, bars)
    charts.log_lost(rec, "normal_force", names, max(v for v, _ in bars))
    charts.log_table(rec, charts.clamp_table(setting.scenario, result, statics))
    series.log_iterations(rec, result, names, setting.groups)


def record_solve(path, outcome) -> Path:
    """Write the recording of one load case to ``path`` (``.rrd``), safely.

    Args:
        path: Target file; replaced only by a complete recording.
        outcome: A :class:`twin.pipeline.Outcome`: the scenario, its result (or why the
            load is infeasible), and when the arms ran, the arm model and statics
            (they pose the arms and give the pressures).

    Returns:
        The path written.
    """
    scenario, result, infeasible = outcome.scenario, outcome.result, outcome.infeasible
    if (result is None) == (infeasible is None):
        raise RecordingInputError(
            "result", "give either a result or an infeasible load, not both or neither"
        )
    if result is not None:
        check_result(scenario, result)
        problem = result.problem
    else:
        problem = scenario.problem(wrench_N=infeasible.wrench_N)
    statics = _pose(outcome, scenario.count)
    setting = Setting(scenario, problem, outcome.arms, statics)
    note = gravity_note(setting, outcome.gravity_mps2 if statics is not None else None)
    found = verdict("solve", outcome, note)
    if result is None:
        kind, title = "infeasible", f"{scenario.name}: infeasible load"
        layout = blueprint.infeasible_blueprint(setting.frame, setting.names, found.title())
    else:
        kind = f"solve {result.method}"
        title = f"{scenario.name}: {result.method} from the {result.init} start"
        scale = forces.Scale.for_forces(result.forces_N, setting.radius)  # start may be longer
        layout = blueprint.run_blueprint(
            "iteration", result.force_unit, statics is not None, setting.frame, setting.names,
            forces.scale_text(scale, result.force_unit), found.title(),
        )
    part = getattr(outcome, "part", None)
    factor = None
    if part is not None and result is not None:
        factor = part_log.exaggeration(part, result.forces_N, np.radians(scenario.angles_deg),
                                       scenario.part.radius_m)
        if factor is not None:
            title += f"; wall distortion drawn x{factor:.0f}"
    app = blueprint.application_id(scenario.name, kind)
    with open_recording(path, name=f"{title}: {found.headline}", blueprint=layout,
                        application_id=app) as rec, Stages(f"recording {Path(path).name}",
                                                           4) as stage:
        stage("the fixture")
        log_verdict(rec, found)
        setting.log_world(rec)
        scene.log_fixture(rec, scenario, problem, setting.names, setting.reach,
                          None if result is None else result.cone_use)
        forces.log_load(rec, scenario, problem.wrench_N)
        stage("the arms")
        if statics is not None:
            arm_log.log_static(rec, setting.bodies, statics)
        lines = [f"gravity: {setting.gravity_source}"] + ([note] if note else [])
        if result is None:
            scene.log_labels(rec, problem, setting.names, None, scenario.force_unit,
                             setting.label_reach)
            textlog.log_infeasible(rec, infeasible, scenario.force_unit)
            textlog.log_info(rec, scenario, [
                textlog.infeasible_text(infeasible, scenario.force_unit),
                "arms at zero clamp force" if statics is not None else "no arm model given",
                *lines,
            ])
            return Path(path)
        stage("the forces and the iterations")
        _log_result(rec, setting, result, statics, scale)
        if part is not None:  # the felt patch and the wall (issue 23)
            if part.patch is not None:
                part_log.log_patches(rec, scenario, setting.names, part)
            if factor is not None:
                part_log.log_deformed_wall(rec, scenario, part, result.forces_N, factor)
        stage("the log")
        textlog.log_solve(rec, result, statics, extra=[note] if note else [])
        textlog.log_info(rec, scenario, [
            f"{result.method} from the {result.init} start: {result.message}",
            (
                "arrows: optimal forces coloured by cone use (green 0 %, yellow 50 %, orange on "
                "the cone), to the scale of the legend; cyan: the iterate (iteration timeline); "
                "start forces hidden"
            ),
            textlog.pressure_note(statics),
            *lines,
        ])
    return Path(path)

"""``record_sequence``: a sequence of load cases (a study, a co-simulation, a rolling angle).

One row per load case on the sequence's timeline (see :mod:`twin.record.timeline`), and only
for what changes (:mod:`twin.record.moving`): the force arrows and their exact ``force_N``,
the cones' and arms' colours, the labels, the load, the arm poses (so scrubbing moves the
arms), the bar charts and the clamp table, the series of objective, iterations, normal forces
and pressures. With ``roll_deg`` the whole fixture turns about X0 in the world, gravity stays
down. A load case given as an ``InfeasibleLoad`` clears its arrows and labels, adds no series
value, keeps the arms where they were and gets an ERROR entry in the text log saying why.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ..errors import InfeasibleLoad, RecordingInputError
from ..pipeline import Outcome
from ..progress import Stages
from ..units import force_scale as unit_scale
from . import arms as arm_log
from . import blueprint, charts, forces, scene, series, textlog, world
from .setting import Setting
from .solve import check_result
from .timeline import SequenceTimeline, sequence_timeline
from .verdict import log_verdict, verdict
from .writer import open_recording


def _checked(outcomes) -> tuple[list, np.ndarray]:
    """(ForceResult or InfeasibleLoad per case, solved mask (K,)); one fixture for all."""
    outcomes = list(outcomes)
    if not outcomes:
        raise RecordingInputError("outcomes", "a sequence needs at least one load case")
    results, first = [], None
    for k, o in enumerate(outcomes):
        if not isinstance(o, Outcome):
            raise RecordingInputError(
                f"outcomes[{k}]", f"must be a twin.pipeline.Outcome, not {type(o).__name__}"
            )
        r = o.result if o.result is not None else o.infeasible
        if not isinstance(r, InfeasibleLoad):
            check_result(outcomes[0].scenario, r)
            first = r if first is None else first
            if not np.allclose(r.problem.frames.positions, first.problem.frames.positions,
                               atol=1e-12):
                raise RecordingInputError(
                    f"outcomes[{k}]",
                    "has other contact points than the first solved load case: a sequence "
                    "shares one fixture",
                )
        results.append(r)
    return results, np.array([not isinstance(r, InfeasibleLoad) for r in results])


def _rows(results, solved, get, shape) -> np.ndarray:
    """get(result) per solved case, NaN rows for the others, (K, *shape)."""
    out = np.full((len(results), *shape), np.nan)
    for k, (r, ok) in enumerate(zip(results, solved)):
        if ok:
            out[k] = get(r)
    return out


def _log_per_case(rec, line: SequenceTimeline, setting: Setting, results, solved, statics):
    """Bar charts and the clamp table at every tick (Rerun takes no columns of them)."""
    names, unit = setting.names, setting.scenario.force_unit
    if statics is not None:
        charts.log_supply(rec, names, statics[0].supply_pressure_Pa)
        charts.log_bar_sequence(rec, line, "pressure", names, [
            charts.pressure_bars(s.pressure_Pa, s.supply_pressure_Pa) if ok else None
            for s, ok in zip(statics, solved)
        ])
    charts.log_bar_sequence(rec, line, "normal_force", names, [
        charts.force_bars(r.normal_forces_N, r.cone_use, unit) if ok else None
        for r, ok in zip(results, solved)
    ])
    largest = max((float(np.max(r.normal_forces_N)) for r, ok in zip(results, solved) if ok),
                  default=1.0)
    charts.log_lost(rec, "normal_force", names, largest / unit_scale(unit))
    texts = []
    for k, (r, ok) in enumerate(zip(results, solved)):
        head = f"**{line.step_label(k)}" + (": infeasible** (see the log)" if not ok else "**")
        body = "" if not ok else charts.clamp_table(
            setting.scenario, r, None if statics is None else statics[k])
        texts.append(f"{head}\n\n{body}")
    charts.log_table_sequence(rec, line, texts)


def _details(results, solved, statics) -> dict[str, np.ndarray]:
    """Per-clamp numbers per load case (K, N), NaN rows where a case has no forces."""
    rows = [charts.clamp_details(r, None if statics is None else statics[k]) if ok else None
            for k, (r, ok) in enumerate(zip(results, solved))]
    first = next(d for d in rows if d is not None)
    return {key: np.array([np.full_like(v, np.nan) if d is None else d[key] for d in rows])
            for key, v in first.items()}


def record_sequence(path, timeline_name: str, timeline_values, outcomes, roll_deg=None) -> Path:
    """Write the recording of a sequence of load cases to ``path`` (``.rrd``), safely.

    Args:
        path: Target file; replaced only by a complete recording.
        timeline_name: ``"time"`` [s], ``"angle"`` [deg] or the name of an integer step.
        timeline_values: One value per load case, strictly increasing, (K,).
        outcomes: One :class:`twin.pipeline.Outcome` per load case, all on one fixture
            (an infeasible one marks a case without forces); their arm statics, when the
            arms ran, pose the arms at every case.
        roll_deg: The ring's roll angle per load case [deg], (K,), or None: the fixture turns
            by it about X0 in the world (gravity, the scenario's at 0 deg, stays down).

    Returns:
        The path written.
    """
    results, solved = _checked(outcomes)
    outcomes = list(outcomes)
    scenario = outcomes[0].scenario
    count = len(results)
    line = sequence_timeline(timeline_name, timeline_values, count)
    if roll_deg is not None and np.asarray(roll_deg, dtype=float).shape != (count,):
        raise RecordingInputError("roll_deg", f"needs one angle per load case ({count})")
    problem = next((r.problem for r, ok in zip(results, solved) if ok), None)
    problem = scenario.problem() if problem is None else problem
    statics = arm_log.sequence_statics(outcomes)
    setting = Setting(scenario, problem, outcomes[0].arms if statics else None,
                      statics[0] if statics else None)
    ok = [r for r, s in zip(results, solved) if s]
    unit = scenario.force_unit
    scale = forces.Scale.for_forces(np.array([r.forces_N for r in ok]).reshape(-1, 3)
                                    if ok else np.zeros((1, 3)), setting.radius)
    found = verdict("sequence", outcomes, solved, statics, f"'{line.given}'")
    layout = blueprint.run_blueprint(line.name, unit, statics is not None, setting.frame,
                                     setting.names, forces.scale_text(scale, unit), found.title())
    kind = f"sequence {line.given}" + (" roll" if roll_deg is not None else "")
    index = line.column()
    with open_recording(
        path, name=f"{scenario.name}: {count} load cases over {line.given}: {found.headline}",
        blueprint=layout, application_id=blueprint.application_id(scenario.name, kind),
    ) as rec, Stages(f"recording {Path(path).name}", 4) as stage:
        stage("the fixture")
        log_verdict(rec, found)
        setting.log_world(rec, rotate=roll_deg is None)
        if roll_deg is not None:
            world.log_roll(rec, index, setting.gravity, roll_deg)
        scene.log_fixture(rec, scenario, problem, setting.names, setting.reach,
                          cones_later=bool(ok))
        forces.log_load(rec, scenario, [r.problem.wrench_N if s else r.wrench_N
                                        for r, s in zip(results, solved)], index)
        stage("the arms")
        if statics is not None:
            arm_log.log_sequence(rec, index, setting.bodies, statics)
        levels, texts = zip(*(
            textlog.case_entry(line.step_label(k), r, unit, None if statics is None else statics[k])
            for k, r in enumerate(results)
        ))
        textlog.send_entries(rec, index, levels, texts)
        rolls = "; the fixture rolls about X0 with the angle" if roll_deg is not None else ""
        textlog.log_info(rec, scenario, [
            f"{count} load cases over '{line.given}' (timeline '{line.name}'), "
            + f"{len(ok)} solved, {count - len(ok)} infeasible",
            textlog.pressure_note(statics),
            f"gravity: {setting.gravity_source}{rolls}",
        ])
        if not ok:
            return Path(path)
        stage("the forces and the labels")
        n = len(setting.names)
        use = _rows(results, solved, lambda r: r.cone_use, (n,))
        scene.log_cone_colours(rec, index, setting.names, use)
        forces.log_force_sequence(rec, index, problem, setting.names,
                                  _rows(results, solved, lambda r: r.forces_N, (n, 3)),
                                  use, scale)
        scene.log_label_sequence(rec, index, problem, setting.names,
                                 _rows(results, solved, lambda r: r.normal_forces_N, (n,)),
                                 unit, setting.label_reach, _details(results, solved, statics))
        forces.log_legend(rec, scenario, scale, setting.legend_at())
        stage("the bars, the tables and the series")
        _log_per_case(rec, line, setting, results, solved, statics)
        pressure = None if statics is None else np.array(
            [s.pressure_Pa for s, k in zip(statics, solved) if k], dtype=float)
        series.log_sequence(rec, [line.column(solved)], ok, setting.names, setting.groups,
                            pressure, unit)
    return Path(path)

"""``record_roll``: a closed-loop roll (:class:`twin.dynamics.RollResult`) as one recording.

Built like a rolling sequence on :class:`~twin.record.setting.Setting`, on the ``time``
timeline (one tick per sample of the roll):

- the fixture turns with the part in the world, R_WB(theta) = R_WB(0) R_x(theta)
  (:func:`twin.record.world.log_roll`), gravity stays down; the load on the part turns with it;
- at :data:`MAX_DRAWN` samples at most (evenly spaced, with the first slip): the delivered
  forces (coloured by cone use, cleared once the part is lost), the cones' colours, the load,
  short labels outside the arms (``clamp_7 14.4 kN``, ``slipped`` once the pad has slid past
  the tolerance) with the exact numbers;
- the arms as bodies at :data:`MAX_POSES` samples at most (chosen the same way):
  posed by the arm statics of the delivered forces under the gravity of that sample, coloured
  by the chamber pressure against the supply, their pads grey, magenta once they have
  slipped;
  the bar charts of chamber pressures (with the supply) and delivered normal forces at the
  same times;
- the series over the whole roll: per clamp the target and delivered normal force [N], the
  chamber pressure [Pa], the slip [mm] (with the tolerance), and the least slip margin over
  the pads (1 - cone use; -1 where the part is lost), each series named by its clamp; the
  verdict (:mod:`twin.record.verdict`: slips or not, within the supply or over it) in the
  first view and the main view's title; the text log says when and where the first pad
  slipped.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import rerun as rr

from ..progress import Stages
from . import arms as arm_log
from . import blueprint, charts, colors, forces, paths, scene, series, textlog, world
from .setting import Setting
from .timeline import sequence_timeline
from .verdict import log_verdict, verdict
from .writer import open_recording

MAX_DRAWN = 300
"""Samples at which the forces, cones, labels and load are drawn (the series keep all)."""
MAX_POSES = 80
"""Samples at which the arms are posed and the bars drawn (the file stays small)."""


def sample_rows(count: int, limit: int, first_slip: int | None = None) -> np.ndarray:
    """Sample indices to draw: all if few, else ``limit`` evenly spaced ones with the first and
    the last sample, and the first slip."""
    rows = np.arange(count) if count <= limit else np.rint(np.linspace(0, count - 1, limit))
    extra = [] if first_slip is None else [first_slip]
    return np.unique(np.concatenate([rows, extra]).astype(np.int64))


def held_forces(forces_N: np.ndarray) -> np.ndarray:
    """Forces (K, N, 3) [N] with every sample where the part is lost (NaN) holding the last
    forces before it (zero before any)."""
    out = np.nan_to_num(np.asarray(forces_N, dtype=float)).copy()
    lost = np.isnan(np.asarray(forces_N)[:, 0, 0])
    for k in np.flatnonzero(lost):
        out[k] = out[k - 1] if k else 0.0
    return out


def roll_poses(result, arms, rows: np.ndarray, slipped: np.ndarray) -> list[arm_log.Pose]:
    """The arms at samples ``rows``: the statics of the delivered forces under that sample's
    gravity (vectorised), coloured by the chamber pressure, the pads by ``slipped`` (K, N)."""
    s = result.series
    batch = arms.statics_batch(held_forces(s["forces_N"])[rows], s["gravity_mps2"][rows])
    supply = supply_Pa(result, arms)
    return [arm_log.Pose(batch.q[j], s["pressure_Pa"][k], supply,
                         dict.fromkeys(arm_log.PAD_BODIES, colors.stick_slip_rgb(slipped[k])))
            for j, k in enumerate(rows)]


def supply_Pa(result, arms) -> np.ndarray:
    """Each clamp's supply [Pa] (gauge), as the roll had it."""
    from ..dynamics.roll import supply_gauge_Pa

    return supply_gauge_Pa(arms.arrays, result.pneumatics)


def slipped_rows(result) -> np.ndarray:
    """(K, N): the pad has slid past the tolerance at or before the sample (lost: all)."""
    slip = np.nan_to_num(result.series["slip_m"], nan=np.inf)
    return np.maximum.accumulate(slip > result.pneumatics.slip_tolerance_m, axis=0)


def _log_series(rec, index, setting: Setting, result) -> None:
    s, names = result.series, setting.names
    for i, name in enumerate(names):
        rgb = series.color(i)
        series.send_series(rec, f"{paths.SIGNALS}/normal_force/{name}/target", index,
                           s["target_N"][:, i], f"{name} target", rgb, width=1.0)
        series.send_series(rec, f"{paths.SIGNALS}/normal_force/{name}/delivered", index,
                           s["normal_N"][:, i], name, rgb, width=2.5)
        series.send_series(rec, f"{paths.SIGNALS}/pressure/{name}", index,
                           s["pressure_Pa"][:, i], name, rgb)
        series.send_series(rec, f"{paths.SIGNALS}/slip/{name}", index,
                           1e3 * np.nan_to_num(s["slip_m"][:, i]), name, rgb)
    tolerance = np.full(len(s["time_s"]), 1e3 * result.pneumatics.slip_tolerance_m)
    series.send_series(rec, f"{paths.SIGNALS}/slip/tolerance", index, tolerance,
                       "slip tolerance [mm]", [235, 235, 235], width=1.0)
    margin = least_margin(s["cone_use"])
    series.send_series(rec, f"{paths.SIGNALS}/slip_margin", index, margin,
                       "least slip margin [-]", [235, 235, 235])


def least_margin(cone_use: np.ndarray) -> np.ndarray:
    """Least 1 - cone use over the pads per sample, (K,); -1 where the part is lost (NaN)."""
    use = np.asarray(cone_use, dtype=float)
    lost = np.all(np.isnan(use), axis=1)
    margin = 1.0 - np.max(np.where(np.isnan(use), -np.inf, use), axis=1)
    return np.where(lost, -1.0, margin)


def record_roll(path, result) -> Path:
    """Write the recording of a roll to ``path`` (``.rrd``), safely.

    Args:
        path: Target file; replaced only by a complete recording.
        result: A :class:`twin.dynamics.RollResult` (``twin.roll``).

    Returns:
        The path written.
    """
    from ..arm import FixtureArms

    scenario = result.scenario
    problem = scenario.problem()
    s = result.series
    t = s["time_s"]
    count = len(t)
    index = rr.TimeColumn("time", duration=t)
    arms = FixtureArms.from_scenario(scenario)
    slipped = slipped_rows(result)
    first = None if result.first_slip_time_s is None else int(
        np.searchsorted(t, result.first_slip_time_s))
    rows = sample_rows(count, MAX_POSES, first)
    drawn = sample_rows(count, MAX_DRAWN, first)
    poses = roll_poses(result, arms, rows, slipped)
    setting = Setting(scenario, problem, arms, poses[0])
    names, unit = setting.names, scenario.force_unit
    delivered = np.asarray(s["forces_N"], dtype=float)
    use = np.asarray(s["cone_use"], dtype=float)
    scale = forces.Scale.for_forces(np.nan_to_num(delivered).reshape(-1, 3), setting.radius)
    supply = supply_Pa(result, arms)
    found = verdict("roll", result, supply)
    layout = blueprint.roll_blueprint(setting.frame, names, forces.scale_text(scale, unit), unit,
                                      found.title())
    title = f"{scenario.name}: roll by {result.motion.turn_deg:g} deg: {found.headline}"
    lines = result.lines()
    with open_recording(path, name=title, blueprint=layout,
                        application_id=blueprint.application_id(scenario.name, "roll")) as rec, \
            Stages(f"recording {Path(path).name}", 4) as stage:
        stage("the fixture turning")
        log_verdict(rec, found)
        setting.log_world(rec, rotate=False)
        world.log_roll(rec, index, setting.gravity, np.degrees(s["angle_rad"]))
        scene.log_fixture(rec, scenario, problem, names, setting.reach, cones_later=True)
        at = rr.TimeColumn("time", duration=t[drawn])
        forces.log_load(rec, scenario, s["wrench_N"][drawn], at)
        stage("the arms")
        arm_log.log_sequence(rec, rr.TimeColumn("time", duration=t[rows]), setting.bodies, poses)
        stage("the forces and the labels")
        scene.log_cone_colours(rec, at, names, use[drawn])
        forces.log_force_sequence(rec, at, problem, names, delivered[drawn], use[drawn], scale)
        scene.log_label_sequence(rec, at, problem, names, s["normal_N"][drawn], unit,
                                 setting.label_reach, {
                                     "target_normal_force_N": s["target_N"][drawn],
                                     "pressure_Pa": s["pressure_Pa"][drawn]},
                                 np.where(slipped[drawn], "slipped", ""))
        forces.log_legend(rec, scenario, scale, setting.legend_at())
        stage("the bars, the series and the log")
        line = sequence_timeline("time", t[rows], len(rows))
        charts.log_supply(rec, names, supply)
        charts.log_bar_sequence(rec, line, "pressure", names, [
            charts.pressure_bars(s["pressure_Pa"][k], supply) for k in rows])
        charts.log_bar_sequence(rec, line, "normal_force", names, [
            None if np.isnan(s["normal_N"][k, 0]) else
            charts.force_bars(s["normal_N"][k], use[k], unit) for k in rows])
        _log_series(rec, [index], setting, result)
        times, levels, texts = [0.0], ["INFO"], [" ".join(lines)]
        if result.slipped:
            times.append(result.first_slip_time_s)
            levels.append("ERROR")
            texts.append(f"SLIP: {result.first_slip_clamp} has slid more than "
                         f"{1e3 * result.pneumatics.slip_tolerance_m:g} mm at t = "
                         f"{result.first_slip_time_s:.3f} s")
        textlog.send_entries(rec, rr.TimeColumn("time", duration=np.array(times)), levels, texts)
        textlog.log_info(rec, scenario, [
            *lines,
            ("the fixture turns with the part in the world, gravity stays down; arrows: the "
             "delivered forces coloured by cone use; pads grey while they hold, magenta once "
             "slipped"),
            (f"arms posed by the statics of the delivered forces at {len(rows)} of the {count} "
             "samples, coloured by the chamber pressure against the supply"),
            f"gravity: {setting.gravity_source}",
        ])
    return Path(path)

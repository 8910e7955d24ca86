"""``record_hold``: the forward check at the set pressures (:class:`twin.forward.HoldResult`).

Built like a solve on :class:`~twin.record.setting.Setting`, all static (one state):

- the world with gravity, the part, ring, contact frames and cones (coloured by cone use);
- the arms as bodies, posed by the arm statics of the actual forces under the gravity the
  forward solve used, coloured by the set pressure against the supply; their pads
  (``pad_plate``, ``felt``) grey where the pad sticks, magenta where it slips;
- the actual forces (``fixture/<clamp>/force``, coloured by cone use) and the optimizer's
  targets (``fixture/<clamp>/target_force``, cyan) on one scale, its legend, the load;
- short labels outside the arms (``clamp_4 9.0 kN``, light grey: the pad sticks, light
  magenta: it slips), exact numbers on each label;
- the part displaced by the forward solve's rigid motion (u, theta), exaggerated by a round
  factor stated in the views' titles (``fixture/part_displaced``: the Transform3D of the
  exaggerated motion over the part's outline and section; exact ``translation_m``,
  ``rotation_rad``, ``exaggeration`` and the 4x4 ``placement`` beside);
- bar charts of the set pressures (with the supply), of the normal and tangential forces
  (actual and target side by side) and of the cone use (stick/slip colour); the clamp table;
- the verdict (:mod:`twin.record.verdict`: held or not, within the supply or over it) in the
  first view and the main view's title; the report lines in the text log (a ``step``
  timeline at 0).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import rerun as rr

from ..progress import Stages
from ..units import force_scale as unit_scale
from . import arms as arm_log
from . import blueprint, charts, colors, forces, geometry, paths, scene, textlog
from .setting import Setting, gravity_note
from .verdict import log_verdict, verdict
from .writer import open_recording

TARGET_RGB = forces.START_RGB
DISPLACED_RGB = list(colors.DISPLACED_RGB)
SHOWN_DISPLACEMENT_OF_R = 0.2
"""The largest pad displacement is drawn 8 to 20 % of the part radius long (a round factor)."""
DISPLACED = paths.DISPLACED
PAIR_OFFSET, PAIR_WIDTH = 0.2, 0.38
"""Two bars per clamp (actual, target): each shifted by -+PAIR_OFFSET, PAIR_WIDTH wide."""


def exaggeration(largest_m: float, radius_m: float) -> float:
    """A round factor ({1, 2, 5} x 10^k, >= 1) drawing the largest displacement 8 to 20 % of the
    radius long."""
    if not largest_m > 0:
        return 1.0
    return max(geometry.nice_floor(SHOWN_DISPLACEMENT_OF_R * radius_m / largest_m), 1.0)


def rigid_motion(translation_m, rotation_rad, factor: float) -> np.ndarray:
    """The part's rigid motion (u, theta) scaled by ``factor`` as a 4x4 transform: x -> R x +
    factor u, R the exact rotation of angle factor |theta| about theta (Rodrigues)."""
    theta = factor * np.asarray(rotation_rad, dtype=float)
    angle = float(np.linalg.norm(theta))
    T = np.eye(4)
    if angle > 0:
        k = theta / angle
        K = np.array([[0, -k[2], k[1]], [k[2], 0, -k[0]], [-k[1], k[0], 0]])
        T[:3, :3] = np.eye(3) + np.sin(angle) * K + (1 - np.cos(angle)) * K @ K
    T[:3, 3] = factor * np.asarray(translation_m, dtype=float)
    return T


def pad_rgb(states) -> np.ndarray:
    """Stick/slip colour per pad (``"stick"`` or ``"slip"``), (N, 3) uint8."""
    return colors.stick_slip_rgb([s == "slip" for s in states])


def label_rgb(states) -> np.ndarray:
    """A label's colour: light grey where the pad sticks, light magenta where it slips,
    (N, 3)."""
    return np.rint(0.45 * pad_rgb(states) + 0.55 * 255).astype(np.uint8)


def hold_statics(result, arms):
    """The arm statics of the actual forces, under the gravity the forward solve used."""
    return arms.statics(result.forces_N, result.gravity_mps2)


def _log_displaced(rec, setting: Setting, result, factor: float) -> None:
    T = rigid_motion(result.translation_m, result.rotation_rad, factor)
    rec.log(DISPLACED, rr.Transform3D(translation=T[:3, 3], mat3x3=T[:3, :3]),
            rr.AnyValues(translation_m=result.translation_m, rotation_rad=result.rotation_rad,
                         exaggeration=factor, placement=T.ravel()),
            static=True, strict=True)
    radius, half = setting.radius, setting.length / 2
    rec.log(f"{DISPLACED}/outline",
            rr.LineStrips3D(geometry.outline_x(radius, -half, half, lines=4),
                            colors=[DISPLACED_RGB], radii=0.004 * radius),
            static=True, strict=True)
    axial = float(np.mean(setting.problem.frames.positions[:, 0]))
    rec.log(f"{DISPLACED}/section",
            rr.LineStrips3D([geometry.circle_x(radius, axial)],
                            colors=[DISPLACED_RGB], radii=0.006 * radius),
            static=True, strict=True)


def _target_parts(problem, targets_N) -> tuple[np.ndarray, np.ndarray]:
    """Normal and tangential parts of the target forces (N,) [N]."""
    x = problem.from_object_frame(targets_N) * problem.scale
    return x[:, 0], np.linalg.norm(x[:, 1:3], axis=1)


def _log_charts(rec, setting: Setting, result, statics) -> None:
    names, unit = setting.names, setting.scenario.force_unit
    s = unit_scale(unit)
    charts.log_supply(rec, names, statics.supply_pressure_Pa)
    charts.log_bars(rec, "pressure", names,
                    charts.pressure_bars(result.pressures_Pa, statics.supply_pressure_Pa))
    use_rgb = [b[1] for b in charts.force_bars(result.normal_forces_N, result.cone_use, unit)]
    charts.log_bars(rec, "cone_use", names,
                    [(100 * u, c) for u, c in zip(result.cone_use, pad_rgb(result.states))])
    pair = result.target_forces_N is not None
    actual = {"normal_force": result.normal_forces_N,
              "tangential_force": result.tangential_forces_N}
    target = dict(zip(actual, _target_parts(setting.problem, result.target_forces_N))) if pair \
        else {}
    for kind, values in actual.items():
        charts.log_bars(rec, kind, names, [(v / s, c) for v, c in zip(values, use_rgb)],
                        "actual", -PAIR_OFFSET if pair else 0.0,
                        PAIR_WIDTH if pair else charts.BAR_WIDTH)
        charts.log_lost(rec, kind, names, float(np.max(values)) / s)
        if pair:
            charts.log_bars(rec, kind, names, [(v / s, TARGET_RGB) for v in target[kind]],
                            "target", PAIR_OFFSET, PAIR_WIDTH)
    extra = {"state": list(result.states),
             "slip [mm]": [f"{1e3 * np.linalg.norm(x):.3f}" for x in result.slip_m]}
    if pair:
        extra[f"target Fn [{unit}]"] = [f"{v / s:.3f}" for v in target["normal_force"]]
        extra[f"target Ft [{unit}]"] = [f"{v / s:.3f}" for v in target["tangential_force"]]
    charts.log_table(rec, charts.clamp_table(setting.scenario, result, statics, extra=extra))


def record_hold(path, result, lines: list[str] | None = None) -> Path:
    """Write the recording of a forward check to ``path`` (``.rrd``), safely.

    Args:
        path: Target file; replaced only by a complete recording.
        result: A :class:`twin.forward.HoldResult` (``twin.hold``).
        lines: The report lines for the text log (default :func:`twin.forward.report.hold_lines`).

    Returns:
        The path written.
    """
    from ..arm import FixtureArms
    from ..forward.report import hold_lines

    scenario = result.scenario
    problem = scenario.problem()
    arms = FixtureArms.from_scenario(scenario)
    statics = hold_statics(result, arms)
    setting = Setting(scenario, problem, arms, statics)
    names, unit = setting.names, scenario.force_unit
    factor = exaggeration(result.pad_displacement_m, setting.radius)
    shown = [result.forces_N] + ([] if result.target_forces_N is None
                                 else [result.target_forces_N])
    scale = forces.Scale.for_forces(np.concatenate(shown), setting.radius)
    warn = gravity_note(setting, result.gravity_mps2)
    found = verdict("hold", result, statics.supply_pressure_Pa, warn)
    layout = blueprint.hold_blueprint(setting.frame, names, forces.scale_text(scale, unit), unit,
                                      factor, result.target_forces_N is not None, found.title())
    lines = hold_lines(result) if lines is None else lines
    note = (f"part displacement drawn x{factor:g} (largest at a pad "
            f"{1e3 * result.pad_displacement_m:.3f} mm); pads grey = stick, magenta = slip; "
            "arrows: actual forces coloured by cone use"
            + ("; cyan: the optimizer's targets" if result.target_forces_N is not None else "")
            + ("" if result.held else "; not held: the displacement is the forward solve's last "
               "iterate, the forces the limit state's"))
    entries = [note, *lines] + ([warn] if warn else [])
    with open_recording(path, name=f"{scenario.name}: forward check: {found.headline}",
                        blueprint=layout,
                        application_id=blueprint.application_id(scenario.name, "hold")) as rec, \
            Stages(f"recording {Path(path).name}", 1):
        log_verdict(rec, found)
        setting.log_world(rec)
        scene.log_fixture(rec, scenario, problem, names, setting.reach, result.cone_use)
        forces.log_load(rec, scenario, problem.wrench_N)
        pads = pad_rgb(result.states)
        arm_log.log_static(rec, setting.bodies, arm_log.Pose.of(
            statics, result.pressures_Pa, dict.fromkeys(arm_log.PAD_BODIES, pads)))
        _log_displaced(rec, setting, result, factor)
        forces.log_forces(rec, problem, names, result.forces_N, scale, cone_use=result.cone_use)
        if result.target_forces_N is not None:
            forces.log_forces(rec, problem, names, result.target_forces_N, scale, "target_force",
                              TARGET_RGB)
        forces.log_legend(rec, scenario, scale, setting.legend_at())
        details = charts.clamp_details(result, statics)
        details.update(set_pressure_Pa=result.pressures_Pa, state=list(result.states),
                       slip_m=result.slip_m)
        scene.log_labels(rec, problem, names, result.normal_forces_N, unit, setting.label_reach,
                         details, label_rgb(result.states))
        _log_charts(rec, setting, result, statics)
        level = "INFO" if result.held else "WARN"
        entries = [found.headline, *entries]
        textlog.send_entries(rec, rr.TimeColumn("step", sequence=np.zeros(len(entries), int)),
                             [level] * len(entries), entries)
        textlog.log_info(rec, scenario, [*entries, f"gravity: {setting.gravity_source}"])
    return Path(path)

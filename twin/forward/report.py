"""The printed report of a forward check (``twin hold``): a table per clamp and summary lines.

Forces in the scenario's force unit (kN for the shipped scenarios), pressures in bar (gauge),
displacements in mm and mrad, as an engineer reads them; the JSON keeps SI. No I/O here.
"""

from __future__ import annotations

import numpy as np

from ..report import format_table
from ..units import force_scale
from .result import HoldResult
from .system import Array

BAR = 1e5


def hold_table(r: HoldResult) -> str:
    """Per clamp: pressure, shown forces, cone use, stick/slip, slip, the swing's actual angle
    (and its stop); targets when compared."""
    unit = r.scenario.force_unit
    s = force_scale(unit)
    headers = ["clamp", "pressure [bar]", f"normal [{unit}]", f"tangential [{unit}]",
               "cone use [%]", "state", "slip [mm]", "swing [mrad]"]
    stop = np.zeros(r.count, int) if r.stop_state is None else np.asarray(r.stop_state)
    targets = r.target_forces_N
    compare = targets is not None
    if targets is not None:
        headers += [f"target normal [{unit}]", f"target tangential [{unit}]", "target cone use [%]"]
        problem = r.scenario.problem()
        z = problem.frames.normals
        target_n = np.einsum("mk,mk->m", targets, z)
        target_t = np.linalg.norm(targets - target_n[:, None] * z, axis=1)
    rows = []
    for i, name in enumerate(r.names):
        pressure = f"{r.pressures_Pa[i] / BAR:.3f}" + (" (return)" if r.chambers[i] == "return"
                                                     else "")
        if r.supply_Pa is not None and r.pressures_Pa[i] > r.supply_Pa[i]:
            pressure += " > supply"
        row = [name, pressure, f"{r.normal_forces_N[i] / s:.3f}",
               f"{r.tangential_forces_N[i] / s:.3f}",
               f"{100 * r.cone_use[i]:.1f}" if r.normal_forces_N[i] > 0 else "no contact",
               r.states[i],
               f"{1e3 * np.linalg.norm(r.slip_m[i]):.3f}",
               ("-" if r.joint_positions is None else f"{1e3 * r.joint_positions[i, 0]:.2f}")
               + {0: "", 1: " (stop)", -1: " (stop)", 2: " (lifted)", 3: " (off)"}[int(stop[i])]]
        if compare:
            row += [f"{target_n[i] / s:.3f}", f"{target_t[i] / s:.3f}",
                    f"{100 * target_t[i] / (problem.mu * target_n[i]):.1f}"]
        rows.append(row)
    return format_table(headers, rows)


def _vector(v: Array, scale: float, digits: int = 3) -> str:
    return "(" + ", ".join(f"{scale * x:+.{digits}f}" for x in v) + ")"


def _mode_line(r: HoldResult) -> str | None:
    m = r.slip_mode
    if m is None:
        return None
    pads = ", ".join(m.pads) if m.pads else "no pad"
    source = ("the collapse mode of the failing side" if r.failing_side else
              "the forward solve's own motion")
    if np.isfinite(m.rotation_rad_per_m):
        return (f"slip mode ({source}): {pads} slide; the part moves along "
                f"{_vector(m.translation_direction, 1.0)} and turns about "
                f"{_vector(m.rotation_axis, 1.0)} ({m.rotation_rad_per_m:.3g} mrad per mm)")
    return (f"slip mode ({source}): {pads} slide; the part turns about "
            f"{_vector(m.rotation_axis, 1.0)}")


def hold_lines(r: HoldResult) -> list[str]:
    """The summary under the table; every number with its unit. The first line is the
    verdict (:attr:`HoldResult.verdict_text`), then every further reason."""
    lines = [r.verdict_text] + [f"  also: {why}" for why in r.reasons[1:]]
    for name, pressure, supply in r.over_supply:
        lines.append(f"over supply: {name} is set to {pressure / BAR:.3f} bar, above its "
                     f"{supply / BAR:.3f} bar supply (the hardware cannot deliver it)")
    if r.lambda_max is not None or r.lambda_min is not None:
        lines.append(f"admissible interval: the pressures balance shares {r.interval_text} of "
                     "the load (statically admissible forces"
                     + ("; no load: any share or none" if r.zero_load else "")
                     + f"); held needs 1 inside with {100 * r.verdict_margin:g} % to spare")
    if r.equilibrium:
        lines.append(
            f"part displacement: translation {_vector(r.translation_m, 1e3)} mm, rotation "
            f"{_vector(r.rotation_rad, 1e3)} mrad (object frame); largest at a pad "
            f"{1e3 * r.pad_displacement_m:.3f} mm (tolerance {1e3 * r.position_tolerance_m:g} "
            "mm)")
        if not r.small_displacement:
            lines.append("warning: the displacement is beyond the small-displacement range of "
                         "the model ([forward] small_displacement_m): treat it as indicative")
        slipping = [n for n, st in zip(r.names, r.states) if st == "slip"]
        lines.append(f"pads slipping: {', '.join(slipping) if slipping else 'none'}; largest cone "
                     f"use {100 * r.cone_use.max():.1f} % ({r.names[int(np.argmax(r.cone_use))]})")
    if r.stop_state is not None and r.stop_torque_Nm is not None and r.equilibrium \
            and np.any(r.stop_state):
        taken = ", ".join(f"{r.names[i]} {r.stop_torque_Nm[i]:.1f} N m"
                          + (" (pad lifted off)" if r.stop_state[i] == 2 else "")
                          for i in np.flatnonzero(np.isin(r.stop_state, (1, -1, 2))))
        lines.append(f"end stops: the swing's stop takes {taken} (the swing is no longer a "
                     "force source there)")
    if not r.held:
        mode = _mode_line(r)
        if mode is not None:
            lines.append(mode)
        if r.pressure_scale_range is not None:
            lo, hi = r.pressure_scale_range
            # the range printed inside itself: its least rounded up, its largest down
            lo_text = f"{np.ceil(lo * 1e4 * (1 - 1e-12)) / 1e4:.4f}"
            top = (f"x{np.floor(hi * 1e4 * (1 + 1e-12)) / 1e4:.4f}" if np.isfinite(hi)
                   else "any larger factor")
            lines.append(f"pressure scale for the verdict margin: x{lo_text} to {top} on every "
                         f"pressure (peak {lo * r.pressures_Pa.max() / BAR:.3f} bar at the "
                         "least; statically: the forward check decides)")
        elif r.lambda_max is not None or r.lambda_min is not None:
            lines.append("pressure scale for the verdict margin: none (no common factor on "
                         "these pressures puts the load inside its admissible interval)")
    if r.forces_shown != "equilibrium":
        lines.append(f"forces shown: {r.forces_shown}")
    lines.append(f"checks: equilibrium residual {r.equilibrium_residual_N:.2e} N; arm statics of "
                 f"the shown forces give the set pressures to {r.pressure_residual:.1e} "
                 f"(relative{'; swings at a stop aside' if np.any(r.stop_state) else ''}); "
                 f"forward solve {1e3 * r.wall_time_s:.2f} ms, {r.iterations} "
                 "Newton steps")
    return lines

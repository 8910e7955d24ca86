r"""The hold setpoints baked into the native optimizer FMU (``objective_kind = 3``).

At build time (``twin fmu build``) the scenario's hold setpoints are solved
(:func:`.solve.solve_setpoints`: its ``[hold]`` cases, the roll's when it has a ``[motion]``
table) and tabulated over the roll angle: at each sampled angle theta_k the constant setpoints
and the forces the forward twin delivers at them under the nominal part's weight at rest (every
pad sticking, :mod:`.sticking`); one row when there is no roll. At run time the FMU reads the
roll angle off its gravity input, :math:`\theta = \varphi_0 - \varphi` with
:math:`\varphi = \mathrm{atan2}(g_z, g_y)` of ``gravity_dir`` and :math:`\varphi_0` the same of
the scenario's gravity (:math:`g(\theta) = R_x(-\theta) g_0`), and interpolates the table
linearly (periodic over a full turn): the pressure outputs are the setpoints, the force outputs
the forward twin's forces there. The inertial inputs and the wrench inputs do not change them
(the setpoints are designed for the roll's peak rate and acceleration already).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class HoldTable:
    """The baked setpoints.

    Attributes:
        angles_rad: theta_k (K,) [rad], increasing.
        pressures_Pa: Set pressures at each angle (K, N) [Pa].
        forces_N: The forward twin's forces there, object frame (K, N, 3) [N].
        g0_mps2: The scenario's gravity at theta = 0, object frame (3,) (zeros: none).
        periodic: The angles cover a full turn (interpolate across 360 deg).
        feasible: The setpoints hold every case within the supply.
        message: The solve's message.
    """

    angles_rad: np.ndarray
    pressures_Pa: np.ndarray
    forces_N: np.ndarray
    g0_mps2: np.ndarray
    periodic: bool
    feasible: bool
    message: str


def hold_table(scenario, arms=None) -> HoldTable:
    """The hold setpoints of ``scenario`` tabulated over its roll (one row without a roll)."""
    from ..arm import FixtureArms
    from .solve import solve_setpoints
    from .stack import stack
    from .sticking import solve_stacked

    arms = arms or FixtureArms.from_scenario(scenario)
    r = solve_setpoints(scenario, arms=arms)
    g0 = (np.zeros(3) if scenario.load.gravity_mps2 is None
          else np.asarray(scenario.load.gravity_mps2, dtype=float))
    s = r.extra.get("setup")
    N = arms.count
    if r.pressures_Pa is None:  # nothing holds at all: zeros, infeasible
        return HoldTable(np.zeros(1), np.zeros((1, N)), np.zeros((1, N, 3)), g0, False, False,
                         r.message)
    angles = s.cases.roll_angles_deg if s is not None else np.zeros(0)
    if not len(angles):
        k = r.static_index
        return HoldTable(np.zeros(1), r.pressures_Pa[None].copy(), r.forces_N[k][None].copy(),
                         g0, False, bool(r.feasible), r.message)
    from ..frames import roll_gravity

    gravity = roll_gravity(g0, angles)
    mass = scenario.part.mass_kg or 0.0
    com = np.asarray(scenario.part.center_of_mass_m, dtype=float)
    load = np.asarray(scenario.load.wrench, dtype=float)
    wrench = np.array([load - np.concatenate([mass * g, np.cross(com, mass * g)])
                       for g in gravity])
    p = np.broadcast_to(r.pressures_Pa, (len(angles), N))
    st = stack(s.fixture, wrench, gravity, np.broadcast_to(gravity[0], gravity.shape), p, p)
    states = solve_stacked(st, s.fopts.tolerance * max(float(np.abs(wrench).max()), 1.0))
    span = float(angles[-1] - angles[0] + (np.diff(angles).min() if len(angles) > 1 else 0.0))
    return HoldTable(np.radians(angles), p.copy(), states.f.reshape(len(angles), N, 3), g0,
                     span >= 360.0 - 1e-9, bool(r.feasible), r.message)


def roll_angle(gravity_dir, g0) -> float:
    """The roll angle [rad] the FMU reads off its gravity direction (the module's formula; 0
    without gravity or without a Y0Z0 component)."""
    g, g0 = np.asarray(gravity_dir, dtype=float), np.asarray(g0, dtype=float)
    if np.hypot(g[1], g[2]) == 0 or np.hypot(g0[1], g0[2]) == 0:
        return 0.0
    return float(np.arctan2(g0[2], g0[1]) - np.arctan2(g[2], g[1]))


def interpolate(table: HoldTable, theta: float):
    """(pressures (N,) [Pa], forces (N, 3) [N]) of the table at the angle theta [rad]: the
    FMU's interpolation (periodic over a full turn, else held at the ends)."""
    a = table.angles_rad
    K = len(a)
    if K == 1:
        return table.pressures_Pa[0].copy(), table.forces_N[0].copy()
    if table.periodic:
        t = a[0] + np.mod(theta - a[0], 2 * np.pi)
        k = min(int(np.searchsorted(a, t, side="right")) - 1, K - 1)
        k1 = (k + 1) % K
        width = (a[k1] - a[k]) if k1 else (a[0] + 2 * np.pi - a[k])
    else:
        t = float(np.clip(theta, a[0], a[-1]))
        k = min(int(np.searchsorted(a, t, side="right")) - 1, K - 2)
        k1, width = k + 1, a[k + 1] - a[k]
    u = (t - a[k]) / width
    return ((1 - u) * table.pressures_Pa[k] + u * table.pressures_Pa[k1],
            (1 - u) * table.forces_N[k] + u * table.forces_N[k1])


def c_constants(table: HoldTable, c_double, c_string) -> str:
    """The table as the C definitions ``fmu_optimizer.h`` declares (``twin_fmu_hold_*``)."""
    def array(name, values):
        items = [c_double(v) for v in np.ravel(values)]
        rows = [", ".join(items[i:i + 4]) for i in range(0, len(items), 4)]
        return f"const double {name}[] = {{\n    " + ",\n    ".join(rows) + "\n};"

    return "\n".join([
        "/* The hold setpoints over the roll angle (twin/setpoints/fmu.py). */",
        f"const int twin_fmu_hold_count = {len(table.angles_rad)};",
        f"const int twin_fmu_hold_periodic = {int(table.periodic)};",
        f"const int twin_fmu_hold_feasible = {int(table.feasible)};",
        array("twin_fmu_hold_angles", table.angles_rad),
        array("twin_fmu_hold_pressures", table.pressures_Pa),
        array("twin_fmu_hold_forces", table.forces_N),
        array("twin_fmu_hold_g0", table.g0_mps2),
        f"const char *const twin_fmu_hold_message = {c_string(table.message)};",
        "",
    ])

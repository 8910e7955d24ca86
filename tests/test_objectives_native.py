"""The C side of the capacity (twin/native/margin.c, for the native FMU) equals the Python one."""

import re
from pathlib import Path

import numpy as np
import pytest

import twin
from twin import core
from twin.arm import FixtureArms
from twin.arm.capacity import (
    capacity_rows,
    capacity_slabs,
    contact_coefficients,
    cylinder_map,
    pressure_rows,
)
from twin.core import lib
from twin.objectives import pose, solve

HEADER = Path(twin.__file__).parent / "native" / "margin.h"


def test_tolerances_in_margin_h_equal_the_python_ones():
    """TWIN_PRESSURE_RTOL, TWIN_T_STAR_RTOL, TWIN_PEAK_RTOL, TWIN_CAPACITY_RESERVE."""
    text = HEADER.read_text()
    value = {m[0]: float(m[1]) for m in re.findall(r"#define (TWIN_\w+) ([0-9.e+-]+)", text)}
    assert value["TWIN_PRESSURE_RTOL"] == pose.PRESSURE_RTOL
    assert value["TWIN_T_STAR_RTOL"] == solve.T_STAR_RTOL
    assert value["TWIN_PEAK_RTOL"] == solve.PEAK_RTOL
    assert value["TWIN_CAPACITY_RESERVE"] == solve.CAPACITY_RESERVE
    assert lib.TWIN_PRESSURE_RTOL == pose.PRESSURE_RTOL  # the header's values, through cffi
    assert lib.TWIN_CAPACITY_RESERVE == solve.CAPACITY_RESERVE


@pytest.mark.parametrize("model", ["point", "soft"])
def test_rows_and_slabs_from_c_equal_numpy(paper, model):
    """twin_capacity_rows / twin_capacity_slabs give capacity.py's rows and slabs bit for bit
    (up to rounding), point and soft contact (a ring of frictionless pads has no rank 6)."""
    scenario = paper.updated({"fixture.contact_model": model})
    problem = scenario.problem()
    arms = FixtureArms.from_scenario(scenario)
    x = np.zeros((problem.count, problem.size))
    x[:, 0] = 30.0
    statics = arms.statics(problem.to_object_frame(x))
    cmap = cylinder_map(arms.arrays, statics.q, arms.default_gravity_mps2)
    k = np.ascontiguousarray(contact_coefficients(problem, cmap.alpha))
    gamma = np.ascontiguousarray(cmap.gamma_N)
    n, s = problem.count, problem.size
    reference = 6e5
    cases = [
        (pressure_rows(problem, cmap, reference), cmap.clamp_force_per_Pa * reference,
         cmap.return_force_per_Pa * reference, 0.0, 1.0),
        (capacity_rows(problem, cmap, None), cmap.clamp_capacity_N, cmap.return_capacity_N,
         0.0, 1.0),
        (capacity_rows(problem, cmap, 1.0 - solve.CAPACITY_RESERVE), cmap.clamp_capacity_N,
         cmap.return_capacity_N, 1.0 - solve.CAPACITY_RESERVE, 0.0),
    ]
    for rows, upper, lower, level, e in cases:
        contact = np.empty(2 * n, dtype=np.intc)
        c, d, e_out = np.empty((2 * n, s)), np.empty(2 * n), np.empty(2 * n)
        lib.twin_capacity_rows(n, s, core.doubles(k), core.doubles(gamma),
                               core.doubles(np.ascontiguousarray(upper)),
                               core.doubles(np.ascontiguousarray(lower)), level, e,
                               core.ints(contact, out=True), core.writable(c),
                               core.writable(d), core.writable(e_out))
        np.testing.assert_array_equal(contact, rows.contact)
        np.testing.assert_allclose(c, rows.c, rtol=1e-14)
        np.testing.assert_allclose(d, rows.d, rtol=1e-14, atol=1e-15)
        np.testing.assert_array_equal(e_out, rows.e)
    a, lo, hi = np.empty((n, s)), np.empty(n), np.empty(n)
    lib.twin_capacity_slabs(n, s, core.doubles(k), core.doubles(gamma),
                            core.doubles(cmap.clamp_capacity_N.copy()),
                            core.doubles(cmap.return_capacity_N.copy()), core.writable(a),
                            core.writable(lo), core.writable(hi))
    ra, rlo, rhi = capacity_slabs(problem, cmap)
    np.testing.assert_allclose(a, ra, rtol=1e-14)
    np.testing.assert_allclose(lo, rlo, rtol=1e-14)
    np.testing.assert_allclose(hi, rhi, rtol=1e-14)


def test_objective_kind_codes_are_one_list():
    """The C enum twin_objective_kind (objectives.h), the FMU's objective_kind values and the
    Python API's codes are the scenario's [objective] kinds in order."""
    from twin.fmu.variables import OBJECTIVE_CODES
    from twin.scenario import OBJECTIVE_KINDS

    text = (HEADER.parent / "objectives.h").read_text()
    enum = {m[0]: int(m[1]) for m in re.findall(r"(TWIN_KIND_\w+) = (\d)", text)}
    assert enum == {"TWIN_KIND_PAPER": 0, "TWIN_KIND_PAPER_LIMITED": 1,
                    "TWIN_KIND_MIN_PRESSURE": 2}
    assert OBJECTIVE_KINDS == ("paper", "paper-limited", "min-pressure")
    assert OBJECTIVE_CODES == solve.KIND_CODES == {"paper": 0, "paper-limited": 1,
                                                   "min-pressure": 2}


def test_chain_poses_and_maps_are_the_arm_statics(paper):
    """The C chain's answer: its own pose (q) is the equilibrium of its forces (Pinocchio's
    statics) and its capacity (q_map's) predicts their pressures to 1e-6 of the supply."""
    arms = FixtureArms.from_scenario(paper)
    result = solve.solve_objective(paper.problem(), "min-pressure", arms)
    statics = arms.statics(result.forces_N)
    report = result.capacity
    np.testing.assert_allclose(report.pressure_Pa, statics.pressure_Pa, rtol=1e-9)
    assert np.abs(report.cmap.pressure_Pa(result.forces_N) - statics.pressure_Pa).max() <= (
        pose.PRESSURE_RTOL * 6e5)

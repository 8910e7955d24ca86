"""The C arm statics (twin/native/arm.c) against Pinocchio's per-case statics (issue 11).

arm.c is compiled into a small library and called through ctypes with the rows
the FMU builder generates (:func:`twin.fmu.cfixture.arm_values`); the reference
is :meth:`twin.arm.FixtureArms.statics`, Pinocchio's kinematics, Jacobian and
generalized gravity on the URDF models: an independent implementation.
"""

from __future__ import annotations

import ctypes
from pathlib import Path

import numpy as np
import pytest

import twin
from twin.arm import FixtureArms
from twin.fmu.cfixture import ARM_FIELDS, arm_values
from twin.fmu.compiler import compile_library, host_platform
from twin.fmu.sources import NATIVE_DIR

ROOT = Path(__file__).resolve().parents[1]


class Arm(ctypes.Structure):
    _fields_ = [(name, ctypes.c_double * size if size > 1 else ctypes.c_double)
                for name, _, size in ARM_FIELDS]


class Statics(ctypes.Structure):
    _fields_ = [("q", ctypes.c_double * 4), ("tau", ctypes.c_double * 4),
                ("pad", ctypes.c_double * 3), ("cylinder_force", ctypes.c_double),
                ("pressure", ctypes.c_double), ("reserve", ctypes.c_double),
                *[(n, ctypes.c_int) for n in ("clamping", "converged", "over_supply",
                                             "over_rating", "out_of_travel", "within_limits",
                                             "iterations")]]


Vec3 = ctypes.c_double * 3


@pytest.fixture(scope="module")
def lib(tmp_path_factory):
    out = tmp_path_factory.mktemp("arm") / f"arm{host_platform().suffix}"
    compile_library([NATIVE_DIR / "arm.c"], [NATIVE_DIR], out, export_all=True)
    library = ctypes.CDLL(str(out))
    library.twin_arm_solve.argtypes = [ctypes.POINTER(Arm), Vec3, Vec3, ctypes.c_void_p,
                                       ctypes.POINTER(Statics)]
    library.twin_arm_pressure_map.argtypes = [ctypes.POINTER(Arm), ctypes.c_double * 4, Vec3,
                                              Vec3, ctypes.POINTER(ctypes.c_double)]
    library.twin_arm_torque.argtypes = [ctypes.POINTER(Arm), ctypes.c_double * 4, Vec3, Vec3,
                                        ctypes.c_double * 4, Vec3]
    return library


def _arms(arrays) -> list[Arm]:
    out = []
    for i in range(arrays.count):
        arm = Arm()
        for (name, _, size), values in zip(ARM_FIELDS, arm_values(arrays, i).values()):
            if size == 1:
                setattr(arm, name, float(values[0]))
            else:
                getattr(arm, name)[:] = list(values)
        out.append(arm)
    return out


def _solve(lib, arm: Arm, force, gravity) -> Statics:
    st = Statics()
    lib.twin_arm_solve(ctypes.byref(arm), Vec3(*force), Vec3(*gravity), None, ctypes.byref(st))
    return st


CASES = [("paper-15t", None), ("paper-15t", (0.0, 0.0, 9.80665)),
         ("experiment-2t", None), ("experiment-2t", (1.5, -6.0, -7.6))]


@pytest.mark.parametrize("name, gravity", CASES)
def test_c_statics_equal_the_pinocchio_statics(lib, name, gravity):
    """Pose, torques, pad, cylinder force, pressure and every flag equal Pinocchio's (1e-9)."""
    scenario = twin.load_scenario(ROOT / "scenarios" / f"{name}.toml")
    arms = FixtureArms.from_scenario(scenario)
    rng = np.random.default_rng(7)
    base = twin.solve(scenario).forces_N
    g = arms.default_gravity_mps2 if gravity is None else np.asarray(gravity)
    for forces in (base, base * rng.uniform(0.5, 1.5, base.shape)):
        ref = arms.statics(forces, gravity_mps2=g)
        for i, arm in enumerate(_arms(arms.arrays)):
            st = _solve(lib, arm, forces[i], g)
            assert bool(st.converged) == bool(ref.converged[i])
            np.testing.assert_allclose(list(st.q), ref.q[i], rtol=0, atol=1e-10)
            np.testing.assert_allclose(list(st.tau), ref.static_torque[i], rtol=1e-9, atol=1e-7)
            np.testing.assert_allclose(list(st.pad), ref.pad_position_m[i], rtol=0, atol=1e-12)
            assert st.cylinder_force == pytest.approx(ref.cylinder_force_N[i], rel=1e-9)
            assert st.pressure == pytest.approx(ref.pressure_Pa[i], rel=1e-9)
            assert st.reserve == pytest.approx(ref.reserve_Pa[i], rel=1e-9, abs=1e-3)
            assert bool(st.clamping) == (ref.chamber[i] == "clamping")
            assert bool(st.within_limits) == bool(ref.within_limits[i])
            assert bool(st.over_supply) == any(m.startswith("pressure:")
                                               for m in ref.limit_messages[i])


def test_pressure_map_is_the_cylinder_force_at_the_pose(lib, paper):
    """At the pose of f: alpha . f + gamma = F_cyl, and alpha = dF_cyl/df at that pose."""
    arms = FixtureArms.from_scenario(paper)
    forces = twin.solve(paper).forces_N
    g = arms.default_gravity_mps2
    for i, arm in enumerate(_arms(arms.arrays)):
        st = _solve(lib, arm, forces[i], g)
        q = (ctypes.c_double * 4)(*st.q)
        alpha, gamma = Vec3(), ctypes.c_double()
        lib.twin_arm_pressure_map(ctypes.byref(arm), q, Vec3(*g), alpha, ctypes.byref(gamma))
        assert np.dot(list(alpha), forces[i]) + gamma.value == pytest.approx(st.cylinder_force,
                                                                             rel=1e-12)

        def cylinder(f, arm=arm, q=q):
            tau, pad = (ctypes.c_double * 4)(), Vec3()
            lib.twin_arm_torque(ctypes.byref(arm), q, Vec3(*f), Vec3(*g), tau, pad)
            return tau[0] / arm.moment_arm

        h = 1.0
        numeric = [(cylinder(forces[i] + h * e) - cylinder(forces[i] - h * e)) / (2 * h)
                   for e in np.eye(3)]
        np.testing.assert_allclose(list(alpha), numeric, rtol=1e-7, atol=1e-9)
        assert gamma.value == pytest.approx(cylinder(np.zeros(3)), rel=1e-12, abs=1e-9)


def test_a_part_out_of_reach_is_no_pose(lib, paper):
    """A contact radius the pad cannot reach: converged and within_limits are 0, no NaN."""
    arms = FixtureArms.from_scenario(paper)
    arm = _arms(arms.arrays)[0]
    arm.contact_radius = 0.2  # 0.5 m inside the part's surface
    st = _solve(lib, arm, (0.0, 3000.0, 1000.0), arms.default_gravity_mps2)
    assert not st.converged and not st.within_limits
    assert np.isfinite(list(st.q)).all()

"""The compiled closed loop (twin/native/loop.c) against its numpy reference (ClosedLoop.rhs_python,
jacobian_python) at random times and states over a roll, for both feedback options: setpoints
beyond atmosphere and supply, valves saturated both ways and reversing, chambers next to the
supply (laminar end, reversed flow) and the atmosphere, extrapolated spline ends, a changing
load-cell coupling."""

import numpy as np
import pytest

import twin
from twin import core as _core
from twin.dynamics.plant import ClosedLoop, grouped_jacobian
from twin.dynamics.roll import prepare_roll


@pytest.fixture(scope="module", params=["force", "pressure"])
def setup(request, root):
    scenario = twin.load_scenario(root / "scenarios" / "roll-2t.toml")
    return prepare_roll(scenario, motion={"turn_deg": 30.0},
                        pneumatics={"feedback": request.param})


def _states(setup, count, rng):
    """count (t, y, coupling) spread over the roll and past its ends."""
    loop, y0, n = setup.loop, setup.y0, setup.loop.n
    atm, supply = setup.po.atmosphere_Pa, loop.hw.supply_abs_Pa
    for k in range(count):
        t = rng.uniform(-0.2, setup.profile.duration_s + 0.2)
        kind = k % 4
        near = 10.0 ** rng.uniform(-7, -1, n)
        p = {0: y0[:n] * (1 + 0.2 * rng.standard_normal(n)),  # around the setpoints
             1: supply * (1 - near),  # next to the supply: laminar end of the fill
             2: atm * (1 + near),  # next to the atmosphere: laminar end of the vent
             3: supply * (1 + near * rng.choice([-1, 1], n))}[kind]  # either side of supply
        F = y0[n:2 * n] * (1 + 0.05 * rng.standard_normal(n)) + 200 * rng.standard_normal(n)
        z = 300 * rng.standard_normal(n)  # drives the valves into saturation both ways
        trim = 3e5 * rng.standard_normal(n)  # setpoints beyond atmosphere and supply
        yield t, np.concatenate([p, F, z, trim]), 500 * rng.standard_normal(n)


def test_the_compiled_rhs_and_jacobian_equal_numpys(setup):
    """rhs to 1e-12 relative; the Jacobian to 1e-12 against the grouped differences of the
    compiled rhs (the same algorithm), and against numpy's to the differences' rounding."""
    loop, n = setup.loop, setup.loop.n
    assert loop.native
    rng = np.random.default_rng(7)
    u_seen, held_low, held_high, near_supply = [], 0, 0, 0
    for t, y, coupling in _states(setup, 400, rng):
        loop.coupling_N = coupling
        f, f_ref = loop.rhs(t, y), loop.rhs_python(t, y)
        scale = np.abs(f_ref).reshape(4, n).max(axis=1).repeat(n)  # per state group
        assert np.all(np.abs(f - f_ref) <= 1e-12 * (np.abs(f_ref) + scale)), (t, y)
        J, J_ref = loop.jacobian(t, y), loop.jacobian_python(t, y)
        np.testing.assert_allclose(J, grouped_jacobian(loop.rhs, t, y, n), rtol=1e-12,
                                   atol=1e-12 * np.abs(J).max())
        np.testing.assert_allclose(J, J_ref, rtol=1e-7, atol=1e-9 * np.abs(J_ref).max())
        u_seen.append(loop.controls(t, y)[0])
        _, p_ref, _ = loop.targets.at(t)
        setpoint = p_ref + y[3 * n:]
        held_low += np.sum(setpoint < 0)
        held_high += np.sum(setpoint > loop.hw.supply_abs_Pa - setup.po.atmosphere_Pa)
        near_supply += np.sum(y[:n] / loop.hw.supply_abs_Pa > 0.999)
    u = np.concatenate(u_seen)
    # the states did reach every branch: saturated both ways, partly open both ways
    assert (u == 1).any() and (u == -1).any()
    assert ((u > 0) & (u < 1)).any() and ((u < 0) & (u > -1)).any()
    assert held_low and held_high and near_supply


def test_the_compiled_loop_reads_the_current_coupling(setup):
    """The roll changes the load cells' coupling between samples: each call sees the new one."""
    loop, n = setup.loop, setup.loop.n
    t, y = 1.0, setup.y0
    loop.coupling_N = np.zeros(n)
    before = loop.rhs(t, y)
    loop.coupling_N = np.full(n, 1e3)
    after = loop.rhs(t, y)
    np.testing.assert_array_equal(after, loop.rhs_python(t, y))
    if setup.po.feedback == "force":  # only the force trim reads the load cells
        assert (after[3 * n:] < before[3 * n:]).all()
    else:
        np.testing.assert_array_equal(after, before)
    loop.coupling_N = np.zeros(n)


def test_another_gravity_or_a_bad_buffer_falls_back_or_fails_clearly(setup):
    """A gravity_of the core cannot evaluate keeps the numpy loop; a buffer not laid out as
    loop.h says is refused with a message."""
    loop = setup.loop
    other = ClosedLoop(loop.hw, loop.o, loop.profile, loop.stick, loop.targets,
                       lambda theta: loop.gravity_of(theta))
    other.F_ref = loop.F_ref
    assert not other.native
    np.testing.assert_array_equal(other.rhs(0.5, setup.y0), loop.rhs(0.5, setup.y0))
    with pytest.raises(ValueError, match="native"):
        ClosedLoop(loop.hw, loop.o, loop.profile, loop.stick, loop.targets, np.sin, native=True)
    with pytest.raises(ValueError, match="params"):
        _core.loop_rhs(np.zeros(5), 0.0, setup.y0, np.zeros(loop.n), np.empty(4 * loop.n))

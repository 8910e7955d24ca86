"""The sticking solve in the compiled core against its numpy reference: the touch, the
equilibria and the gains of the linear stick model, case by case, over a roll's angles."""

import numpy as np
import pytest

import twin
from twin.arm import FixtureArms
from twin.forward import forward_options
from twin.frames import roll_gravity
from twin.setpoints import native
from twin.setpoints.model import linear_stick
from twin.setpoints.stack import base_fixture, stack
from twin.setpoints.sticking import solve_stacked

pytestmark = pytest.mark.skipif(not native.available(),
                                reason="the compiled core has no twin_stick_solve")


@pytest.fixture(scope="module")
def stacked(root):
    s = twin.load_scenario(root / "scenarios" / "hold-2t.toml")
    arms = FixtureArms.from_scenario(s)
    fx = base_fixture(s, arms, forward_options(s))
    g = arms.default_gravity_mps2
    C = 24
    gs = roll_gravity(g, np.linspace(0.0, 345.0, C))
    ws = np.array([-np.r_[2000 * x, np.zeros(3)] for x in gs])
    p = np.array([4.43, 4.43, 3.17, 3.17, 3.16, 3.16, 4.40, 4.40]) * 1e5
    P = np.repeat(p[None], C, 0)
    return stack(fx, ws, gs, np.repeat(g[None], C, 0), P, P), P


def test_states_agree(stacked):
    st, _ = stacked
    tol = 1e-10 * 2e4
    c = solve_stacked(st, tol, native=True)
    n = solve_stacked(st, tol, native=False)
    assert c.converged.all() and n.converged.all()
    assert np.abs(c.f - n.f).max() <= 1e-9 * 2e4
    np.testing.assert_allclose(c.d, n.d, atol=1e-12)
    np.testing.assert_allclose(c.touch_m, n.touch_m, atol=1e-12)


def test_model_gains_agree(stacked):
    """The linear stick model from the core's gains and from numpy's linearisation: the
    Jacobians agree to 1e-6 (the core's derivatives are central differences)."""
    st, P = stacked
    c = linear_stick(st, solve_stacked(st, 1e-6, native=True), P, P)
    n = linear_stick(st, solve_stacked(st, 1e-6, native=False), P, P)
    for name in ("J_now", "J_touch", "F_w", "D_now"):
        a, b = getattr(c, name), getattr(n, name)
        assert np.abs(a - b).max() <= 1e-6 * np.abs(b).max(), name


def test_a_case_does_not_depend_on_its_batch(stacked):
    st, _ = stacked
    from twin.setpoints.sticking import Stacked, take

    whole = solve_stacked(st, 1e-6, native=True)
    k, N = 5, st.count
    arms = np.arange(k * N, (k + 1) * N)
    one = Stacked(take(st.fixture, arms), take(st.touch_fixture, st.touch_arms()[arms]),
                  np.zeros(1, dtype=int), st.wrench_N[k:k + 1], N)
    alone = solve_stacked(one, 1e-6, native=True)
    np.testing.assert_array_equal(alone.f, whole.f[arms])

"""The squeeze and the cold solve in one call of the core (twin_squeeze, twin_solve_cold)
against the numpy closed form they replace and the two-step path (start, then Newton)."""

import numpy as np
import pytest
from conftest import ring_scenario

import twin
from twin.closure import closed_form_squeeze, closure_start, internal_force
from twin.contact import cone_margin, contact_model
from twin.frames import ContactFrames, cross
from twin.problem import ForceProblem
from twin.solvers import native


def numpy_squeeze(problem):
    """The closed form in numpy (the first version's twin.feasibility.squeeze_force): the unit
    normal squeeze less its least-norm correction onto G x = 0 by the eigen-decomposition of
    the weighted Gram matrix, normal columns first, then all; None when neither is inside."""
    size = problem.size
    unit = np.zeros((problem.count, size))
    unit[:, 0] = 1.0
    moment = problem.blocks[:, 3:, 0]
    radius = float(np.sqrt(np.einsum("ij,ij->i", moment, moment)).mean()) or 1.0
    weight = np.array([1.0, 1.0, 1.0, *3 * [1.0 / radius]])
    for c in sorted({1, size}):
        blocks = problem.blocks[:, :, :c]
        M = (blocks * weight[None, :, None]).transpose(1, 0, 2).reshape(6, -1)
        values, vectors = np.linalg.eigh(M @ M.T)
        keep = values > 1e-12 * values.max()
        inverse = (vectors[:, keep] / values[keep]) @ vectors[:, keep].T
        flat = unit[:, :c].reshape(-1)
        dx = np.zeros_like(flat)
        for _ in range(2):
            dx += M.T @ (inverse @ (M @ (flat - dx)))
        x = np.zeros_like(unit)
        x[:, :c] = (flat - dx).reshape(-1, c)
        largest = np.abs(x).max()
        residual = np.linalg.norm(problem.wrench_of(x))
        if (residual <= 1e-12 * np.abs(problem.G).max() * np.linalg.norm(x)
                * np.sqrt(problem.count)
                and cone_margin(x, problem.mu).min() > 1e-6 * largest):
            return x / largest
    return None


LAYOUTS = [  # (angles [deg], mu, contact model, axial [m] or None)
    ([22.5 + 45 * i for i in range(8)], 0.4, "point", None),
    ([22.5 + 45 * i for i in range(8)], 0.4, "soft", None),
    ([0, 90, 180, 270], 0.4, "point", [0.0, 0.3, 0.0, -0.3]),
    ([0, 120, 240, 60, 180, 300], 0.3, "soft", [0.2, 0.2, 0.2, -0.2, -0.2, -0.2]),
    ([0, 175, 185], 0.05, "point", None),
    ([0, 150, 200], 0.4, "point", None),  # closes, but no closed form: the program decides
    ([220, 250, 290, 320], 0.4, "point", None),  # a cradle: no closure at all
]


@pytest.mark.parametrize("angles, mu, model, axial", LAYOUTS)
def test_the_compiled_squeeze_is_the_numpy_closed_form(angles, mu, model, axial):
    """twin_squeeze gives the numpy closed form's squeeze (to rounding), or none where it has
    none; G x_c = 0 and every cone margin is positive."""
    problem = ring_scenario(angles, mu=mu, model=model, axial=axial).problem()
    expected, got = numpy_squeeze(problem), closed_form_squeeze(problem)
    assert (expected is None) == (got is None)
    if got is not None:
        np.testing.assert_allclose(got, expected, rtol=0, atol=1e-12)
        assert np.abs(got).max() == 1.0
        assert np.linalg.norm(problem.wrench_of(got)) < 1e-12 * problem.count
        assert cone_margin(got, problem.mu).min() > 0


def test_a_frictionless_box_squeezes_with_normal_forces_alone():
    """12 frictionless pads on a box's faces (size 1: one pass of the closed form) close it."""
    positions, normals = [], []
    for a in range(3):
        for sign in (1.0, -1.0):
            for along, across in ((0.3, 0.1), (-0.2, -0.3)):
                p = np.zeros(3)
                p[a], p[(a + 1) % 3], p[(a + 2) % 3] = sign, along * sign, across
                positions.append(p)
                normals.append(-sign * np.eye(3)[a])
    normals = np.array(normals)
    tangents = np.roll(normals, 1, axis=1)
    frames = ContactFrames(np.array(positions), normals, tangents, cross(normals, tangents))
    problem = ForceProblem(frames, contact_model("frictionless"), 0.3, 1.0, 0.1,
                           np.array([1.0, -2.0, 0.5, 0.1, 0.2, -0.3]))
    got = closed_form_squeeze(problem)
    np.testing.assert_allclose(got, numpy_squeeze(problem), atol=1e-12)
    assert (got > 0).all()
    result = twin.solve(problem)
    assert result.converged and result.init == "closure"


def test_the_cold_solve_is_the_start_then_newton(paper):
    """twin.solve(problem) on a fresh problem (one call: squeeze, start, iterations) lands where
    Newton from the closure start of the numpy squeeze lands; the squeeze is kept on the
    problem and the history starts at the closure start."""
    problem = paper.problem()
    assert "squeeze" not in problem.__dict__
    result = twin.solve(problem)
    squeeze = numpy_squeeze(problem)
    np.testing.assert_allclose(problem.squeeze, squeeze, atol=1e-12)
    x0 = closure_start(problem, problem.wrench[None], squeeze)
    two_step = native.newton(problem, problem.wrench[None], x0)
    assert result.init == "closure" and result.converged
    np.testing.assert_allclose(result.start_x, x0[0], rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(result.x, two_step.x[0], rtol=0, atol=1e-9 * np.abs(result.x).max())
    assert result.iterations == two_step.iterations[0]
    assert result.objective == pytest.approx(two_step.phi[0], rel=1e-13)
    assert len(result.history.objective) == result.iterations + 1
    np.testing.assert_array_equal(result.history.x[0], result.start_x)
    np.testing.assert_array_equal(result.history.x[-1], result.x)
    again = twin.solve(problem.with_load(problem.wrench_N * 0.5))  # the kept squeeze
    assert again.converged and again.init == "closure"


def test_fixtures_without_a_closed_form_squeeze_start_from_the_cone_program():
    """No closed form but closure (the program's squeeze), a weak squeeze (margin below 1e-3 of
    its force), and a cradle that holds this load: all start from the cone program."""
    closes = ring_scenario([0, 150, 200], mu=0.4).problem()
    result = twin.solve(closes)
    assert closed_form_squeeze(closes) is None and closes.squeeze is not None
    assert result.converged and result.init == "closure"  # the program's squeeze
    weak = ring_scenario([0, 120, 240], mu=0.001, wrench=(0, 0, 10, 0, 0, 0)).problem()
    result = twin.solve(weak)
    assert result.converged and result.init == "cone"
    cradle = ring_scenario([220, 250, 290, 320], mu=0.4, wrench=(0, 0, 20e3, 0, 0, 0)).problem()
    assert internal_force(cradle) is None
    result = twin.solve(cradle)
    assert result.converged and result.init == "cone" and cradle.squeeze is None


def test_a_callback_sees_every_iterate_of_the_cold_solve_and_can_stop_it(paper):
    seen = []
    full = twin.solve(paper.problem(), callback=lambda it: seen.append(it.iteration))
    assert seen == list(range(1, full.iterations + 1))

    def stop(it):
        if it.iteration == 3:
            raise StopIteration

    stopped = twin.solve(paper.problem(), callback=stop)
    assert stopped.status == "stopped" and stopped.iterations == 3
    np.testing.assert_array_equal(stopped.x, full.history.x[3])


RANK_LAYOUTS = [  # (angles [deg], contact model, axial [m] or None, the rank)
    ([22.5 + 45 * i for i in range(8)], "point", None, 6),
    ([22.5 + 45 * i for i in range(8)], "frictionless", None, 2),  # radial pushes: F_y, F_z
    ([0, 120, 240], "frictionless", None, 2),
    ([0, 180], "point", None, 5),  # two opposite pads: no moment about their common line
    ([10], "soft", None, 4),  # one pad: its force and its torsion
    ([0, 90, 180, 270], "soft", [0.0, 0.3, 0.0, -0.3], 6),
]


@pytest.mark.parametrize("angles, model, axial, rank", RANK_LAYOUTS)
def test_the_compiled_rank_is_grasp_ranks(angles, model, axial, rank):
    """twin_fixture_rank (the check every problem makes) gives twin.grasp.grasp_rank's rank
    and numpy's singular values of W G, full rank or not."""
    from twin.core import ffi, lib, workspace
    from twin.core import fixture as c_fixture
    from twin.grasp import grasp_rank

    scenario = ring_scenario(angles, model=model, axial=axial)
    if rank < 6:
        with pytest.raises(twin.ScenarioError, match=f"rank {rank} < 6"):
            scenario.problem()
        problem = object.__new__(ForceProblem)  # the same fixture, unchecked
        problem.__dict__.update(frames=scenario.frames(), model=contact_model(model), mu=0.4,
                                wp=2.0, wi=0.1, wrench_N=np.zeros(6), force_unit="kN",
                                torsion_length_m=scenario.fixture.soft_contact_length_m,
                                names=())
    else:
        problem = scenario.problem()
    length = problem.reference_length_m
    sv = ffi.new("double[6]")
    got = lib.twin_fixture_rank(c_fixture(problem), length, 1e-9, sv,
                                workspace(problem.count, problem.size))
    weighted = np.array([1, 1, 1, 1 / length, 1 / length, 1 / length])[:, None] * problem.G
    expected = np.zeros(6)
    values = np.linalg.svd(weighted, compute_uv=False)
    expected[:len(values)] = values
    assert (got, grasp_rank(problem.G, length).rank) == (rank, rank)
    np.testing.assert_allclose(list(sv), expected, rtol=0, atol=1e-12 * expected[0])

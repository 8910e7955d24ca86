"""The pad and the part in the optimizer (issue 23): the scenario's fields, the upper bounds in
every objective, the patch model's rounds, the JSON.

Every bounded optimum is checked against an independent cvxpy model (tests/reference.py's SDP
of Eq. 14, the bounds written here from the wall's influence matrices and the felt patch in
their own terms, not through twin.bounded's rows).
"""

from __future__ import annotations

import json
from pathlib import Path

import cvxpy as cp
import numpy as np
import pytest
from reference import reference_solve

from twin.contact.patch import felt_patch
from twin.errors import ScenarioError
from twin.pipeline import run
from twin.scenario import load_scenario, scenario_from_dict
from twin.wall import Footprint, wall_influence
from twin.wall.influence import wall_basis

ROOT = Path(__file__).resolve().parents[1]
EXPERIMENT = ROOT / "scenarios" / "experiment-2t.toml"
PAPER = ROOT / "scenarios" / "paper-15t.toml"
WALL_2T = ROOT / "tests" / "data" / "wall-2t.toml"


@pytest.fixture(scope="module")
def thin():
    """experiment-2t on a 4 mm aluminium wall (point contact, no bound yet)."""
    return load_scenario(EXPERIMENT).updated({"part.wall_thickness_m": 0.004})


def _influence(scenario):
    fx = scenario.fixture
    return wall_influence(scenario.layout(), scenario.wall(),
                          Footprint.uniform(fx.pad_length_m, fx.pad_width_m))


def _wall_forces(problem, x):
    """The clamps' forces in the wall basis, (N, 3) [N], as cvxpy expressions or numbers."""
    f = problem.frames
    B = wall_basis(np.radians(problem_angles(problem)))
    rows = []
    for j in range(problem.count):
        vec = (x[j, 0] * f.normals[j] + x[j, 1] * f.tangents_1[j] + x[j, 2] * f.tangents_2[j])
        rows.append(B[j] @ (vec * problem.scale))
    return rows


def problem_angles(problem):
    p = problem.frames.positions
    return np.degrees(np.arctan2(p[:, 2], p[:, 1]))


def _distortion(inf, wall_forces):
    return [sum(inf.distortion_m_per_N[p, j] @ wall_forces[j] for j in range(len(wall_forces)))
            for p in range(len(wall_forces))]


# --- the scenario's fields --------------------------------------------------------------------


@pytest.mark.parametrize("change, field", [
    ({"part.max_radial_deflection_m": 1e-3}, "part.max_radial_deflection_m"),
    ({"part.allowable_stress_Pa": 2e8}, "part.allowable_stress_Pa"),
    ({"part.frames": [{"axial_m": 0.0, "area_m2": 1e-3, "inertia_m4": 1e-6}]}, "part.frames"),
    ({"part.wall_thickness_m": 0.004, "part.length_m": None}, "part.wall_thickness_m"),
    ({"part.wall_thickness_m": 0.4}, "part.wall_thickness_m"),
    ({"part.wall_thickness_m": 0.004,
      "part.frames": [{"axial_m": 1.5, "area_m2": 1e-3, "inertia_m4": 1e-6}]},
     "part.frames[0].axial_m"),
    ({"part.wall_thickness_m": 0.004,
      "part.frames": [{"axial_m": 0.0, "area_m2": 1e-3, "inertia": 1e-6}]}, "part.frames[0]"),
    ({"part.poisson_ratio": 0.6}, "part.poisson_ratio"),
    ({"part.allowable_contact_pressure_Pa": -1.0}, "part.allowable_contact_pressure_Pa"),
    ({"part.stress_safety_factor": 0.5}, "part.stress_safety_factor"),
    ({"fixture.pad_width_m": "0.125"}, "fixture.pad_width_m"),
    ({"fixture.felt_thickness_m": 0.0}, "fixture.felt_thickness_m"),
    ({"fixture.contact_model": "patches"}, "fixture.contact_model"),
])
def test_part_and_pad_fields_are_validated_by_name(change, field):
    data = load_scenario(EXPERIMENT).model_dump()
    for path, value in change.items():
        table, key = path.split(".")
        data[table][key] = value
    with pytest.raises(ScenarioError) as err:
        scenario_from_dict(data)
    assert err.value.field.startswith(field), str(err.value)


def test_the_scenario_builds_the_wall_pad_and_felt():
    s = load_scenario(WALL_2T)
    wall = s.wall()
    assert (wall.radius_m, wall.length_m, wall.thickness_m) == (0.7, 2.0, 0.006)
    assert wall.youngs_modulus_Pa == 72.4e9 and wall.poisson_ratio == 0.33
    assert (s.pad().length_m, s.pad().width_m, s.pad().radius_m) == (0.160, 0.125, None)
    assert s.felt().foundation_modulus_Pa_per_m == pytest.approx(1e7 / 0.005)
    assert np.allclose(np.degrees(s.layout().angles_rad), s.angles_deg)
    assert load_scenario(EXPERIMENT).wall() is None


# --- bounds that do not bind change nothing ---------------------------------------------------


@pytest.mark.parametrize("kind", ["paper", "paper-limited", "min-pressure"])
def test_bounds_that_do_not_bind_leave_the_optimum_unchanged(thin, kind):
    rigid = run(load_scenario(EXPERIMENT), objective=kind)
    loose = run(thin.updated({"part.max_radial_deflection_m": 1.0,
                              "part.allowable_stress_Pa": 1e11,
                              "part.allowable_contact_pressure_Pa": 1e9}), objective=kind)
    assert loose.result.method == "newton"
    assert np.array_equal(loose.result.x, rigid.result.x)
    assert loose.part.binding_bound is None


# --- bounds that bind, against cvxpy --------------------------------------------------------


def test_a_binding_deflection_bound_is_met_and_the_optimum_is_cvxpys(thin):
    free = run(thin, arms=False)
    delta = 0.8 * free.part.max_radial_deflection_m
    bounded = run(thin.updated({"part.max_radial_deflection_m": delta}), arms=False)
    r = bounded.result
    assert r.method == "clarabel" and r.converged
    inf = _influence(thin)
    w = np.array(_distortion(inf, _wall_forces(r.problem, r.x)))
    assert np.abs(w).max() == pytest.approx(delta, rel=1e-6)
    assert np.abs(w).max() <= delta * (1 + 1e-6)
    # the same objective with the deflection written from the influence matrices directly
    phi_ref, x_ref = reference_solve(r.problem, extra=lambda x: [
        cp.abs(e) <= delta for e in _distortion(inf, _wall_forces(r.problem, x))])
    assert r.objective == pytest.approx(phi_ref, rel=1e-6)
    assert np.allclose(r.x, x_ref, atol=1e-4 * np.abs(x_ref).max())
    assert r.objective > free.result.objective  # the bound costs something


def test_a_binding_stress_bound_is_met_and_the_optimum_is_cvxpys(thin):
    free = run(thin, arms=False)
    allowable = 0.7 * free.part.max_stress_Pa * 1.5
    bounded = run(thin.updated({"part.allowable_stress_Pa": allowable}), arms=False)
    r = bounded.result
    assert r.method == "clarabel" and r.converged
    inf = _influence(thin)
    limit = allowable / 1.5
    forces = np.array(_wall_forces(r.problem, r.x))
    vm = inf.von_mises(forces)
    assert vm.max() == pytest.approx(limit, rel=1e-6)
    assert vm.max() <= limit * (1 + 1e-6)
    V = np.array([[1.0, -0.5, 0.0], [-0.5, 1.0, 0.0], [0.0, 0.0, 3.0]])
    F = np.linalg.cholesky(V).T  # sigma^T V sigma = |F sigma|^2

    def stress_bounds(x):
        fw = _wall_forces(r.problem, x)
        out = []
        for p in range(r.problem.count):
            for s in range(2):
                sigma = sum(inf.stress_Pa_per_N[p, s, :, j, :] @ fw[j]
                            for j in range(r.problem.count))
                out.append(cp.norm(F @ sigma) <= limit)
        return out

    phi_ref, _ = reference_solve(r.problem, extra=stress_bounds)
    assert r.objective == pytest.approx(phi_ref, rel=1e-6)


def _peak_inverse(p_allow, radius, pad, felt):
    """The normal force at which the felt patch's peak reaches p_allow, by bisection on direct
    solves (not twin's closed-form inverse)."""
    lo, hi = 0.0, 2e5
    for _ in range(80):
        mid = 0.5 * (lo + hi)
        if felt_patch(mid, radius, pad, felt).peak_pressure_Pa[0] > p_allow:
            hi = mid
        else:
            lo = mid
    return 0.5 * (lo + hi)


def test_a_binding_contact_pressure_bound_is_the_felt_patchs_peak():
    s = load_scenario(EXPERIMENT)
    free = run(s, arms=False)
    peak = felt_patch(free.result.normal_forces_N, s.contact_radii_m, s.pad(), s.felt())
    p_allow = 0.8 * peak.peak_pressure_Pa.max()
    bounded = run(s.updated({"part.allowable_contact_pressure_Pa": p_allow}), arms=False)
    r = bounded.result
    assert r.method == "clarabel" and r.converged
    after = felt_patch(r.normal_forces_N, s.contact_radii_m, s.pad(), s.felt())
    assert after.peak_pressure_Pa.max() == pytest.approx(p_allow, rel=1e-6)
    assert after.peak_pressure_Pa.max() <= p_allow * (1 + 1e-6)
    f_max = _peak_inverse(p_allow, 0.7, s.pad(), s.felt()) / r.problem.scale
    phi_ref, _ = reference_solve(r.problem, extra=lambda x: [x[:, 0] <= f_max])
    assert r.objective == pytest.approx(phi_ref, rel=1e-6)
    assert "contact pressure at" in bounded.part.binding_bound


@pytest.mark.parametrize("kind", ["paper-limited", "min-pressure"])
def test_the_hardware_objectives_meet_a_binding_bound(thin, kind):
    free = run(thin, objective=kind, capacity=True)
    delta = 0.9 * free.part.max_radial_deflection_m
    bounded = run(thin.updated({"part.max_radial_deflection_m": delta}), objective=kind,
                  capacity=True)
    r = bounded.result
    assert r.method == "clarabel" and r.converged
    w = np.array(_distortion(_influence(thin), _wall_forces(r.problem, r.x)))
    assert np.abs(w).max() == pytest.approx(delta, rel=1e-6)
    # the arms deliver the forces: the full statics within the supply
    assert bounded.statics.pressure_Pa.max() <= bounded.statics.supply_pressure_Pa.max()
    if kind == "min-pressure":
        # the least peak with the bound is no lower than without, and is the statics' peak
        least = bounded.capacity.min_supply_pressure_Pa
        assert least >= free.capacity.min_supply_pressure_Pa * (1 - 1e-9)
        assert bounded.statics.pressure_Pa.max() == pytest.approx(least, rel=2e-3)


def test_a_deflection_bound_below_what_holding_needs_is_named_with_its_excess(thin):
    # what holding needs: the least largest deflection over every holding force (cvxpy)
    problem = thin.problem()
    inf = _influence(thin)
    x = cp.Variable((problem.count, problem.size))
    s = cp.Variable()
    w = _distortion(inf, _wall_forces(problem, x))
    cons = [sum(problem.blocks[i] @ x[i] for i in range(problem.count)) == problem.wrench]
    cons += [cp.norm(x[i, 1:]) <= problem.mu * x[i, 0] for i in range(problem.count)]
    cons += [cp.abs(e) <= s for e in w]
    cp.Problem(cp.Minimize(s), cons).solve(solver=cp.CLARABEL)
    needed = float(s.value)
    tight = thin.updated({"part.max_radial_deflection_m": 0.5 * needed})
    outcome = run(tight, arms=False)
    assert not outcome.feasible
    error = outcome.infeasible
    assert error.family == "deflection" and error.field == "part.max_radial_deflection_m"
    assert error.needed == pytest.approx(needed, rel=1e-6)
    assert error.ratio == pytest.approx(2.0, rel=1e-6)
    assert error.clamp in thin.clamp_names
    text = str(error)
    assert "deflection bound binds at" in text and "100 % above" in text and "frame" in text


# --- the patch model ----------------------------------------------------------------------------


def test_the_patch_model_settles_e_and_its_phi_is_cvxpys_with_the_same_ellipse():
    s = load_scenario(PAPER).updated({"fixture.contact_model": "patch"})
    outcome = run(s, arms=False)
    r, problem = outcome.result, outcome.problem
    assert r.converged and outcome.part.patch_rounds >= 2
    e = np.asarray(problem.torsion_length_m)
    # e is the felt patch's own at the answer's normal forces (a direct solve, not the table)
    direct = felt_patch(r.normal_forces_N, s.contact_radii_m, s.pad(), s.felt())
    assert np.allclose(e, direct.torsion_length_m, rtol=2e-4)
    assert 0.035 < e.min() and e.max() < 0.06  # 41 to 51 mm in the patch's own table
    # an independent model of the same soft-finger ellipse: forces, tangents and the moment m
    # about the normal in physical units, ||(f_t, m / e)|| <= mu f_n through P of Eq. 6
    N, mu = problem.count, problem.mu
    f = problem.frames
    fn, ft1, ft2, m = (cp.Variable(N) for _ in range(4))
    cost, wrench = 0, 0
    for i in range(N):
        a = mu * fn[i]
        t = cp.hstack([ft1[i], ft2[i], m[i] / e[i]])
        P = cp.bmat([[a, 0, 0, t[0]], [0, a, 0, t[1]], [0, 0, a, t[2]],
                     [t[0], t[1], t[2], a]])
        cost += problem.wp * cp.trace(P) + problem.wi * cp.tr_inv(P)
        force = fn[i] * f.normals[i] + ft1[i] * f.tangents_1[i] + ft2[i] * f.tangents_2[i]
        wrench += cp.hstack([force, cp.hstack([
            f.positions[i, 1] * force[2] - f.positions[i, 2] * force[1],
            f.positions[i, 2] * force[0] - f.positions[i, 0] * force[2],
            f.positions[i, 0] * force[1] - f.positions[i, 1] * force[0]])
            + m[i] * f.normals[i]])
    prob = cp.Problem(cp.Minimize(cost), [wrench == problem.wrench])
    prob.solve(solver=cp.CLARABEL, tol_gap_abs=1e-11, tol_gap_rel=1e-11, tol_feas=1e-11)
    assert r.objective == pytest.approx(prob.value, rel=1e-6)
    assert np.allclose(r.torsion_Nm / r.problem.scale, m.value, atol=1e-4 * np.abs(m.value).max())
    # every pad inside its ellipse with e from its patch
    ellipse = np.sqrt(r.tangential_forces_N**2 + (r.torsion_Nm / e) ** 2)
    assert (ellipse < mu * r.normal_forces_N).all()


def test_the_patch_model_differs_from_soft_with_the_fixed_e():
    base = load_scenario(PAPER)
    soft = run(base.updated({"fixture.contact_model": "soft"}), arms=False).result
    patch = run(base.updated({"fixture.contact_model": "patch"}), arms=False).result
    point = run(base, arms=False).result
    # a longer e (41 to 51 mm against 30 mm) carries the moment with less friction
    assert point.objective < patch.objective < soft.objective


# --- JSON ----------------------------------------------------------------------------------------


def test_solve_json_has_the_patch_the_deflection_and_the_part(tmp_path):
    from twin.cli import main

    out = tmp_path / "s.json"
    assert main(["solve", str(WALL_2T), "--json", str(out)]) == 0
    data = json.loads(out.read_text())
    s = load_scenario(WALL_2T)
    part = data["part"]
    assert set(part) >= {"max_radial_deflection_m", "max_stress_Pa", "binding_bound"}
    normal = np.array([c["normal_force_N"] for c in data["clamps"]])
    direct = felt_patch(normal, s.contact_radii_m, s.pad(), s.felt())
    inf = _influence(s)
    problem = s.problem()
    forces = np.array([c["force_N"] for c in data["clamps"]])
    wall_forces = np.einsum("nij,nj->ni", wall_basis(np.radians(s.angles_deg)), forces)
    w = inf.distortion_rows @ wall_forces.ravel()
    for i, clamp in enumerate(data["clamps"]):
        patch = clamp["contact_patch"]
        assert patch["peak_pressure_Pa"] == pytest.approx(direct.peak_pressure_Pa[i], rel=1e-9)
        assert patch["width_m"] == pytest.approx(direct.width_m[i], rel=1e-9)
        assert patch["torsion_length_m"] == pytest.approx(direct.torsion_length_m[i], rel=1e-9)
        assert set(patch) == {"width_m", "length_m", "area_m2", "peak_pressure_Pa",
                              "centre_of_pressure_m", "torsion_length_m"}
        assert clamp["radial_deflection_m"] == pytest.approx(w[i], rel=1e-9, abs=1e-15)
    assert part["max_radial_deflection_m"] == pytest.approx(np.abs(w).max(), rel=1e-9)
    assert part["max_radial_deflection_m"] <= s.part.max_radial_deflection_m * (1 + 1e-6)
    assert problem.count == len(data["clamps"])


def test_parts_of_twin_without_the_bounds_refuse_them_by_name(tmp_path, capsys):
    from twin.cli import main

    assert main(["solve", str(WALL_2T), "--objective", "hold"]) == 2
    err = capsys.readouterr().err
    assert "part.allowable_contact_pressure_Pa" in err and "does not take the part's bounds" in err
    assert main(["fmu", "build", str(WALL_2T), "-o", str(tmp_path / "x.fmu")]) == 2
    assert "the optimizer FMU does not take the part's bounds" in capsys.readouterr().err
    assert not (tmp_path / "x.fmu").exists()


def test_a_tighter_bound_never_lowers_phi_and_is_always_met(thin):
    free = run(thin, arms=False)
    needed = None
    last = free.result.objective
    for share in (0.95, 0.85, 0.75, 0.7):
        delta = share * free.part.max_radial_deflection_m
        o = run(thin.updated({"part.max_radial_deflection_m": delta}), arms=False)
        if not o.feasible:
            needed = o.infeasible.needed
            assert needed > delta
            break
        assert o.part.max_radial_deflection_m <= delta * (1 + 1e-6)
        assert o.result.objective >= last * (1 - 1e-9)
        last = o.result.objective
    # the least deflection that holds is below the unbounded optimum's
    assert needed is None or needed < free.part.max_radial_deflection_m


@pytest.mark.parametrize("method", ["safe-flow"])
def test_the_bounds_hold_with_another_method(thin, method):
    free = run(thin, arms=False)
    delta = 0.8 * free.part.max_radial_deflection_m
    o = run(thin.updated({"part.max_radial_deflection_m": delta}), arms=False, method=method)
    assert o.result.method == "clarabel"
    assert o.part.max_radial_deflection_m == pytest.approx(delta, rel=1e-6)

"""The hardware-aware objectives (twin.objectives) against independent cone programs (cvxpy +
Clarabel, tests/objectives_reference.py), the full Pinocchio statics and the paper example."""

import json

import numpy as np
import pytest
from conftest import ring_scenario
from objectives_reference import reference_limited, reference_min_peak

import twin
from twin.arm import FixtureArms
from twin.arm.capacity import capacity_rows, pressure_rows
from twin.cli import main
from twin.comparison import comparison_lines
from twin.errors import CapacityExceeded, InfeasibleLoad
from twin.objectives import solve_objective
from twin.objectives.solve import CAPACITY_RESERVE, PEAK_RTOL
from twin.pipeline import run
from twin.report import outcome_dict

BAR = 1e5


def _close(x, reference, rtol=1e-6):
    """Forces agree to rtol relative to the largest component."""
    np.testing.assert_allclose(x, reference, rtol=0, atol=rtol * np.abs(reference).max())


def _check_min_pressure(problem, arms, result):
    """t* and the tie-broken forces equal the cone programs on the same rows."""
    report = result.capacity
    rows = pressure_rows(problem, report.cmap)
    t_ref, _ = reference_min_peak(problem, rows)
    assert report.min_supply_pressure_Pa == pytest.approx(t_ref * rows.reference, rel=1e-7)
    assert report.t == pytest.approx(t_ref * (1 + PEAK_RTOL), rel=1e-7)
    _, x_ref = reference_limited(problem, rows, report.t)
    _close(result.x, x_ref)


def _check_limited(problem, result):
    """phi* and the forces equal the (refined, certified) cone program's on the same rows."""
    rows = capacity_rows(problem, result.capacity.cmap, 1.0 - CAPACITY_RESERVE)
    phi_ref, x_ref = reference_limited(problem, rows)
    assert result.objective == pytest.approx(phi_ref, rel=1e-9)
    _close(result.x, x_ref)


def _within_capacity(arms, result, gravity=None):
    """Pinocchio's statics of the forces: no clamp above its supply or its rod rating."""
    statics = arms.statics(result.forces_N, gravity_mps2=gravity)
    for messages in statics.limit_messages:
        assert not [m for m in messages if m.startswith(("pressure:", "cylinder force:"))]
    return statics


@pytest.fixture(scope="module")
def paper_arms(paper):
    return FixtureArms.from_scenario(paper)


@pytest.fixture(scope="module")
def least(paper, paper_arms):
    return solve_objective(paper.problem(), "min-pressure", paper_arms)


def test_min_pressure_paper_example(paper, paper_arms, least):
    """min-pressure: the cone program's t* and forces; a peak 20 % below Eq. 14's (12.26 bar)."""
    problem = paper.problem()
    assert least.converged and least.objective_kind == "min-pressure"
    _check_min_pressure(problem, paper_arms, least)
    assert least.equilibrium_residual_N < 1e-8 * problem.load_norm_N()
    statics = paper_arms.statics(least.forces_N)
    paper_peak = paper_arms.statics(twin.solve(paper).forces_N).pressure_Pa.max()
    assert paper_peak / BAR == pytest.approx(12.26, abs=0.01)
    assert statics.pressure_Pa.max() <= 0.8 * paper_peak
    assert 9.3 * BAR < statics.pressure_Pa.max() < 9.45 * BAR
    # the capacity was taken at the forces' own pose: Pinocchio's peak is the rows' t p_ref
    # (the tie-breaker's headroom, eps_t above the least supply, within the pose tolerance)
    report = least.capacity
    assert statics.pressure_Pa.max() <= report.t * 6e5 * (1 + 2e-6)
    assert statics.pressure_Pa.max() >= report.min_supply_pressure_Pa * (1 - 2e-6)


def test_paper_limited_paper_example_exits_3_with_the_least_supply(paper, paper_arms, least):
    """At the default 6 bar no delivered force holds the load: CapacityExceeded, 9.37 bar."""
    with pytest.raises(CapacityExceeded) as caught:
        solve_objective(paper.problem(), "paper-limited", paper_arms)
    error = caught.value
    assert isinstance(error, InfeasibleLoad)
    assert error.min_supply_pressure_Pa == pytest.approx(least.capacity.min_supply_pressure_Pa,
                                                         rel=1e-9)
    assert error.supply_pressure_Pa == 6e5
    printed = float(str(error).split("holds it is ")[1].split(" bar")[0])  # rounded up
    assert 0 <= printed - error.min_supply_pressure_Pa / BAR < 1e-4
    assert error.remedies and all("smallest ISO 15552 bore" in m[0]
                                  for m in error.remedies.values())


def test_paper_limited_holds_with_the_named_bores(paper):
    """The remedy works: the bores named per clamp make paper-limited feasible at 6 bar."""
    arms = FixtureArms.from_scenario(paper)
    with pytest.raises(CapacityExceeded) as caught:
        solve_objective(paper.problem(), "paper-limited", arms)
    data = paper.model_dump()
    for i, name in enumerate(paper.clamp_names):
        for message in caught.value.remedies.get(name, []):
            bore_mm = float(message.split("lever ratio 2.5: ")[1].split(" mm")[0])
            data["fixture"]["clamps"][i]["arm"] = {"bore_m": bore_mm / 1e3}
    fixed = twin.scenario_from_dict(data)
    fixed_arms = FixtureArms.from_scenario(fixed)
    result = solve_objective(fixed.problem(), "paper-limited", fixed_arms)
    assert result.converged
    _within_capacity(fixed_arms, result)


def test_paper_limited_at_10_bar(paper):
    """At 10 bar the capacity binds Eq. 14: the cone program's optimum, every arm delivers."""
    scenario = paper.updated({"arm.supply_pressure_Pa": 10e5})
    arms = FixtureArms.from_scenario(scenario)
    problem = scenario.problem()
    result = solve_objective(problem, "paper-limited", arms)
    assert result.converged and result.objective_kind == "paper-limited"
    _check_limited(problem, result)
    assert result.equilibrium_residual_N < 1e-8 * problem.load_norm_N()
    statics = _within_capacity(arms, result)
    assert statics.pressure_Pa.max() == pytest.approx(10e5, rel=1e-5)  # binding
    assert result.objective > twin.solve(problem).objective  # the limit costs phi


def _layouts(count: int, seed: int):
    rng = np.random.default_rng(seed)
    for _ in range(count):
        n = int(rng.integers(5, 9))
        gaps = rng.uniform(0.6, 1.4, size=n)
        angles = np.cumsum(360.0 * gaps / gaps.sum()) + rng.uniform(0, 360)
        wrench = rng.normal(size=6) * np.array([5e3, 5e3, 5e3, 1e3, 1e3, 1e3])
        wrench[2] -= 20e3
        yield ring_scenario(np.mod(angles, 360.0), wrench=tuple(wrench))


@pytest.mark.slow
@pytest.mark.parametrize("scenario", list(_layouts(4, seed=11)), ids=lambda s: f"{s.count}")
def test_random_ring_layouts_equal_the_cone_programs(scenario):
    """Random rings: min-pressure and paper-limited (supply between the least and Eq. 14's
    peak) equal the cone programs to 1e-6, within capacity, in equilibrium to 1e-8."""
    problem = scenario.problem()
    arms = FixtureArms.from_scenario(scenario)
    low = solve_objective(problem, "min-pressure", arms)
    _check_min_pressure(problem, arms, low)
    assert low.equilibrium_residual_N < 1e-8 * problem.load_norm_N()
    least = low.capacity.min_supply_pressure_Pa
    peak = arms.statics(twin.solve(problem).forces_N).pressure_Pa.max()
    supply = 0.5 * (least + peak) if peak > 1.05 * least else 1.2 * least
    richer = scenario.updated({"arm.supply_pressure_Pa": supply,
                               "arm.rated_pressure_Pa": max(supply, 1e6)})
    arms = FixtureArms.from_scenario(richer)
    result = solve_objective(problem, "paper-limited", arms)
    assert result.converged
    _check_limited(problem, result)
    assert result.kkt_residual < 1e-10  # the KKT residual of the limited problem itself
    assert result.equilibrium_residual_N < 1e-8 * problem.load_norm_N()
    _within_capacity(arms, result)


def test_rating_binds_before_the_supply(paper):
    """An explicit 15 kN rod rating: no force within it holds the load even at 12 bar."""
    scenario = paper.updated({"arm.supply_pressure_Pa": 12e5, "arm.rated_force_N": 15e3})
    arms = FixtureArms.from_scenario(scenario)
    with pytest.raises(CapacityExceeded) as caught:
        solve_objective(scenario.problem(), "paper-limited", arms)
    assert caught.value.min_supply_pressure_Pa < 12e5
    assert "rating" in str(caught.value)
    assert any(m.startswith("cylinder force:") for ms in caught.value.remedies.values()
               for m in ms)


def test_pipeline_reports_capacity_under_every_objective(paper):
    """JSON: objective_kind, supply_pressure_Pa, min_supply_pressure_Pa, capacity_use per clamp."""
    for kind in ("paper", "min-pressure"):
        outcome = run(paper, objective=kind, capacity=True)
        data = json.loads(json.dumps(outcome_dict(outcome)))
        assert data["objective_kind"] == kind
        assert data["supply_pressure_Pa"] == 6e5
        assert data["min_supply_pressure_Pa"] / BAR == pytest.approx(9.3665, abs=1e-3)
        use = [c["capacity_use"] for c in data["clamps"]]
        np.testing.assert_allclose(use, [c["pressure_Pa"] / 6e5 for c in data["clamps"]])
    assert 9.3665 / 6 - 1e-3 < max(use) < 9.3665 * (1 + PEAK_RTOL) / 6 + 1e-3


def test_scenario_kind_chooses_the_objective(paper):
    """[objective] kind = "min-pressure" in the scenario is what run() solves by default."""
    scenario = paper.updated({"objective.kind": "min-pressure"})
    outcome = run(scenario)
    assert outcome.result.objective_kind == "min-pressure"
    assert outcome.statics.pressure_Pa.max() < 9.45 * BAR


def test_cli_exits_3_naming_the_least_supply(root, tmp_path, capsys):
    """`twin solve --objective paper-limited` on the paper example: exit 3, the least supply
    pressure in the message and the JSON, the remedies per clamp."""
    out = tmp_path / "r.json"
    code = main(["solve", str(root / "scenarios" / "paper-15t.toml"), "--objective",
                 "paper-limited", "--json", str(out)])
    text = capsys.readouterr().out
    assert code == 3
    assert "least supply pressure that holds it is 9.36" in text
    assert "smallest ISO 15552 bore" in text
    data = json.loads(out.read_text())
    assert data["feasible"] is False and data["objective_kind"] == "paper-limited"
    assert data["min_supply_pressure_Pa"] / BAR == pytest.approx(9.3665, abs=1e-3)
    clamps = data["least_pressure"]
    assert [c["name"] for c in clamps] == [f"clamp_{i}" for i in range(1, 9)]
    assert 9.3665 / 6 - 1e-3 < max(c["capacity_use"] for c in clamps) < 9.38 / 6
    assert any(c["remedies"] for c in clamps)


def test_cli_min_pressure_exits_0_and_flags_the_clamps(root, capsys):
    """min-pressure solves the paper example (exit 0) and flags the clamps above 6 bar."""
    code = main(["solve", str(root / "scenarios" / "paper-15t.toml"), "--objective",
                 "min-pressure", "--margin"])
    text = capsys.readouterr().out
    assert code == 0
    assert "objective min-pressure" in text and "pressure: 9.37" in text
    assert "the load itself is not held at this supply" in text


def test_comparison_lines(paper):
    """twin demo's table: the three objectives, the infeasible one with its least supply."""
    lines = comparison_lines(paper)
    text = "\n".join(lines)
    for kind in ("paper", "paper-limited", "min-pressure"):
        assert kind in text
    assert "12.262" in text and "exits 3: needs 9.37 bar" in text and "10.0" in text

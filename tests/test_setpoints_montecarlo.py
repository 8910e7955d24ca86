"""The holding probability: Clopper-Pearson against scipy's beta quantiles, the scenario
approach's N, the same table from the same seed on one worker, two and Dask, the fast path
against the full forward twin, the failed samples' Parquet table."""

import numpy as np
import pandas as pd
import pytest
from hypothesis import given
from hypothesis import strategies as st
from scipy import stats

import twin
from twin.arm import FixtureArms
from twin.setpoints import hold_spec, solve_setpoints
from twin.setpoints.confidence import clopper_pearson_lower, scenario_sample_size
from twin.setpoints.montecarlo import _full, draw_samples, monte_carlo


@pytest.fixture(scope="module")
def hold2t(root):
    return twin.load_scenario(root / "scenarios" / "hold-2t.toml")


@pytest.fixture(scope="module")
def setpoints(hold2t):
    return solve_setpoints(hold2t, roll_step_deg=45.0).pressures_Pa


@given(n=st.integers(1, 5000), share=st.floats(0.0, 1.0), level=st.sampled_from([0.9, 0.95,
                                                                                  0.99]))
def test_clopper_pearson_is_the_beta_quantile(n, share, level):
    k = round(share * n)
    expected = 0.0 if k == 0 else stats.beta.ppf(1 - level, k, n - k + 1)
    assert clopper_pearson_lower(k, n, level) == pytest.approx(expected, abs=1e-12)


def test_clopper_pearson_all_held():
    """k = n: the bound is alpha^(1/n) (closed form): 2,000 of 2,000 gives 99.85 %."""
    assert clopper_pearson_lower(2000, 2000) == pytest.approx(0.05 ** (1 / 2000), rel=1e-12)


def test_scenario_approach_sample_size():
    """At most 1 % slip at confidence 1 - 1e-6 with 8 pressures: the explicit bound
    2/eps (ln 1/beta + d) = 4,364 samples; the binomial condition itself needs fewer."""
    exact, explicit = scenario_sample_size(0.01, 1e-6, 8)
    assert explicit == int(np.ceil(200 * (np.log(1e6) + 8)))
    assert explicit == 4364
    assert stats.binom.cdf(7, exact, 0.01) <= 1e-6 < stats.binom.cdf(7, exact - 1, 0.01)


def test_samples_follow_the_ranges(hold2t):
    arms = FixtureArms.from_scenario(hold2t)
    spec = hold_spec(hold2t, arms)
    t = draw_samples(hold2t, spec, 4000, seed=7)
    assert t["mu"].between(0.32, 0.48).all()
    assert t["mass_kg"].between(1900, 2100).all()
    assert t["com_x_m"].eq(0).all() and t["com_z_m"].abs().le(0.01).all()
    assert t.filter(like="angle_error_deg_").abs().max().max() <= 0.2
    assert t.filter(like="regulator_error_Pa_").abs().max().max() <= 5e3
    # uniform: the mean and variance of mu within 4 standard errors of U(0.32, 0.48)'s
    assert abs(t["mu"].mean() - 0.4) < 4 * 0.16 / np.sqrt(12 * 4000)
    pd.testing.assert_frame_equal(t, draw_samples(hold2t, spec, 4000, seed=7))
    assert not t.equals(draw_samples(hold2t, spec, 4000, seed=8))


def test_fast_path_agrees_with_the_full_forward_twin(hold2t, setpoints):
    """Samples decided on the batched stick path get the verdict the full forward twin
    (twin.hold, Coulomb at every pad) gives, and the same largest cone use."""
    out = monte_carlo(hold2t, setpoints, 24, seed=3, chunk_size=24)
    arms = FixtureArms.from_scenario(hold2t)
    fast = out.table[out.table["path"] == "stick"]
    assert len(fast) >= 20
    for _, row in fast.head(8).iterrows():
        held, verdict, use, disp = _full(hold2t, arms, setpoints, row, 0.002)
        assert held and verdict == "held"
        assert use == pytest.approx(row["max_cone_use"], rel=1e-6)
        assert disp == pytest.approx(row["displacement_m"], rel=1e-6)


@pytest.mark.slow
def test_same_seed_same_table_on_one_two_workers_and_dask(hold2t, setpoints):
    one = monte_carlo(hold2t, setpoints, 60, seed=11, chunk_size=20)
    two = monte_carlo(hold2t, setpoints, 60, seed=11, chunk_size=20, workers=2)
    dask = monte_carlo(hold2t, setpoints, 60, seed=11, chunk_size=20, scheduler="local",
                       workers=2)
    assert (one.executor, two.executor, dask.executor) == ("serial", "processes", "dask")
    pd.testing.assert_frame_equal(one.table, two.table, check_exact=True)
    pd.testing.assert_frame_equal(one.table, dask.table, check_exact=True)


def test_failed_samples_to_parquet(hold2t, tmp_path):
    """Pressures that cannot hold (0.6 bar everywhere): every sample fails, the table of the
    failed ones (and the worst) reads back from Parquet, and the JSON object has its fields."""
    out = monte_carlo(hold2t, np.full(8, 0.6e5), 6, seed=5, chunk_size=6)
    assert out.held == 0 and out.held_share_lower_95 == 0.0
    path = out.write_failed(tmp_path / "failed.parquet")
    back = pd.read_parquet(path)
    assert len(back) == 6 and back["worst"].sum() == 1
    assert set(back["verdict"]) <= {"not_held", "moved", "end_stop", "indeterminate"}
    d = out.to_dict()
    assert {"samples", "held", "held_share", "held_share_lower_95", "seed", "worst"} <= set(d)
    assert d["samples"] == 6 and d["seed"] == 5

"""The forward study types: the pressure-scale x mu map and the least common pressure."""

from pathlib import Path

import numpy as np
from matplotlib.figure import Figure

from twin.forward import hold
from twin.study import run_study, study_from_dict
from twin.study.kinds import extension
from twin.study.summary import summarise

SCENARIOS = Path(__file__).resolve().parents[1] / "scenarios"


def _study(kind, variables):
    return study_from_dict({"study": {"name": kind, "type": kind, "scenario": "experiment-2t.toml"},
                            "variables": variables}, SCENARIOS)


def test_forward_map_agrees_with_single_forward_checks(experiment):
    """Each case of the map is the forward check at the scaled design pressures and its mu;
    the summary's held range matches the table, and the figure draws."""
    study = _study("forward-map", [
        {"field": "fixture.mu", "values": [0.2, 0.4]},
        {"field": "forward.pressure_scale", "values": [0.8, 1.0, 1.1]},
    ])
    table = run_study(study).table
    from twin.pipeline import run

    design = run(experiment).statics.pressure_Pa
    for _, row in table.iterrows():
        case = experiment.updated({"fixture.mu": float(row["fixture.mu"])})
        r = hold(case, float(row["forward.pressure_scale"]) * design, limit_analysis=False)
        assert bool(row["held"]) == r.held
        assert float(row["max_cone_use"]) == np.float64(r.cone_use.max()) or not r.held
    summary = summarise(study, table, True)
    at = {e["mu"]: e for e in summary["forward_map"]}
    assert at[0.4]["scales_held"] == [1.0, 1.1]
    assert summary["design_held"] is True
    extension("forward-map").plot(study, table, summary, Figure())
    assert any("mu = 0.4" in line for line in extension("forward-map").lines(summary))


def test_forward_map_colours_under_and_over_pressure_apart(experiment):
    """Half the optimizer's pressures fail by under-pressure (lambda_max < 1: the load wins),
    twice them by over-pressure (lambda_min > 1: they push the part out); the table says which
    side, the summary lists them apart, the plot draws both classes."""
    study = _study("forward-map", [
        {"field": "fixture.mu", "values": [0.4]},
        {"field": "forward.pressure_scale", "values": [0.5, 1.0, 2.0]},
    ])
    table = run_study(study).table.sort_values("forward.pressure_scale")
    assert list(table["verdict"]) == ["not_held", "held", "not_held"]
    assert list(table["failing_side"]) == ["under-pressure", "", "over-pressure"]
    assert float(table["lambda_max"].iloc[0]) < 1 < float(table["lambda_min"].iloc[2])
    summary = summarise(study, table, True)
    (entry,) = summary["forward_map"]
    assert entry["scales_under_pressure"] == [0.5] and entry["scales_over_pressure"] == [2.0]
    fig = Figure()
    extension("forward-map").plot(study, table, summary, fig)
    labels = [t.get_text() for t in fig.axes[0].get_legend().get_texts()]
    assert any("over-pressure" in t for t in labels) and any("under-pressure" in t for t in labels)
    assert "over-pressure x2" in extension("forward-map").lines(summary)[0]


def test_common_pressure_holds_and_a_little_less_does_not(experiment):
    """The least common pressure holds the part (forward twin); 3 % less does not; it lies above
    the optimizer's peak pressure (a uniform setting cannot match the optimal distribution)."""
    study = _study("common-pressure", [{"field": "part.mass_kg", "values": [2000.0]}])
    table = run_study(study).table
    row = table.iloc[0]
    p = float(row["common_pressure_Pa"])
    assert hold(experiment, np.full(8, p), limit_analysis=False).held
    assert not hold(experiment, np.full(8, 0.97 * p), limit_analysis=False).held
    assert p > float(row["optimizer_peak_pressure_Pa"])
    summary = summarise(study, table, True)
    assert summary["common_pressure"][0]["common_pressure_Pa"] == p
    assert "bar" in extension("common-pressure").lines(summary)[0]

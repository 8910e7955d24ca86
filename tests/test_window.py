"""``twin window``: the pressure window per clamp (issue 23).

The low end is checked against the ``min-pressure`` pipeline's own full statics, the high end of
a rigid part against the cylinders' rating (ArmParameters.rated_pressure_Pa), and the wall's
bounds against the window without them (a bound can only lower the high end).
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from twin.arm.parameters import ArmParameters
from twin.cli import main
from twin.pipeline import run
from twin.scenario import load_scenario
from twin.window import pressure_window

ROOT = Path(__file__).resolve().parents[1]
EXPERIMENT = ROOT / "scenarios" / "experiment-2t.toml"
WALL_2T = ROOT / "tests" / "data" / "wall-2t.toml"


def test_experiment_2t_window_is_non_empty_for_every_clamp(tmp_path, capsys):
    out = tmp_path / "w.json"
    assert main(["window", str(EXPERIMENT), "--json", str(out)]) == 0
    data = json.loads(out.read_text())
    s = load_scenario(EXPERIMENT)
    assert [w["name"] for w in data["window"]] == list(s.clamp_names)
    least = run(s, objective="min-pressure")
    rated = ArmParameters().rated_pressure_Pa
    for w, p in zip(data["window"], least.statics.pressure_Pa):
        assert not w["empty"] and w["low_Pa"] < w["high_Pa"]
        assert w["low_Pa"] == pytest.approx(p, rel=1e-9)  # the min-pressure answer's own
        assert w["high_Pa"] == pytest.approx(rated, rel=1e-6)  # a rigid part: the rating
        assert w["high_cause"].startswith("arm rating")
        assert w["low_cause"].startswith("holding")
        assert w["low_bar"] == pytest.approx(w["low_Pa"] / 1e5)
    assert data["empty"] == []
    text = capsys.readouterr().out
    assert "low [bar]" in text and "high [Pa]" in text


def test_the_walls_bounds_lower_the_high_end_and_keep_the_low_end_holding():
    bounded = load_scenario(WALL_2T)
    free = bounded.updated({"part.max_radial_deflection_m": None,
                            "part.allowable_stress_Pa": None,
                            "part.allowable_contact_pressure_Pa": None})
    w_bounded, w_free = pressure_window(bounded), pressure_window(free)
    assert not w_bounded.empty
    for lo, hi, hi_free in zip(w_bounded.low, w_bounded.high, w_free.high):
        assert lo.pressure_Pa <= hi.pressure_Pa
        assert hi.pressure_Pa <= hi_free.pressure_Pa * (1 + 1e-9)
    causes = " ".join(h.cause for h in w_bounded.high)
    assert "wall deflection" in causes
    # the low end holds within the bounds: the bounded min-pressure answer meets them
    outcome = run(bounded, objective="min-pressure")
    assert outcome.part.max_radial_deflection_m <= bounded.part.max_radial_deflection_m * (
        1 + 1e-6)
    assert np.allclose([lo.pressure_Pa for lo in w_bounded.low], outcome.statics.pressure_Pa,
                       rtol=1e-9)


def test_a_deflection_bound_below_what_holding_needs_empties_the_window(tmp_path, capsys):
    text = WALL_2T.read_text().replace("max_radial_deflection_m = 0.0015",
                                       "max_radial_deflection_m = 0.0005")
    tight = tmp_path / "tight.toml"
    tight.write_text(text)
    assert main(["window", str(tight), "--json", str(tmp_path / "w.json")]) == 3
    err = capsys.readouterr().err
    assert "the deflection bound binds at clamp_" in err
    assert "part.max_radial_deflection_m = 0.5 mm" in err and "relief:" in err
    assert not (tmp_path / "w.json").exists()


def test_regulator_groups_get_the_intersection():
    from twin.scenario import scenario_from_dict

    data = load_scenario(EXPERIMENT).model_dump()
    for clamp, group in zip(data["fixture"]["clamps"], "AABBCCDD"):
        clamp["group"] = group
    window = pressure_window(scenario_from_dict(data))
    assert set(window.groups) == set("ABCD")
    for members, lo, hi in window.groups.values():
        assert lo.pressure_Pa == max(window.low[i].pressure_Pa for i in members)
        assert hi.pressure_Pa == min(window.high[i].pressure_Pa for i in members)

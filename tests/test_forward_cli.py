"""``twin hold``: exit codes (0 held, 3 not held, 2 bad input), the JSON fields, units."""

import json

import numpy as np
import pytest

from twin.cli import main


def test_from_solve_is_held_and_writes_the_json_fields(root, tmp_path, capsys):
    """The 2 t part at the optimizer's pressures: exit 0, the issue's JSON fields per clamp."""
    out = tmp_path / "hold.json"
    code = main(["hold", str(root / "scenarios" / "experiment-2t.toml"), "--from-solve",
                 "--json", str(out)])
    text = capsys.readouterr().out
    assert code == 0
    assert "HELD" in text and "[bar]" in text and "mm" in text and "[kN]" in text
    data = json.loads(out.read_text())
    assert data["held"] is True
    assert set(data["displacement"]) >= {"translation_m", "rotation_rad"}
    assert len(data["pressures_Pa"]) == 8
    for clamp in data["clamps"]:
        for key in ("force_N", "normal_force_N", "cone_use", "state", "target_force_N"):
            assert key in clamp
        assert clamp["state"] in ("stick", "slip")
        assert clamp["cone_use"] <= 1 + 1e-9
    assert "slip_mode" not in data


def test_too_little_pressure_exits_3_with_the_slip_mode(root, tmp_path, capsys):
    """1 bar everywhere does not hold 2 t: exit 3, slip_mode and pressure_scale_to_hold."""
    out = tmp_path / "hold.json"
    code = main(["hold", str(root / "scenarios" / "experiment-2t.toml"), "--pressures-bar",
                 ",".join(["1"] * 8), "--json", str(out)])
    assert code == 3
    assert "NOT HELD" in capsys.readouterr().out
    data = json.loads(out.read_text())
    assert data["held"] is False
    assert data["pressure_scale_to_hold"] > 1
    assert data["slip_mode"]["pads"]
    assert np.dot(data["slip_mode"]["translation_direction"], [0, 0, -1]) > 0.99


@pytest.mark.parametrize("pressures, field", [
    ("1,2,3", "--pressures-bar: needs 8"),
    ("1,1,1,1,1,1,1,nan", "--pressures-bar: value 8"),
    ("1,1,1,1,1,1,1,-2", "--pressures-bar: value 8: must be >= 0 bar"),
    ("1,1,x", "--pressures-bar: value 3"),
    ("1_0,1,1,1,1,1,1,1", "--pressures-bar: value 1"),
    ("２.６,1,1,1,1,1,1,1", "--pressures-bar: value 1"),
])
def test_bad_pressures_exit_2_naming_the_field(root, capsys, pressures, field):
    """A wrong count, NaN, a negative, a non-number or a non-ASCII spelling: exit 2, the
    option named with the value's position, no traceback."""
    code = main(["hold", str(root / "scenarios" / "experiment-2t.toml"), "--pressures-bar",
                 pressures])
    err = capsys.readouterr().err
    assert code == 2
    assert field in err and "Traceback" not in err


def test_objective_needs_from_solve(root, capsys):
    """--objective without --from-solve is bad input."""
    code = main(["hold", str(root / "scenarios" / "experiment-2t.toml"), "--pressures-bar",
                 ",".join(["2"] * 8), "--objective", "paper"])
    assert code == 2
    assert "--objective" in capsys.readouterr().err

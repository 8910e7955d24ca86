"""The hold setpoints on the command line: twin solve --objective hold (JSON fields, exit 3
with the least supply), twin hold --from-solve --objective hold [--monte-carlo], twin roll
--objective hold (argument checks)."""

import json

import pytest

from twin.cli import main


@pytest.fixture()
def paper_small(tmp_path, root):
    """paper-15t with a 25 mm tolerance: its 160 mm bores need more than the 6 bar supply."""
    text = (root / "scenarios" / "paper-15t.toml").read_text()
    path = tmp_path / "paper.toml"
    path.write_text(text + "\n[hold]\nposition_tolerance_m = 0.025\n")
    return path


def test_solve_hold_json_fields(tmp_path, root):
    out = tmp_path / "hold.json"
    code = main(["solve", str(root / "scenarios" / "experiment-2t.toml"), "--objective", "hold",
                 "--json", str(out)])
    assert code == 0
    d = json.loads(out.read_text())
    assert d["objective_kind"] == "hold"
    assert d["friction_safety"] == 1.25 and d["position_tolerance_m"] == 0.002
    for key in ("binding_case", "supply_pressure_Pa", "min_supply_pressure_Pa", "cases"):
        assert key in d
    clamp = d["clamps"][0]
    assert {"pressure_Pa", "group", "force_N", "state", "cone_use", "displacement_m"} <= set(clamp)
    assert all(c["state"] == "stick" and c["cone_use"] <= 0.8 for c in d["clamps"])
    case = d["cases"][0]
    assert {"name", "cone_margin", "displacement_m"} <= set(case)
    assert d["supply_pressure_Pa"] == 6e5 and d["min_supply_pressure_Pa"] <= 6e5


def test_solve_hold_infeasible_exits_3_with_the_least_supply(tmp_path, paper_small, capsys):
    out = tmp_path / "hold.json"
    code = main(["solve", str(paper_small), "--objective", "hold", "--json", str(out)])
    assert code == 3
    d = json.loads(out.read_text())
    assert d["binding_constraint"] == "supply" and d["binding_case"] == "static"
    assert d["min_supply_pressure_Pa"] > 6e5
    assert "least supply" in capsys.readouterr().out


def test_hold_from_solve_hold_and_monte_carlo(tmp_path, root):
    out = tmp_path / "check.json"
    table = tmp_path / "failed.parquet"
    code = main(["hold", str(root / "scenarios" / "experiment-2t.toml"), "--from-solve",
                 "--objective", "hold", "--monte-carlo", "20", "--seed", "4", "--json", str(out),
                 "--table", str(table)])
    assert code == 0
    d = json.loads(out.read_text())
    assert d["held"] and all(c["state"] == "stick" for c in d["clamps"])
    assert d["setpoints"]["objective_kind"] == "hold"
    mc = d["monte_carlo"]
    assert mc["samples"] == 20 and mc["seed"] == 4
    assert {"held", "held_share", "held_share_lower_95", "worst"} <= set(mc)
    assert table.exists()


@pytest.mark.parametrize("argv, field", [
    (["hold", "S", "--from-solve", "--workers", "2"], "--workers"),
    (["hold", "S", "--from-solve", "--monte-carlo", "0"], "--monte-carlo"),
    (["solve", "S", "--schedule"], "--schedule"),
    (["hold", "S", "--from-solve", "--monte-carlo", "2", "--table", "x.csv"], "--table"),
])
def test_argument_errors(root, argv, field, capsys):
    argv = [a if a != "S" else str(root / "scenarios" / "experiment-2t.toml") for a in argv]
    assert main(argv) == 2
    assert field in capsys.readouterr().err

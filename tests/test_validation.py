"""Issue 22: one strictness for every table (StrictTable), strict command-line numbers, strict
field paths, names, and the TOML guard that runs before the parser."""

from __future__ import annotations

import time
from typing import Annotated

import pytest
from hypothesis import given
from hypothesis import strategies as st
from pydantic import Field, ValidationError

from twin.errors import ScenarioError
from twin.forward.options import validate_table
from twin.io import MAX_NESTING, _locate, check_toml_text, parse_toml
from twin.validation import (
    StrictTable,
    parse_field_path,
    parse_number,
    parse_numbers,
    reason,
    show,
)


class Table(StrictTable):
    """Every way a table spells a number."""

    plain: float = 1.0
    bounded: Annotated[float, Field(gt=0, le=720, allow_inf_nan=False)] = 1.0
    optional: Annotated[float, Field(gt=0)] | None = None
    whole: int = 1
    flag: bool = True
    pair: tuple[float, float] = (0.0, 0.0)
    matrix: tuple[tuple[float, float], tuple[float, float]] | None = None
    per_name: dict[str, float] = Field(default_factory=dict)
    text: str = ""
    anything: object = None


@pytest.mark.parametrize("field, value, words", [
    ("plain", True, "must be a number, not the boolean true"),
    ("plain", "2e5", "must be a number, not the text '2e5'"),
    ("bounded", False, "must be a number, not the boolean false"),
    ("optional", "1e-10", "must be a number, not the text '1e-10'"),
    ("whole", True, "must be a whole number, not the boolean true"),
    ("whole", "5", "must be a whole number, not the text '5'"),
    ("whole", 5.0, "must be a whole number (got 5.0)"),
    ("flag", "yes", "must be true or false, not the text 'yes'"),
    ("flag", 1, "must be true or false (got 1)"),
    ("pair", [1.0, "2"], "element [1]"),
    ("matrix", [[1.0, 0.0], [0.0, True]], "element [1][1]"),
    ("per_name", {"a": "1"}, "element ['a']"),
])
def test_a_strict_table_refuses_what_is_not_a_number(field, value, words):
    with pytest.raises(ValidationError) as caught:
        Table.model_validate({field: value})
    error = caught.value.errors()[0]
    assert error["loc"] == (field,)
    assert words in reason(error)


def test_a_strict_table_takes_integers_for_reals_and_leaves_text_alone():
    t = Table.model_validate({"plain": 2, "bounded": 720, "optional": 3, "whole": 4,
                              "pair": [1, 2], "matrix": [[1, 0], [0, 1]], "per_name": {"a": 1},
                              "text": "x", "anything": "y"})
    assert t.plain == 2.0 and isinstance(t.plain, float) and t.pair == (1.0, 2.0)


@pytest.mark.parametrize("module, model, data, field", [
    ("twin.motion.options", "MotionOptions", {"rate_deg_per_s": True}, "motion.rate_deg_per_s"),
    ("twin.motion.options", "MotionOptions", {"settle_s": "1"}, "motion.settle_s"),
    ("twin.motion.options", "MotionOptions",
     {"inertia_kgm2": [[1, 0, 0], [0, "1", 0], [0, 0, 1]]}, "motion.inertia_kgm2"),
    ("twin.dynamics.options", "PneumaticOptions", {"squeeze_Pa": "2e5"}, "pneumatics.squeeze_Pa"),
    ("twin.dynamics.options", "PneumaticOptions", {"kp_per_Pa": True}, "pneumatics.kp_per_Pa"),
    ("twin.forward.options", "ForwardOptions", {"tolerance": "1e-10"}, "forward.tolerance"),
])
def test_motion_pneumatics_and_forward_are_as_strict_as_part(module, model, data, field):
    import importlib

    table = getattr(importlib.import_module(module), model)
    with pytest.raises(ScenarioError) as caught:
        validate_table(table, data, field.split(".")[0])
    assert caught.value.field == field
    assert "must be a number, not the" in caught.value.reason


def test_the_study_solver_table_is_strict():
    from twin.study.schema import parse_study

    base = {"study": {"name": "s", "scenario": "x.toml"},
            "variables": [{"field": "fixture.mu", "values": [0.4]}]}
    for solver, field in (({"tol": "1e-9"}, "solver.tol"), ({"max_iter": True}, "solver.max_iter")):
        with pytest.raises(ScenarioError) as caught:
            parse_study({**base, "solver": solver})
        assert caught.value.field == field


# --- numbers on the command line ---------------------------------------------------------

@pytest.mark.parametrize("text, value", [("2", 2.0), (" -1.5 ", -1.5), ("+.5", 0.5), ("2e5", 2e5),
                                         ("1E-3", 1e-3), ("7.", 7.0)])
def test_plain_decimals_are_numbers(text, value):
    assert parse_number(text, "--pressures-bar") == value


@pytest.mark.parametrize("text", ["1_0", "２.６", "٣", "inf", "nan", "-Infinity", "1e999", "0x10",
                                  "", "1,5", "2 bar", "1e", "."])
def test_what_float_would_take_but_a_user_did_not_mean_is_refused(text):
    with pytest.raises(ScenarioError) as caught:
        parse_number(text, "--pressures-bar")
    assert caught.value.field == "--pressures-bar"


def test_a_list_of_numbers_names_the_option_the_position_and_the_count():
    assert parse_numbers("1, 2,3,", "--pressures-bar") == [1.0, 2.0, 3.0]
    with pytest.raises(ScenarioError, match=r"--pressures-bar: value 2: '1_0' is not a number"):
        parse_numbers("2,1_0", "--pressures-bar")
    with pytest.raises(ScenarioError, match="needs 3 comma-separated numbers, got 2"):
        parse_numbers("2,2", "--pressures-bar", 3)
    with pytest.raises(ScenarioError, match="value 2 of '1,,2' is empty"):
        parse_numbers("1,,2", "--pressures-bar")


# --- field paths and boundaries ----------------------------------------------------------

def test_field_paths_are_read_strictly():
    assert parse_field_path("fixture.clamps[2].angle_deg") == ["fixture", "clamps", 2, "angle_deg"]
    assert parse_field_path("a[0][1].b") == ["a", 0, 1, "b"]
    for bad in ("fixture.clamps[x].angle_deg", "fixture.clamps[0.angle_deg",
                "fixture.clamps[-1].angle_deg", "fixture..mu", ".mu", "mu.", "a[]", "a[1"):
        with pytest.raises(ScenarioError) as caught:
            parse_field_path(bad)
        assert caught.value.field == bad


def test_scenario_updated_refuses_a_negative_or_missing_clamp(paper):
    with pytest.raises(ScenarioError, match="a negative index"):
        paper.updated({"fixture.clamps[-1].angle_deg": 10.0})
    with pytest.raises(ScenarioError, match="numbered 0 to 7"):
        paper.updated({"fixture.clamps[8].angle_deg": 10.0})
    assert paper.updated({"fixture.clamps[7].angle_deg": 330.0}).angles_deg[7] == 330.0


@given(st.floats(allow_nan=False, allow_infinity=False))
def test_a_printed_boundary_reads_back_to_itself(x):
    assert float(show(x)) == x


# --- the TOML guard ----------------------------------------------------------------------

def _guards(text: str) -> bool:
    try:
        check_toml_text(text, "f")
        return False
    except ScenarioError:
        return True


def _exact(text: str) -> bool:
    try:
        _locate(text, "f")
        return False
    except ScenarioError:
        return True


TOKENS = st.sampled_from(["[", "]", "{", "}", ".", "a", "1", "1" * 4301, "=", ",", "\n", " ",
                          '"', "'", '"""', "'''", "#", "\\", "_"])


@given(st.lists(TOKENS, max_size=80))
def test_the_fast_guard_refuses_exactly_what_the_token_scan_refuses(tokens):
    text = "".join(tokens)
    assert _guards(text) == _exact(text)


@given(st.text(alphabet=st.sampled_from(list("[]{}.=,#'1a \\")), max_size=400))
def test_nothing_inside_a_string_or_comment_counts(body):
    body = body.replace("'", "")
    for text in (f'x = """{body.replace(chr(92), "")}"""\n', f"x = '''{body}'''\n",
                 f"# {body}\n", f"x = '{body}'\n"):
        assert not _guards(text.replace("\n", " ") + "\n" if text.startswith("#") else text)


@pytest.mark.parametrize("depth", [MAX_NESTING, MAX_NESTING + 1])
def test_the_guard_agrees_with_validation_on_depth(depth):
    """A key of 16 parts and 16 nested arrays parse; one more of either is refused."""
    key = ".".join(["a"] * depth) + " = 1\n"
    arrays = "x = " + "[" * depth + "]" * depth + "\n"
    assert _guards(key) == (depth > MAX_NESTING)
    assert _guards(arrays) == (depth > MAX_NESTING)
    if depth <= MAX_NESTING:
        parse_toml(key, "f")
        parse_toml(arrays, "f")


def test_a_dotted_key_of_100000_parts_is_refused_before_the_parser_sees_it():
    """tomllib is quadratic in a key's depth (13 GB in 2 min for this 200 kB key): the guard
    refuses it in about the time the parser takes for a thousandth of it."""
    deep = ".".join(["a"] * 100_000) + " = 1\n"
    small = "\n".join(f"k{i} = {i}" for i in range(1000)) + "\n"
    t0 = time.perf_counter()
    parse_toml(small, "f")
    parser = time.perf_counter() - t0
    t0 = time.perf_counter()
    with pytest.raises(ScenarioError, match="line 1: a dotted key of more than 16 parts"):
        parse_toml(deep, "f")
    assert time.perf_counter() - t0 < 200 * max(parser, 1e-3)

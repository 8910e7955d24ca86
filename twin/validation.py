"""One strictness for every input: plain-words errors, strict numbers, field paths, names.

* :func:`field_name` and :func:`reason` turn pydantic's validation errors into the field as
  written in the file (``fixture.clamps[2].angle_deg``) and the reason in a user's words.
* :class:`StrictTable` is the base of every table of a scenario or study file (``[part]``,
  ``[motion]``, ``[pneumatics]``, ``[forward]``, the study's ``[solver]``, ...): unknown
  fields are errors, and a number is a number: a string (``"2e5"``) or a boolean (``true``)
  where a number belongs is refused, not converted; a whole number (TOML integer) is
  accepted where a real number belongs, a real where a whole number belongs is not.
* :func:`parse_number` and :func:`parse_numbers` read numbers given on the command line with
  the same strictness (plain ASCII decimals: no ``1_0``, no full-width digits, no inf/nan).
* :func:`parse_field_path` reads a dotted field (``fixture.clamps[2].angle_deg``) strictly.
* :func:`check_name` refuses names that no file, table or recording can carry.
* :func:`show` prints a number with every digit it has (``3.0000001``, not ``3``), for
  messages about a boundary.
"""

from __future__ import annotations

import math
import re
import types
import typing
from typing import Annotated, Any

from pydantic import BaseModel, ConfigDict, Field, field_validator
from pydantic_core import PydanticCustomError

# pydantic appends a union member's type to the location ("values.0.bool"); it is no field.
_UNION_MEMBERS = {"bool", "int", "float", "str"}


class FieldError(ValueError):
    """A cross-field error raised inside a model validator, with the field it belongs to.

    pydantic reports a model validator's error at the model; :func:`located` recovers the
    field named here.
    """

    def __init__(self, field: str, reason: str):
        self.field, self.reason = field, reason
        super().__init__(reason)


def located(error: dict) -> FieldError | None:
    """The :class:`FieldError` behind a pydantic error, if a validator raised one."""
    cause = error.get("ctx", {}).get("error")
    return cause if isinstance(cause, FieldError) else None


def field_name(loc: tuple, root: str = "scenario") -> str:
    """Dotted path of a pydantic error location: ``("fixture", "clamps", 2, "mu")`` ->
    ``"fixture.clamps[2].mu"``; ``root`` when the location is empty."""
    name = ""
    for item in loc:
        if isinstance(item, int):
            name += f"[{item}]"
        elif item not in _UNION_MEMBERS:
            name += ("." if name else "") + str(item)
    return name or root


def show(value) -> str:
    """A number with all its digits (the shortest text that reads back to it): ``3.0000001``,
    ``15000``, ``1e-300``; so that a printed boundary is on its stated side."""
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        return repr(value)
    if isinstance(value, int):
        return str(value) if abs(value) < 10**21 else f"{float(value):.17g}"
    return repr(float(value)).removesuffix(".0")


def _given(value) -> str:
    if isinstance(value, bool):
        return f"not the boolean {str(value).lower()}"
    if isinstance(value, str):
        return f"not the text {value!r} (write it without quotes)"
    return f"got {value!r}"


def reason(error: dict) -> str:
    """What is wrong, in words a user of the file reads (not pydantic's type names)."""
    kind, message = error["type"], error["msg"]
    if kind == "missing":
        return "is required but missing"
    if kind == "extra_forbidden":
        return "is not a known field (check its spelling)"
    if kind == "finite_number":
        return f"must be a finite number (got {error.get('input')!r})"
    if kind in ("float_type", "int_type", "bool_type", "int_from_float"):
        given = error.get("input")
        what = {"float_type": "a number", "bool_type": "true or false"}.get(kind, "a whole number")
        if isinstance(given, (bool, str)):
            return f"must be {what}, {_given(given)}"
        return f"must be {what} (got {given!r})"
    if kind in ("less_than_equal", "greater_than_equal", "less_than", "greater_than"):
        return f"{message[0].lower()}{message[1:]} (got {show(error.get('input'))})"
    message = message.removeprefix("Value error, ")
    return message[0].lower() + message[1:] if message else kind


# --- strict numbers in every table -------------------------------------------------------

def _numeric_kind(annotation) -> str | None:
    """``"float"``, ``"int"`` or ``"bool"`` if a field of this annotation holds only that
    kind of scalar (None allowed beside it), else None; ``"skip"`` if pydantic's own strict
    mode already guards it."""
    origin = typing.get_origin(annotation)
    if origin is Annotated:
        base, *extra = typing.get_args(annotation)
        if any(getattr(m, "strict", None) is True for m in extra):
            return "skip"
        return _numeric_kind(base)
    if annotation is bool:
        return "bool"
    if annotation is int:
        return "int"
    if annotation is float:
        return "float"
    if origin in (typing.Union, types.UnionType):
        kinds = {_numeric_kind(a) for a in typing.get_args(annotation) if a is not type(None)}
        return kinds.pop() if len(kinds) == 1 else None
    return None


def _strict_error(kind: str, value, where: str):
    what = {"float": "a number", "int": "a whole number", "bool": "true or false"}[kind]
    at = f" (element {where})" if where else ""
    if kind == "bool" or isinstance(value, (bool, str)):
        type_ = f"{kind}_type"
        text = f"must be {what}, {_given(value)}{at}"
    else:
        type_ = "int_type"
        text = f"must be {what} (got {value!r}){at}"
    return PydanticCustomError(type_ if not where else "strict_number", text)


def _check_strict(annotation, value, where: str = "") -> None:
    """Raise if ``value`` (or an element of it) is a string or boolean where the annotation
    wants a number, a non-boolean where it wants a boolean, a real where it wants an int."""
    kind = _numeric_kind(annotation)
    if kind == "skip" or value is None:
        return
    if kind is not None:
        if kind == "bool":
            bad = not isinstance(value, bool)
        elif isinstance(value, (bool, str)):
            bad = True
        else:
            bad = kind == "int" and isinstance(value, float)
        if bad:
            raise _strict_error(kind, value, where)
        return
    origin = typing.get_origin(annotation)
    if origin is Annotated:
        _check_strict(typing.get_args(annotation)[0], value, where)
    elif origin in (typing.Union, types.UnionType):
        members = [a for a in typing.get_args(annotation) if a is not type(None)]
        containers = [a for a in members if typing.get_origin(a) in (tuple, list, dict)]
        if len(containers) == 1 and len(members) == 1:
            _check_strict(containers[0], value, where)
    elif origin in (tuple, list) and isinstance(value, (list, tuple)):
        args = typing.get_args(annotation)
        if origin is tuple and args and args[-1] is not Ellipsis:
            pairs = zip(args, value)
        else:
            pairs = ((args[0] if args else Any, v) for v in value)
        for i, (item, v) in enumerate(pairs):
            _check_strict(item, v, f"{where}[{i}]")
    elif origin is dict and isinstance(value, dict):
        args = typing.get_args(annotation)
        if len(args) == 2:
            for key, v in value.items():
                _check_strict(args[1], v, f"{where}[{key!r}]")


class StrictTable(BaseModel):
    """Base of every input table: unknown fields refused, numbers strict (see the module doc).

    The strictness holds for every field a subclass declares, however it spells its type
    (``float``, ``Annotated[float, Field(gt=0)]``, ``tuple[float, float] | None``, ``int``,
    ``bool``): a before-validator checks the raw value against the annotation.
    """

    model_config = ConfigDict(extra="forbid", frozen=True, allow_inf_nan=False)

    @field_validator("*", mode="before")
    @classmethod
    def _strict_numbers(cls, value, info):
        annotation = _strict_plan(cls, info.field_name)
        if annotation is not None and value is not None:
            _check_strict(annotation, value)
        return value


_PLANS: dict[tuple[type, str], Any] = {}


def _strict_plan(cls: type, name: str):
    """The annotation to check a field's raw value against, or None when nothing needs checking
    (pydantic's own strict mode guards it, or it holds no numbers); cached per class and field,
    so a scenario of 10,000 clamps pays for the look-up once."""
    key = (cls, name)
    if key not in _PLANS:
        field = cls.model_fields.get(name)
        plan = None
        if field is not None and not any(getattr(m, "strict", None) is True
                                         for m in field.metadata):
            plan = field.annotation if _holds_numbers(field.annotation) else None
        _PLANS[key] = plan
    return _PLANS[key]


def _holds_numbers(annotation) -> bool:
    kind = _numeric_kind(annotation)
    if kind == "skip":
        return False
    if kind is not None:
        return True
    return any(_holds_numbers(a) for a in typing.get_args(annotation)
               if a is not Ellipsis and not isinstance(a, (str, int)))


Finite = Annotated[float, Field(strict=True, allow_inf_nan=False)]
Positive = Annotated[float, Field(strict=True, gt=0, allow_inf_nan=False)]
NonNegative = Annotated[float, Field(strict=True, ge=0, allow_inf_nan=False)]
"""Strict real numbers for tables (TOML integers accepted; strings, booleans, NaN refused)."""


# --- numbers on the command line ---------------------------------------------------------

_DECIMAL = re.compile(r"[+-]?(?:[0-9]+(?:\.[0-9]*)?|\.[0-9]+)(?:[eE][+-]?[0-9]+)?")


def parse_number(text: str, field: str) -> float:
    """A finite number written in plain ASCII decimal (``2``, ``-1.5``, ``2e5``).

    Refuses what Python's ``float`` would accept but a user did not mean as a number:
    ``1_0``, full-width or other non-ASCII digits (``２.６``), ``inf``, ``nan``, and values
    that overflow.

    Raises:
        ScenarioError: naming ``field`` (e.g. ``--pressures-bar``) and the text.
    """
    from .errors import ScenarioError

    stripped = text.strip()
    if not _DECIMAL.fullmatch(stripped):
        raise ScenarioError(field, f"{stripped!r} is not a number (write digits 0-9, an "
                                   "optional sign, point and exponent: 2, 1.5, 2e5)")
    value = float(stripped)
    if not math.isfinite(value):
        raise ScenarioError(field, f"{stripped!r} is beyond the largest number (about 1.8e308)")
    return value


def parse_numbers(text: str, field: str, count: int | None = None) -> list[float]:
    """Comma-separated numbers (:func:`parse_number` each); ``count`` of them if given.

    Raises:
        ScenarioError: naming ``field``, the position of a bad value, or the count.
    """
    from .errors import ScenarioError

    pieces = text.split(",")
    if pieces and not pieces[-1].strip():
        pieces = pieces[:-1]  # a trailing comma
    values = []
    for i, piece in enumerate(pieces):
        if not piece.strip():
            raise ScenarioError(field, f"value {i + 1} of {text!r} is empty")
        try:
            values.append(parse_number(piece, field))
        except ScenarioError as exc:
            raise ScenarioError(field, f"value {i + 1}: {exc.reason}") from None
    if not values:
        raise ScenarioError(field, "needs comma-separated numbers, got none")
    if count is not None and len(values) != count:
        raise ScenarioError(field, f"needs {count} comma-separated numbers, got {len(values)}")
    return values


# --- dotted field paths -----------------------------------------------------------------

_PATH_PART = re.compile(r"([A-Za-z_][A-Za-z0-9_]*)((?:\[[0-9]+\])*)")
_INDEX = re.compile(r"\[([0-9]+)\]")


def parse_field_path(path: str) -> list[str | int]:
    """``"fixture.clamps[2].angle_deg"`` -> ``["fixture", "clamps", 2, "angle_deg"]``.

    Keys are names (letters, digits, ``_``); an index is a whole number 0, 1, ... in
    brackets (no ``[-1]``: the last clamp is named by its number).

    Raises:
        ScenarioError: naming ``path``, with what is wrong in it.
    """
    from .errors import ScenarioError

    if not isinstance(path, str) or not path:
        raise ScenarioError(str(path) or "field", "is not a field name (empty)")
    parts: list[str | int] = []
    for piece in path.split("."):
        match = _PATH_PART.fullmatch(piece)
        if match is None:
            negative = re.search(r"\[\s*-", piece)
            why = ("a negative index is not a clamp number (count from 0)" if negative else
                   f"{piece!r} is not a name with optional [index] (e.g. clamps[2])")
            raise ScenarioError(path, f"is not a dotted field such as "
                                      f"fixture.clamps[2].angle_deg: {why}")
        parts.append(match.group(1))
        parts += [int(i) for i in _INDEX.findall(match.group(2))]
    return parts


# --- names ------------------------------------------------------------------------------

MAX_NAME_LENGTH = 200
"""Longest name accepted (a clamp's, a study's): it becomes file names and table columns."""


def check_name(name: str, *, file_name: bool = False) -> str:
    """``name`` if it is printable text of at most :data:`MAX_NAME_LENGTH` characters.

    With ``file_name``, it must also be usable as one file name inside a folder: no ``/``
    or ``\\``, not ``.`` or ``..``, not starting with ``.`` or ``-``.

    Raises:
        ValueError: with the reason, for a pydantic validator (which adds the field).
    """
    if not name.strip():
        raise ValueError("must not be empty or blank")
    if len(name) > MAX_NAME_LENGTH:
        raise ValueError(f"is {len(name)} characters long; at most {MAX_NAME_LENGTH}")
    bad = next((c for c in name if not c.isprintable()), None)
    if bad is not None:
        raise ValueError(f"holds the control character {bad!r}; use printable text")
    if file_name:
        if "/" in name or "\\" in name:
            raise ValueError(f"{name!r} holds a path separator: a name is one file name "
                             "(results go into --out, or results/<name>)")
        if name.startswith((".", "-")):
            raise ValueError(f"{name!r} starts with {name[0]!r}; start it with a letter or digit")
    return name

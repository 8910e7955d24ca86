"""Study files (TOML): what to vary, how to sample it, and how to run it (pydantic).

A study names a base scenario and a list of variables. Each variable is a dotted
scenario field (``fixture.mu``, ``fixture.clamps[2].angle_deg``) or a derived
variable (:mod:`twin.study.derived`: ``roll_deg``, ``failed_clamp``,
``out_of_round_m``) and takes its values from exactly one of

* ``values = [...]``: a list;
* ``grid = {start, stop, num}`` or ``grid = {start, stop, step}``: evenly spaced, ends included;
* ``range = [low, high]``: sampled jointly with the other ranged variables by
  :mod:`scipy.stats.qmc` as set in ``[sample]``.

Cases are the Cartesian product of the listed and gridded variables (the first
varies slowest) with the sample points. Parsing only: nothing is computed here.
Every error is a :class:`~twin.errors.ScenarioError` naming the field
(``variables[1].grid.num``) and the reason.
"""

from __future__ import annotations

import math
from typing import Annotated, Literal

from pydantic import Field, ValidationError, field_validator, model_validator

from ..errors import ScenarioError
from ..validation import FieldError, StrictTable, check_name, field_name, located, reason
from .kinds import EXTENSIONS

Finite = Annotated[float, Field(allow_inf_nan=False)]
Value = bool | int | float | str
_At = FieldError  # a cross-field error, with the field it belongs to

MAX_CASES = 2**20
"""Most cases a study may have (1,048,576, a Sobol sample of 2^20): checked on the file,
before any case table is built; a larger sweep is several studies."""

BUILT_IN_TYPES = ("rolling", "friction", "clamp-failure", "tolerance", "layout", "sweep")
STUDY_TYPES = (*BUILT_IN_TYPES, *EXTENSIONS)
"""Study types: the built-in sweeps (plots in :mod:`twin.study.plots`) and the extension
types of :mod:`twin.study.kinds`."""


class _Table(StrictTable):
    """A study table: unknown fields refused, strict numbers (:class:`StrictTable`)."""


class Grid(_Table):
    """Evenly spaced values, ``start`` to ``stop`` included: ``num`` of them or ``step`` apart."""

    start: Finite
    stop: Finite
    num: int | None = Field(None, ge=1, le=MAX_CASES)
    step: Finite | None = Field(None, gt=0)

    @model_validator(mode="after")
    def _one_spacing(self):
        if (self.num is None) == (self.step is None):
            raise ValueError("give exactly one of num and step")
        if self.stop < self.start:
            raise ValueError(f"stop ({self.stop:g}) must not be below start ({self.start:g})")
        if self.step is not None and not (self.stop - self.start) / self.step < MAX_CASES:
            raise FieldError("step", f"{self.step:g} from {self.start:g} to {self.stop:g} gives "
                                     f"more than {MAX_CASES} values (a study has at most "
                                     f"{MAX_CASES} cases)")
        return self

    @property
    def count(self) -> int:
        """How many values the grid has (:func:`twin.study.cases.grid_values`)."""
        if self.num is not None:
            return self.num
        return math.floor((self.stop - self.start) / self.step * (1 + 1e-12) + 1e-9) + 1


class Link(_Table):
    """A field following a variable: field = factor * value + offset (e.g. the opposite clamp)."""

    field: str
    factor: Finite = 1.0
    offset: Finite = 0.0


class Variable(_Table):
    """One varied quantity and where its values come from."""

    field: str = Field(description="Dotted scenario field or derived variable name")
    name: str | None = Field(None, description="Column name in the table (default: field)")
    label: str | None = Field(None, description="Axis label in plots, with its unit")
    values: list[Value] | None = Field(None, min_length=1)
    grid: Grid | None = None
    range: tuple[Finite, Finite] | None = None
    links: list[Link] = Field(default_factory=list)

    @model_validator(mode="after")
    def _one_source(self):
        given = [k for k in ("values", "grid", "range") if getattr(self, k) is not None]
        if len(given) != 1:
            raise ValueError(
                "give exactly one of values, grid and range"
                + (f" (got {', '.join(given)})" if given else "")
            )
        if self.range is not None and not self.range[0] < self.range[1]:
            raise ValueError(f"range must be [low, high] with low < high (got {list(self.range)})")
        return self

    @property
    def column(self) -> str:
        return self.name or self.field

    @property
    def count(self) -> int | None:
        """Values of a listed or gridded variable; None for a ranged one (the sample's n)."""
        if self.values is not None:
            return len(self.values)
        return None if self.grid is None else self.grid.count


class Sample(_Table):
    """Quasi-random sample of the ranged variables (scipy.stats.qmc)."""

    method: Literal["sobol", "halton", "lhs"] = "sobol"
    n: int = Field(ge=1, le=MAX_CASES, description="Number of sample points")
    seed: int = 0
    scramble: bool = True

    @model_validator(mode="after")
    def _sobol_power_of_two(self):
        if self.method == "sobol" and self.n & (self.n - 1):
            raise ValueError(
                f"n = {self.n} is not a power of two; a Sobol sequence keeps its balance "
                f"only for n = 2^m (try {1 << self.n.bit_length()}) or use method = 'halton'"
            )
        return self


class SolverOptions(_Table):
    """Options of the Newton solver (the core's defaults when absent)."""

    tol: Annotated[float, Field(gt=0, lt=1)] | None = None
    max_iter: int | None = Field(None, ge=1)


class RunOptions(_Table):
    """How cases are batched."""

    chunk_size: int = Field(1000, ge=1, description="Cases per task (Dask costs ~3 ms a task)")
    arms: bool = Field(True, description="Run the arm statics (pressures)")


class Search(_Table):
    """Layout search: minimise the worst value of a column over a set of load cases."""

    objective: str = Field(
        "peak_pressure_Pa", description="Column whose maximum over the load cases is minimised"
    )
    load_cases: list[str] = Field(min_length=1, description="Variables that form the load set")
    min_gap_deg: Finite = Field(10.0, ge=0, description="Smallest angle between two clamps [deg]")
    refine: Literal["nelder-mead", "none"] = "nelder-mead"
    candidates: list[dict[str, Finite]] = Field(
        default_factory=list,
        description="Layouts to evaluate for comparison: parameter column -> value",
    )
    starts: int = Field(
        3, ge=1, description="Nelder-Mead runs, from the best distinct grid layouts"
    )
    max_evaluations: int = Field(90, ge=1, description="Layout evaluations of all runs together")


class Record(_Table):
    """Cases to record (twin.record, Rerun) after the study."""

    cases: list[int] = Field(default_factory=list, description="Case numbers to record")
    worst: str | None = Field(
        None, description="Also record the case with the largest value of this column"
    )


class Header(_Table):
    """The ``[study]`` table."""

    name: str = Field(min_length=1, description="One file name: results/<name>, <name>.png")
    type: Literal[STUDY_TYPES] = "sweep"
    description: str = ""
    scenario: str = Field(description="Base scenario TOML, relative to the study file")
    overrides: dict[str, object] = Field(
        default_factory=dict, description="Dotted fields set on the base"
    )
    assumptions: list[str] = Field(default_factory=list)

    @field_validator("name")
    @classmethod
    def _one_file_name(cls, name: str) -> str:
        return check_name(name, file_name=True)


class StudyFile(_Table):
    """A whole study file, as parsed."""

    study: Header
    variables: list[Variable] = Field(min_length=1)
    sample: Sample | None = None
    solver: SolverOptions = Field(default_factory=SolverOptions)
    run: RunOptions = Field(default_factory=RunOptions)
    search: Search | None = None
    record: Record = Field(default_factory=Record)

    @model_validator(mode="after")
    def _consistent(self):
        columns = [v.column for v in self.variables]
        for i, c in enumerate(columns):
            if c in columns[:i]:
                raise _At(
                    f"variables[{i}].field",
                    f"{c!r} is varied twice; give it once or set another name",
                )
        ranged = [v for v in self.variables if v.range is not None]
        if ranged and self.sample is None:
            raise _At(
                "sample", f"variables with range ({ranged[0].field}) need a [sample] table with n"
            )
        if self.sample is not None and not ranged:
            raise _At("sample", "no variable has a range to sample")
        total = self.sample.n if ranged else 1
        for i, v in enumerate(self.variables):
            if v.count is not None:
                total *= v.count
                if total > MAX_CASES:
                    raise _At(f"variables[{i}]", f"{v.column!r} brings the study to "
                              f"{total:.3g} cases (more with the variables after it); a study "
                              f"has at most {MAX_CASES} cases: split it, or sample ranges")
        if self.study.type == "layout" and self.search is None:
            raise _At("search", "a layout study needs a [search] table (objective, load_cases)")
        if self.search is not None:
            for j, name in enumerate(self.search.load_cases):
                if name not in columns:
                    raise _At(f"search.load_cases[{j}]", f"{name!r} is not a variable of the study")
            layout = [c for c in columns if c not in self.search.load_cases]
            for j, candidate in enumerate(self.search.candidates):
                if sorted(candidate) != sorted(layout):
                    raise _At(
                        f"search.candidates[{j}]",
                        f"must give exactly the layout parameters "
                        f"{layout} (got {sorted(candidate)})",
                    )
        return self


def parse_study(data: dict) -> StudyFile:
    """Validate a parsed study file; raises ScenarioError naming the first bad field."""
    try:
        return StudyFile.model_validate(data)
    except ValidationError as exc:
        first = exc.errors()[0]
        cause = located(first)
        if cause is not None:  # raised by a validator: its field, relative to the table's
            at = field_name(first["loc"], root="")
            raise ScenarioError(f"{at}.{cause.field}" if at else cause.field,
                                cause.reason) from exc
        why = reason(first)
        if first["loc"] and first["loc"][-1] in ("bool", "int", "float", "str"):
            why = f"must be a number, a string or a boolean (got {first.get('input')!r})"
        raise ScenarioError(field_name(first["loc"], root="study"), why) from exc

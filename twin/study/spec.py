"""A loaded study: the parsed file, its base scenario, and a fingerprint for resuming.

:func:`load_study` reads the TOML, validates it (:mod:`twin.study.schema`),
loads the base scenario relative to the study file, applies ``overrides``, and
checks every variable against that scenario (the field exists, its extreme
values give a valid scenario), so a bad study fails before any case runs.
"""

from __future__ import annotations

import hashlib
import json
from dataclasses import dataclass
from functools import cached_property
from importlib.metadata import PackageNotFoundError, version
from pathlib import Path

from ..errors import ClampSpacingError, ScenarioError
from ..scenario import Scenario, load_scenario
from ..validation import parse_field_path
from .derived import DERIVED, apply_fixture
from .schema import StudyFile, Variable, parse_study


@dataclass(frozen=True)
class Study:
    """A validated study.

    Attributes:
        file: The parsed study file.
        base: The base scenario with ``study.overrides`` applied.
        source: Path of the study file (None if built from a dict).
    """

    file: StudyFile
    base: Scenario
    source: Path | None = None

    @property
    def name(self) -> str:
        return self.file.study.name

    @property
    def type(self) -> str:
        return self.file.study.type

    @property
    def variables(self) -> list[Variable]:
        return self.file.variables

    @property
    def links(self) -> dict[str, list[tuple[str, float, float]]]:
        """Variable field -> [(linked field, factor, offset)]."""
        return {v.field: [(k.field, k.factor, k.offset) for k in v.links] for v in self.variables}

    @cached_property
    def fingerprint(self) -> str:
        """sha256 of the study and its base scenario: a results store belongs to one fingerprint."""
        payload = json.dumps(
            {
                "twin": _twin_version(),
                "study": self.file.model_dump(mode="json"),
                "base": self.base.model_dump(mode="json"),
            },
            sort_keys=True,
        )
        return hashlib.sha256(payload.encode()).hexdigest()


def _twin_version() -> str:
    try:
        return version("twin")
    except PackageNotFoundError:
        return "unknown"


def _extremes(v: Variable) -> list:
    if v.values is not None:
        numbers = [x for x in v.values if isinstance(x, (int, float)) and not isinstance(x, bool)]
        others = [x for x in v.values if x not in numbers]
        return ([min(numbers), max(numbers)] if numbers else []) + others
    if v.grid is not None:
        return [v.grid.start, v.grid.stop]
    return list(v.range)


def _check_path(path: str, where: str) -> None:
    try:
        parse_field_path(path)
    except ScenarioError as exc:
        raise ScenarioError(where, f"{path!r} {exc.reason}") from None


def check_variables(study_file: StudyFile, base: Scenario) -> None:
    """Each variable's field exists and its extreme values give a valid scenario."""
    links = {
        v.field: [(k.field, k.factor, k.offset) for k in v.links] for v in study_file.variables
    }
    for i, v in enumerate(study_file.variables):
        where = f"variables[{i}].field"
        if v.field in DERIVED:
            if v.links:
                raise ScenarioError(
                    f"variables[{i}].links", f"a derived variable ({v.field}) takes no links"
                )
            if v.field == "roll_deg" and base.load.gravity_mps2 is None:
                raise ScenarioError(where, "roll_deg needs load.gravity_mps2 in the base scenario")
        elif "." not in v.field:
            known = ", ".join(DERIVED)
            raise ScenarioError(
                where,
                f"{v.field!r} is neither a dotted scenario field nor a derived "
                f"variable (known: {known})",
            )
        else:
            _check_path(v.field, where)
        for j, link in enumerate(v.links):
            _check_path(link.field, f"variables[{i}].links[{j}].field")
        for value in _extremes(v):
            try:
                apply_fixture(base, {v.field: value}, {v.field: links[v.field]})
            except ScenarioError as exc:
                if isinstance(exc, ClampSpacingError):
                    continue  # two pads on one spot is a case outcome, not bad input
                raise ScenarioError(
                    where, f"{v.field} = {value!r} gives a bad scenario: {exc.field}: {exc.reason}"
                ) from exc


def study_from_dict(data: dict, base_dir: Path | str = ".", source: Path | None = None) -> Study:
    """Validate a parsed study; the scenario path is relative to ``base_dir``."""
    study_file = parse_study(data)
    path = Path(base_dir) / study_file.study.scenario
    try:
        base = load_scenario(path)
    except ScenarioError as exc:
        raise ScenarioError("study.scenario", f"{exc.field}: {exc.reason}") from exc
    if study_file.study.overrides:
        try:
            base = base.updated(dict(study_file.study.overrides))
        except ScenarioError as exc:
            raise ScenarioError(f"study.overrides.{exc.field}", exc.reason) from exc
    if study_file.run.arms:
        from ..arm.parameters import scenario_arm_parameters

        try:
            scenario_arm_parameters(base)  # a bad [arm] is bad input, not a case outcome
        except ScenarioError as exc:
            raise ScenarioError("study.scenario", f"{exc.field}: {exc.reason}") from exc
    check_variables(study_file, base)
    return Study(study_file, base, source)


def load_study(path: str | Path) -> Study:
    """Read and validate a study TOML file.

    Raises:
        ScenarioError: the file is missing or not TOML, or a field is wrong (the error names it).
    """
    from ..io import read_toml

    path = Path(path)
    data = read_toml(path, "study file")
    return study_from_dict(data, path.parent, path.resolve())

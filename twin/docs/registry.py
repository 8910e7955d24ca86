"""The named sections: each region of the docs is filled by one function registered here.

``@section("name")`` registers a function ``(runs: Runs) -> str`` that returns the Markdown of
the region ``name`` (:mod:`twin.docs.regions`); ``@document("docs/x.md")`` one that returns a
whole generated file. Both take the :class:`~twin.docs.compare.Tolerance` within which a
committed number still counts as today's (default: printed exactly alike). Sections get
every number from ``runs`` (:class:`twin.docs.runs.Runs`), which computes each run once per
generator run, so two sections quoting one figure quote the same run.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

from .compare import EXACT, Tolerance


@dataclass(frozen=True)
class Section:
    """A generator of one region (``document is None``) or of one whole file."""

    name: str
    make: Callable
    tolerance: Tolerance = EXACT
    document: str | None = None  # the file, relative to the project root

    @property
    def summary(self) -> str:
        return (self.make.__doc__ or "").strip().splitlines()[0] if self.make.__doc__ else ""


SECTIONS: dict[str, Section] = {}
"""Name -> section, in the order they were registered."""


def _register(item: Section) -> None:
    if item.name in SECTIONS:
        raise ValueError(f"twin.docs: two sections named {item.name!r}")
    SECTIONS[item.name] = item


def section(name: str, tolerance: Tolerance = EXACT):
    """Register ``make(runs) -> str`` as the generator of the region ``name``."""

    def register(make):
        _register(Section(name, make, tolerance))
        return make

    return register


def document(path: str, name: str | None = None, tolerance: Tolerance = EXACT):
    """Register ``make(runs) -> str`` as the generator of the whole file ``path``."""

    def register(make):
        _register(Section(name or path, make, tolerance, document=path))
        return make

    return register


def documents() -> list[Section]:
    return [s for s in SECTIONS.values() if s.document is not None]

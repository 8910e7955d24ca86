"""Fill every generated region and document from one set of runs; check committed ones.

:func:`generate` reads the Markdown files that may hold regions (:data:`MARKDOWN`) from the
source tree, runs the section of every region it finds (and every whole document), and
writes the filled files into the target tree (the source tree itself by default: that is
how committed docs are refreshed). :func:`check` generates into a temporary tree and lists
every committed number that differs from the fresh run beyond its section's tolerance.
"""

from __future__ import annotations

import importlib
import tempfile
from dataclasses import dataclass, field
from pathlib import Path

from ..io import atomic_write_text
from . import regions
from .compare import Difference, differences
from .registry import SECTIONS, documents
from .runs import Runs

MARKDOWN = ("README.md", "docs/*.md")
"""The files (globs, relative to the project root) scanned for regions."""

SECTION_MODULES = ("twin.docs.sections.solve", "twin.docs.sections.studies",
                   "twin.docs.sections.contact",
                   "twin.docs.sections.speed", "twin.docs.sections.paper",
                   "twin.docs.sections.recordings")
"""Modules whose import registers the sections (add yours here)."""


class GeneratorError(ValueError):
    """A region no section fills, a section asked for that does not exist, a bad tree."""


def load_sections() -> dict:
    for module in SECTION_MODULES:
        importlib.import_module(module)
    return SECTIONS


def markdown_files(root: Path) -> dict[str, str]:
    """Relative path -> text of every Markdown file :data:`MARKDOWN` names under ``root``."""
    found = {}
    for pattern in MARKDOWN:
        for path in sorted(Path(root).glob(pattern)):
            found[path.relative_to(root).as_posix()] = path.read_text(encoding="utf-8")
    if "README.md" not in found:
        raise GeneratorError(f"{root}: no README.md (run twin docs from the project root, or "
                             "give --root)")
    return found


def placements(files: dict[str, str]) -> dict[str, list[str]]:
    """File -> the region names in it; every name must be a known section."""
    sections = load_sections()
    placed = {rel: [r.name for r in regions.find(text, rel)] for rel, text in files.items()}
    for rel, names in placed.items():
        for name in names:
            if name not in sections or sections[name].document is not None:
                raise GeneratorError(f"{rel}: region {name!r} has no section in twin.docs "
                                     f"(known: {', '.join(sorted(sections))})")
    return placed


@dataclass
class Generated:
    """What one generator run wrote, and the text of each section."""

    root: Path
    out: Path
    texts: dict[str, str] = field(default_factory=dict)
    written: list[Path] = field(default_factory=list)


def generate(root=".", out=None, only=None, progress: bool = True) -> Generated:
    """Run every section placed in the docs (or only those named) and write the files.

    Args:
        root: The project root (README.md, docs/, scenarios/, studies/, benchmarks/).
        out: Where to write (default ``root``: the committed files are refreshed in place).
        only: Section names to run (default all); the other regions keep their text.
        progress: A progress bar on stderr.
    """
    root = Path(root).resolve()
    out = Path(out).resolve() if out is not None else root
    files = markdown_files(root)
    placed = placements(files)
    sections = load_sections()
    wanted = [n for n in sections if any(n in names for names in placed.values())
              or sections[n].document is not None]
    if only:
        unknown = sorted(set(only) - set(sections))
        if unknown:
            raise GeneratorError(f"--only: no section {unknown[0]!r} (twin docs --list)")
        wanted = [n for n in wanted if n in only]
    done = Generated(root, out)
    runs = Runs(root, out, progress=progress)
    try:
        for name in wanted:
            text = sections[name].make(runs)
            done.texts[name] = text if sections[name].document else regions.reflow(text)
    finally:
        runs.close()
    for rel, text in files.items():
        new = regions.fill(text, done.texts, rel)
        if out != root or new != text:
            done.written.append(atomic_write_text(out / rel, new))
    for item in documents():
        if item.name in done.texts:
            done.written.append(atomic_write_text(out / item.document, done.texts[item.name]))
    return done


def compare_trees(root: Path, fresh: Path, only=None) -> list[Difference]:
    """Every region (and document) of ``root`` against the same one in ``fresh``."""
    sections = load_sections()
    found = []
    for rel, text in markdown_files(root).items():
        new = (fresh / rel).read_text(encoding="utf-8")
        new_bodies = regions.bodies(new, rel)
        for name, body in regions.bodies(text, rel).items():
            if only and name not in only:
                continue
            found += differences(body, new_bodies[name], sections[name].tolerance,
                                 f"{rel} [{name}]")
    for item in documents():
        if only and item.name not in only:
            continue
        path = root / item.document
        committed = path.read_text(encoding="utf-8") if path.is_file() else ""
        new = (fresh / item.document).read_text(encoding="utf-8")
        found += differences(committed, new, item.tolerance, item.document)
    return found


def check(root=".", only=None, progress: bool = True, keep: Path | None = None
          ) -> list[Difference]:
    """Generate into a temporary tree (or ``keep``) and compare it with the committed files."""
    root = Path(root).resolve()
    if keep is not None:
        generate(root, keep, only, progress)
        return compare_trees(root, Path(keep), only)
    with tempfile.TemporaryDirectory(prefix="twin-docs-") as tmp:
        generate(root, tmp, only, progress)
        return compare_trees(root, Path(tmp), only)

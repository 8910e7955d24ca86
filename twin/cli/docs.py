"""``twin docs``: regenerate every number, table and figure the docs quote, from one run.

Fills the generated regions of README.md and docs/*.md and the generated documents
(:mod:`twin.docs`); ``--check`` regenerates into a temporary folder instead and exits 1 when
a committed number differs from today's run beyond its stated tolerance.
``--recordings`` also rewrites recordings/*.rrd and renders their screenshots.
"""

from __future__ import annotations

import argparse

from . import EXIT_NOT_CONVERGED, EXIT_OK


def add_parser(subparsers) -> None:
    p = subparsers.add_parser(
        "docs", help="regenerate the numbers, tables and figures the docs quote, from runs",
        description=__doc__.split("\n\n")[1].replace("\n", " "),
    )
    p.add_argument("--root", default=".", metavar="DIR",
                   help="the project root (README.md, docs/, scenarios/, studies/)")
    p.add_argument("--out", metavar="DIR",
                   help="write the regenerated files under DIR instead of refreshing the "
                   "committed ones (default: in place)")
    p.add_argument("--only", action="append", metavar="SECTION",
                   help="only this section (repeatable; --list names them)")
    p.add_argument("--check", action="store_true",
                   help="compare the committed docs with a fresh run; exit 1 on a difference "
                   "beyond the tolerance (writes nothing)")
    p.add_argument("--recordings", action="store_true",
                   help="also regenerate recordings/*.rrd and their screenshots in "
                   "docs/figures (the screenshots need Vulkan: mesa-vulkan-drivers)")
    p.add_argument("--list", action="store_true", help="list the sections and where they go")
    p.set_defaults(run=run)


def _list(root) -> int:
    from ..docs.generator import load_sections, markdown_files, placements

    placed = placements(markdown_files(root))
    for name, item in load_sections().items():
        where = item.document or ", ".join(f for f, names in placed.items() if name in names)
        print(f"{name:28s} {where or '(not placed)':40s} {item.summary}")
    return EXIT_OK


def run(args: argparse.Namespace) -> int:
    from pathlib import Path

    from ..docs.generator import GeneratorError, check, generate
    from ..errors import ScenarioError
    from ..progress import quiet

    root = Path(args.root)
    try:
        if args.list:
            return _list(root)
        if args.check:
            found = check(root, args.only, progress=not quiet())
            for difference in found:
                print(difference)
            print(f"{len(found)} differences from a fresh run" if found else
                  "the docs quote today's runs")
            return EXIT_NOT_CONVERGED if found else EXIT_OK
        if args.recordings:  # first, so the docs quote the files just written
            from ..docs.recordings import refresh

            for path in refresh(root, Path(args.out) if args.out else root):
                print(f"wrote {path}")
        done = generate(root, args.out, args.only, progress=not quiet())
    except GeneratorError as exc:
        raise ScenarioError("docs", str(exc)) from None
    for path in done.written:
        print(f"wrote {path}")
    return EXIT_OK

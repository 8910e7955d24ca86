"""Build twin._core, the compiled core as Python sees it, with cffi in API mode, out of line.

``pip install`` runs this (setup.py: ``cffi_modules``); nothing is compiled at run time. The
C interface is declared once, in the core's public headers (:data:`PUBLIC_HEADERS`): they are
the cdef, read here with only what cffi's parser cannot take removed (comments, the include
guards, ``#include`` lines, the ``extern "C"`` wrappers) and a floating-point ``#define``
declared as the ``static const double`` cffi reads from the macro. The extension compiles
every C file of twin/native except the FMU's own glue (fmi*.c, fmu_*.c) and exposes ``ffi``
and ``lib``: every declared function, struct, enum and constant, by its C name.
:mod:`twin.core` is the Python side.

    python twin/native/build_core.py     # prints the cdef: the declarations cffi reads
"""

from __future__ import annotations

import re
from pathlib import Path

from cffi import FFI

NATIVE = Path(__file__).resolve().parent

PUBLIC_HEADERS = ("twin_core.h", "arm.h", "margin.h", "objectives.h", "loop.h", "coulomb.h",
                  "stick.h")
"""The core's public headers in dependency order: their declarations are the whole interface."""


def sources() -> list[str]:
    """Every C file of the core (the FMU's own glue, fmi*.c and fmu_*.c, left out), relative to
    the project root when built from it (setuptools wants relative paths)."""
    paths = sorted(p for p in NATIVE.glob("*.c") if not p.name.startswith(("fmi", "fmu_")))
    root = NATIVE.parent.parent
    return [p.relative_to(root).as_posix() if Path.cwd() == root else str(p) for p in paths]


_INTEGER_DEFINE = re.compile(r"#\s*define\s+(\w+)\s+(-?\d+)\s*$")
_FLOAT_DEFINE = re.compile(r"#\s*define\s+(\w+)\s+(-?[\d.]+(?:[eE][-+]?\d+)?)\s*$")


def declarations(header: str) -> str:
    """The header's text as cffi's cdef takes it: the declarations, nothing else."""
    text = re.sub(r"/\*.*?\*/", " ", header, flags=re.DOTALL)
    text = re.sub(r"//[^\n]*", "", text)
    text = re.sub(r"#\s*ifdef\s+__cplusplus.*?#\s*endif", "", text, flags=re.DOTALL)
    lines = []
    for line in text.splitlines():
        if line.lstrip().startswith("#"):
            integer = _INTEGER_DEFINE.match(line.strip())
            number = _FLOAT_DEFINE.match(line.strip())
            if integer:
                lines.append(f"#define {integer[1]} {integer[2]}")
            elif number:  # cffi takes the value from the C macro itself
                lines.append(f"static const double {number[1]};")
            continue  # include guards and #include lines go
        lines.append(line)
    return "\n".join(line for line in lines if line.strip())


def cdef() -> str:
    """Every public header's declarations, in :data:`PUBLIC_HEADERS`' order."""
    return "\n".join(declarations((NATIVE / name).read_text()) for name in PUBLIC_HEADERS)


ffibuilder = FFI()
ffibuilder.cdef(cdef())
ffibuilder.set_source(
    "twin._core",
    "\n".join(f'#include "{name}"' for name in PUBLIC_HEADERS),
    sources=sources(),
    include_dirs=[str(NATIVE)],
    define_macros=[("_POSIX_C_SOURCE", "200809L")],  # Python's headers under -std=c99
)

if __name__ == "__main__":
    print(cdef())

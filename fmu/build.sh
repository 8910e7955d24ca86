#!/bin/sh
# Rebuild the shipped FMUs: native C (no Python on the importing host), FMI 2.0 and 3.0, with
# the binaries of every platform (linux64 at a glibc 2.17 floor, win64, aarch64-linux,
# darwin64 / x86_64-darwin and aarch64-darwin), all cross-compiled here with the ziglang
# wheel. Run from the repository root with the project installed (pip install -e ".[fmu]");
# each build is cross-checked against the Python API and validated with fmpy. The first
# Windows build compiles zig's C runtime once (a few minutes); later builds take seconds.
# Pass --platforms LIST to build fewer (e.g. --platforms native).
set -e
platforms=${2:-all}
[ "${1:-}" = "--platforms" ] || platforms=all
twin fmu build scenarios/paper-15t.toml -o fmu/paper-15t.fmu --platforms "$platforms"
twin fmu build scenarios/paper-15t.toml -o fmu/paper-15t-fmi3.fmu --fmi 3 --platforms "$platforms"
twin fmu build scenarios/experiment-2t.toml -o fmu/experiment-2t.fmu --platforms "$platforms"
twin fmu plant -o fmu/plant.fmu --platforms "$platforms"
twin fmu plant -o fmu/plant-fmi3.fmu --fmi 3 --platforms "$platforms"

"""Speed of the pad patch and the wall's influence matrices, against baselines in the same run.

    python benchmarks/wall_speed.py [--repeats 30] [--quick]

Patch (8 pads, the paper-15t optimum's normal forces): a full patch evaluation
(:func:`twin.contact.patch.felt_patch`, untilted and with adapt/tilt angles), building a
:class:`twin.contact.table.PatchTable` once, and the look-up of e(f_n) a solver round needs;
baseline: the optimizer's point-contact solve of the same scenario (``twin.solve``). The
patch-model solve itself (its rounds until e settles) is benchmarks/patch_speed.py's; here it is
estimated as 3 x (solve + look-up); the table is built once per pad type and scenario (it does
not depend on the load).

Wall (8 clamps, the 15 t part with a 15 mm aluminium wall): the series influence matrix
computed once (cache cleared), then looked up in the memory cache and from the disk cache;
without ``--quick`` also the FE influence matrix (pyfe3d, 160 elements around). Aim: <= 10 s
once, cached per layout.
``--quick`` (CI): 3 repeats, no FE, a coarser series; about 10 s.
"""

from __future__ import annotations

import argparse
import tempfile
import time
from pathlib import Path

import numpy as np

import twin
from twin import timings
from twin.contact.patch import felt_patch
from twin.contact.table import PatchTable
from twin.wall import Layout, Wall, clear_cache, wall_influence
from twin.wall.cache import cached_wall_influence

SCENARIOS = Path(__file__).resolve().parents[1] / "scenarios"
PATCH_AIM_MS = 5.0
WALL_AIM_S = 10.0
ANGLES_DEG = [36.869897645844021, 216.86989764584402, 72.474431626277138, 252.47443162627714,
              107.52556837372286, 287.52556837372286, 143.13010235415598, 323.13010235415598]




def _ms(t: np.ndarray) -> str:
    return f"{t.min():.3f} / {np.median(t):.3f} ms"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=30)
    parser.add_argument("--quick", action="store_true", help="3 repeats, no FE (CI)")
    args = parser.parse_args()
    repeats = 3 if args.quick else args.repeats

    scenario = twin.load_scenario(SCENARIOS / "paper-15t.toml")
    problem = scenario.problem()
    result = twin.solve(problem)
    theta = np.radians(ANGLES_DEG)
    e_r = np.stack([0 * theta, np.cos(theta), np.sin(theta)], axis=1)
    normal = -np.sum(result.forces_N * e_r, axis=1)
    adapt = np.linspace(-0.05, 0.05, 8)
    tilt = np.linspace(-0.01, 0.01, 8)

    solve = timings.times_ms(lambda: twin.solve(problem), repeats)
    patch = timings.times_ms(lambda: felt_patch(normal, 0.7), repeats)
    tilted = timings.times_ms(lambda: felt_patch(normal, 0.7, adapt_rad=adapt, tilt_rad=tilt),
                              repeats)
    # one table per pad type (pad, felt, radius, angles): the 8 equal pads share one row
    build = timings.times_ms(lambda: PatchTable.build(0.7), repeats)
    table = PatchTable.build(np.full(8, 0.7))
    lookup = timings.times_ms(lambda: table.torsion_length(normal), 10 * repeats)
    error = table.max_error(0.7)
    estimate = 3 * (np.median(solve) + np.median(lookup))
    print(f"patch, 8 pads, {repeats} repeats (min / median)")
    print(f"  optimizer, point contact (twin.solve, baseline): {_ms(solve)}")
    print(f"  felt_patch, untilted: {_ms(patch)} "
          f"({np.median(patch) / np.median(solve):.2f} x the solve)")
    print(f"  felt_patch, adapt and tilt angles: {_ms(tilted)} "
          f"({np.median(tilted) / np.median(solve):.2f} x)")
    print(f"  PatchTable.build, one pad type, 64 approaches (once per scenario): {_ms(build)}")
    print(f"  look-up of e(f_n): {_ms(lookup)} ({np.median(lookup) / np.median(solve):.3f} x the "
          f"solve); largest error of e against direct solves {error:.1e}")
    print(f"  patch-model solve estimate, 3 rounds x (solve + look-up): {estimate:.2f} ms "
          f"({'meets' if estimate <= PATCH_AIM_MS else 'misses'} the {PATCH_AIM_MS:g} ms aim)")

    layout = Layout.ring(ANGLES_DEG)
    wall = Wall(radius_m=0.7, length_m=4.0, thickness_m=0.015, youngs_modulus_Pa=72.4e9,
                poisson_ratio=0.33)
    modes = (120, 120) if args.quick else (200, 200)
    clear_cache()
    start = time.perf_counter()
    inf = wall_influence(layout, wall, modes=modes)
    first = time.perf_counter() - start
    memory = timings.times_ms(lambda: wall_influence(layout, wall, modes=modes), 10 * repeats)
    with tempfile.TemporaryDirectory() as tmp:
        cached_wall_influence(layout, wall, directory=tmp, modes=modes)

        def from_disk():
            clear_cache()
            cached_wall_influence(layout, wall, directory=tmp, modes=modes)

        disk = timings.times_ms(from_disk, repeats)
    print(f"wall influence, 8 clamps, series {modes[0]} x {modes[1]} modes")
    peak = np.max(np.abs(inf.radial_displacement(np.c_[normal, 0 * normal, 0 * normal])))
    print(f"  computed once: {first:.2f} s ({'meets' if first <= WALL_AIM_S else 'misses'} the "
          f"{WALL_AIM_S:g} s aim); peak |w| under the optimum's normal forces {1e3 * peak:.2f} mm")
    print(f"  memory cache: {_ms(memory)} ({first * 1e3 / np.median(memory):.0f} x faster)")
    print(f"  disk cache: {_ms(disk)} ({first * 1e3 / np.median(disk):.0f} x faster)")
    if not args.quick:
        start = time.perf_counter()
        wall_influence(layout, wall, method="fe", fe_elements=160)
        fe = time.perf_counter() - start
        print(f"  FE (pyfe3d, 160 elements around): {fe:.2f} s ({fe / first:.1f} x the series)")


if __name__ == "__main__":
    main()

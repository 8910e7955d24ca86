"""This checkout against another commit (default ``main``) in the same run: the calls into the
compiled core and the figures that depend on them.

    python benchmarks/bindings_speed.py [--against main] [--rounds 3] [--quick]

The other commit is installed once into out/baseline/ (its own extension, built by its own
setup: the hand-written CPython bindings before issue 24, cffi after) and both are measured in
child processes that alternate, round after round, so that they meet the same load on a shared
machine; each figure is the fastest of its repeats and its rounds (noise only ever slows a
run down). Figures:

- per call of the core: the closed loop's right-hand side and Jacobian (``ClosedLoop.rhs``,
  ``.jacobian``: roll-2t's loop), Newton's method with no iteration (the binding's own cost:
  arguments in, results out) and one Newton iteration on the paper example, Coulomb's return
  map of 8 pads;
- the paper example (8 clamps): the cold solve (``twin.solve`` on a fresh problem), the cold
  solve with the problem's construction (``twin.solve(scenario.problem())``), the warm solve
  (from the optimum of a load 2 % larger), the forward solve of its optimum's pressures
  (``twin.forward.solve_forward``);
- the hardware-aware objectives: ``solve_objective(problem, "min-pressure", arms)`` and the
  disturbance margin (13 rays and the worst direction, with the arm poses) at a 10 bar supply;
- the roll (roll-2t, 90 deg; ``--quick`` 30 deg): the real-time factor on the wall clock, and
  simulated seconds per second of this process's CPU time (what is compared: the wall clock of
  a shared machine moves with the other processes' load by far more than 10 %).

The aim (issue 24): none of the paper's or the roll's figures more than 10 % worse than the
other commit's; the roll's own aim is roll_speed.py's (its full 360 deg roll).
"""

from __future__ import annotations

import argparse
import json
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
SCENARIOS = ROOT / "scenarios"

FIGURES = [  # key, label, unit, compared
    ("rhs_us", "closed loop's rhs, per call", "us", False),
    ("jacobian_us", "closed loop's Jacobian, per call", "us", False),
    ("newton_call_us", "Newton, 0 iterations (the call itself)", "us", False),
    ("newton_iteration_us", "one Newton iteration", "us", False),
    ("return_map_us", "Coulomb's return map, 8 pads", "us", False),
    ("paper_cold_ms", "paper: cold solve (fresh problem)", "ms", True),
    ("paper_cold_built_ms", "paper: cold solve with construction", "ms", True),
    ("paper_warm_ms", "paper: warm solve", "ms", True),
    ("forward_ms", "paper: forward solve", "ms", True),
    ("objective_ms", "paper: min-pressure objective", "ms", True),
    ("margin_ms", "paper at 10 bar: disturbance margin", "ms", True),
    ("roll_realtime", "roll-2t: x real time (wall clock)", "x", False),
    ("roll_cpu_realtime", "roll-2t: simulated s per CPU s", "x", True),
]
TOLERANCE = 0.10



def _roll_scenario():
    """roll-2t as both commits read it: on the optimizer's targets with roll-2t's former 2 bar
    squeeze (the hold feedforward, ``[pneumatics] objective = "hold"``, came after issue 24's
    baseline, and the bindings are what is compared, not the feedforward)."""
    import tempfile

    import twin

    text = (SCENARIOS / "roll-2t.toml").read_text().replace(
        'objective = "hold"', 'objective = "paper"\nsqueeze_Pa = 2.0e5', 1)
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "roll-2t.toml"
        path.write_text(text)
        return twin.load_scenario(path)

def _best_per_call(fn, calls: int, rounds: int = 5) -> float:
    fn()
    best = float("inf")
    for _ in range(rounds):
        start = time.perf_counter()
        for _ in range(calls):
            fn()
        best = min(best, (time.perf_counter() - start) / calls)
    return best


def _fastest(make, solve, repeat: int) -> float:
    """The least wall time of solve(make()) over ``repeat`` inputs built off the clock: on a
    shared machine the other processes only ever add time, so the fastest run is the one that
    compares (a median moves with their load)."""
    solve(make())
    problems = [make() for _ in range(repeat)]
    times = []
    for problem in problems:
        start = time.perf_counter()
        solve(problem)
        times.append(time.perf_counter() - start)
    return min(times)


def in_process(site: Path, quick: bool) -> list[tuple[str, float, float]] | None:
    """Per call, in this one process: the other commit's extension (loaded from ``site`` under
    another name) against this checkout's twin.core, call by call on the same arrays, the two
    interleaved round after round (the fairest measure of the bindings themselves). Only when
    the other commit's twin._core is the hand-written CPython extension (before issue 24)."""
    import importlib.util

    import numpy as np

    import twin
    from twin import core
    from twin.core import ffi, lib
    from twin.dynamics.roll import prepare_roll
    from twin.forward.coulomb import MAX_ITER, PadLaw
    from twin.initial import initial_force
    from twin.solvers import native

    paths = sorted((site / "twin").glob("_core.cpython-*"))
    if not paths:
        return None
    spec = importlib.util.spec_from_file_location("_core", paths[0])
    old = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(old)
    if not hasattr(old, "loop_rhs"):
        return None
    setup = prepare_roll(_roll_scenario(), motion={"turn_deg": 30.0})
    loop, t, y = setup.loop, 0.5 * setup.profile.duration_s, setup.y0
    params, coupling = loop._native_params(), loop._coupling
    n = loop.n
    f, J = np.empty(4 * n), np.empty((4 * n, 4 * n))

    rng = np.random.default_rng(1)
    gain = rng.normal(size=(8, 3, 2)) * 1e6
    tangents = np.linalg.qr(rng.normal(size=(8, 3, 3)))[0]
    law = PadLaw.build(gain, tangents[:, :, :2].copy(), tangents[:, :, 2].copy())
    f_b = np.tile([1e3, 2e3, 5e3], (8, 1)).astype(float)
    sigma_c, sigma_r = np.zeros((8, 2)), np.zeros((8, 2))
    outs = (np.empty((8, 2)), np.empty((8, 3)), np.empty(8, np.int32), np.empty((8, 2, 3)),
            np.empty(8, np.int32))
    pads = (law.gain, law.tangents, law.normals, law.A, law.c, f_b, 0.4, sigma_c, sigma_r,
            1e-13, MAX_ITER)

    problem = twin.load_scenario(SCENARIOS / "paper-15t.toml").problem()
    x0 = initial_force(problem, "closure").x.reshape(1, -1)
    W = np.ascontiguousarray(problem.wrench[None])
    fixture = (np.ascontiguousarray(problem.blocks), problem.count, problem.size,
               float(problem.mu), float(problem.wp), float(problem.wi))
    info_old = np.empty((1, 13))
    m = problem.count * problem.size

    def newton_old(k):
        X = x0.copy()
        old.newton(fixture, W, X, info_old, tol=0.0, max_iter=k)

    def newton_new(k):  # what twin.solvers.native.newton does per case, without its dataclass
        X = x0.copy()
        info = ffi.new("twin_info[]", 1)
        lib.twin_newton(native.fixture(problem), core.doubles(W, 6, "w"),
                        core.writable(X, m, "X"), native.options(0.0, k), info,
                        core.workspace(problem.count, problem.size), ffi.NULL)
        return core.records(info, "twin_info")

    calls = {
        "closed loop's rhs": (lambda: old.loop_rhs(params, t, y, coupling, f),
                              lambda: core.loop_rhs(params, t, y, coupling, f)),
        "closed loop's Jacobian": (lambda: old.loop_jacobian(params, t, y, coupling, J),
                                   lambda: core.loop_jacobian(params, t, y, coupling, J)),
        "Coulomb's return map, 8 pads": (lambda: old.return_map(*pads, *outs),
                                         lambda: core.return_map(*pads, *outs)),
        "Newton, 0 iterations": (lambda: newton_old(0), lambda: newton_new(0)),
        "Newton, 8 iterations": (lambda: newton_old(8), lambda: newton_new(8)),
    }
    number, rounds = (200, 5) if quick else (2000, 15)
    best = {name: [float("inf"), float("inf")] for name in calls}
    for _ in range(rounds):
        for name, pair in calls.items():
            for side, fn in enumerate(pair):
                start = time.perf_counter()
                for _ in range(number):
                    fn()
                best[name][side] = min(best[name][side], (time.perf_counter() - start) / number)
    return [(name, 1e6 * a, 1e6 * b) for name, (a, b) in best.items()]


def emit(quick: bool) -> dict:
    """This process's figures (twin from wherever PYTHONPATH puts it)."""
    import numpy as np

    import twin
    from twin.dynamics.roll import prepare_roll
    from twin.forward import forward_fixture, forward_options, solve_forward
    from twin.forward.coulomb import PadLaw, return_map
    from twin.initial import initial_force
    from twin.solvers import native

    repeat = 50 if quick else 300
    out = {}
    roll_scenario = _roll_scenario()
    setup = prepare_roll(roll_scenario, motion={"turn_deg": 30.0})
    loop, t, y = setup.loop, 0.5 * setup.profile.duration_s, setup.y0
    out["rhs_us"] = 1e6 * _best_per_call(lambda: loop.rhs(t, y), 2000 if quick else 20000)
    out["jacobian_us"] = 1e6 * _best_per_call(lambda: loop.jacobian(t, y),
                                              500 if quick else 5000)

    paper = twin.load_scenario(SCENARIOS / "paper-15t.toml")
    problem = paper.problem()
    x0 = initial_force(problem, "closure").x[None]
    w = problem.wrench[None]
    calls = 300 if quick else 3000
    none = _best_per_call(lambda: native.newton(problem, w, x0, tol=0.0, max_iter=0), calls)
    eight = _best_per_call(lambda: native.newton(problem, w, x0, tol=0.0, max_iter=8),
                           calls // 3)
    out["newton_call_us"] = 1e6 * none
    out["newton_iteration_us"] = 1e6 * (eight - none) / 8

    rng = np.random.default_rng(1)
    gain = rng.normal(size=(8, 3, 2)) * 1e6
    tangents = np.linalg.qr(rng.normal(size=(8, 3, 3)))[0]
    law = PadLaw.build(gain, tangents[:, :, :2].copy(), tangents[:, :, 2].copy())
    f_b = np.tile([1e3, 2e3, 5e3], (8, 1)).astype(float)
    sigma_c = np.zeros((8, 2))
    out["return_map_us"] = 1e6 * _best_per_call(lambda: return_map(f_b, law, 0.4, sigma_c),
                                                calls)

    out["paper_cold_ms"] = 1e3 * _fastest(paper.problem, twin.solve, repeat)
    out["paper_cold_built_ms"] = 1e3 * _fastest(lambda: paper, lambda s: twin.solve(s.problem()),
                                               repeat)
    optimum = twin.solve(problem)
    neighbour = problem.with_load(problem.wrench_N * 1.02)
    out["paper_warm_ms"] = 1e3 * _fastest(lambda: neighbour,
                                         lambda p: twin.solve(p, init=optimum), repeat)

    from twin.arm.compliance import actuator_torque_Nm
    from twin.pipeline import run

    outcome = run(paper)
    statics = outcome.statics
    clamping = np.array([c == "clamping" for c in statics.chamber])
    torque = actuator_torque_Nm(outcome.arms.arrays, statics.pressure_Pa, clamping)
    options = forward_options(paper)
    fx = forward_fixture(paper, outcome.arms, torque, options=options)
    out["forward_ms"] = 1e3 * _fastest(lambda: fx, lambda f: solve_forward(f, options),
                                      5 if quick else 30)

    from twin.arm import FixtureArms
    from twin.objectives import disturbance_margin, solve_objective

    arms = FixtureArms.from_scenario(paper)
    out["objective_ms"] = 1e3 * _fastest(lambda: problem,
                                        lambda p: solve_objective(p, "min-pressure", arms),
                                        5 if quick else 30)
    rich = paper.updated({"arm.supply_pressure_Pa": 10e5})
    rich_outcome = run(rich)
    out["margin_ms"] = 1e3 * _fastest(lambda: rich_outcome, disturbance_margin, 2 if quick else 9)

    cpu = time.process_time()
    result = twin.roll(roll_scenario, motion={"turn_deg": 30.0 if quick else 90.0},
                       progress=False)
    out["roll_cpu_realtime"] = float(result.simulated_s / (time.process_time() - cpu))
    out["roll_realtime"] = float(result.realtime_factor)
    return out


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--against", default="main", help="the other commit (a git ref)")
    parser.add_argument("--rounds", type=int, default=None, help="alternations (3; quick 1)")
    parser.add_argument("--quick", action="store_true", help="fewer repeats, a 30 deg roll (CI)")
    parser.add_argument("--emit", action="store_true", help=argparse.SUPPRESS)
    args = parser.parse_args()
    if args.emit:
        print(json.dumps(emit(args.quick)))
        return
    sys.path.insert(0, str(Path(__file__).resolve().parent))
    from _baseline import alternate, commit_of, install

    try:
        same = commit_of(args.against) == commit_of("HEAD")
        site = None if same else install(args.against)
    except (OSError, subprocess.CalledProcessError) as exc:  # no git history, or no build
        print(f"cannot install {args.against!r} to compare with ({exc}); nothing measured")
        return
    if site is None:  # CI: main is this checkout; its own figures, so the code cannot rot
        print(f"{args.against} is this checkout: its figures alone")
        for key, value in emit(args.quick).items():
            print(f"  {key:22s} {value:10.3f}")
        return
    rows = in_process(site, args.quick)
    if rows is not None:
        print(f"per call, in one process: {args.against}'s hand-written CPython binding against "
              "this checkout's cffi one, on the same arrays, interleaved (fastest of the rounds)")
        print(f"{'':42s} {'CPython':>10s} {'cffi':>10s} {'cffi/other':>11s}")
        for name, a, b in rows:
            print(f"{name + ' [us]':42s} {a:10.3f} {b:10.3f} {b / a:11.2f}")
        eight = {name: (a, b) for name, a, b in rows}
        (a0, b0), (a8, b8) = eight["Newton, 0 iterations"], eight["Newton, 8 iterations"]
        print(f"{'one Newton iteration [us]':42s} {(a8 - a0) / 8:10.3f} {(b8 - b0) / 8:10.3f}")
        print()
    rounds = args.rounds or (1 if args.quick else 3)
    mine, theirs = alternate(site, Path(__file__).resolve(), ["--quick"] if args.quick else [],
                             rounds)
    print(f"this checkout against {args.against} ({commit_of(args.against)[:12]}), best of "
          f"{rounds} alternating round(s) each")
    print(f"{'':42s} {args.against:>10s} {'this':>10s} {'this/other':>11s}")
    worse = []
    for key, label, unit, compared in FIGURES:
        a, b = theirs.get(key), mine.get(key)
        if a is None or b is None:
            continue
        ratio = b / a
        slower = (1 / ratio if unit == "x" else ratio) - 1
        mark = ""
        if compared and slower > TOLERANCE:
            worse.append(label)
            mark = "  > 10 % worse"
        print(f"{label + ' [' + unit + ']':42s} {a:10.3f} {b:10.3f} {ratio:11.2f}{mark}")
    print("none of the compared figures more than 10 % worse" if not worse
          else f"more than 10 % worse: {', '.join(worse)}")


if __name__ == "__main__":
    main()

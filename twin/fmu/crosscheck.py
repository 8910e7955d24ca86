"""The build-time cross-check of a native FMU against the Python API, and its cross-check files.

At build time the freshly compiled FMU is simulated with fmpy on an input signal
(the default experiment: 0 to 1 s in 0.01 s steps for the optimizer, 0 to 10 s
for the plant) and compared with an independent reference:

- optimizer: ``twin.solve`` warm-started from row to row, as the FMU does, for
  the same total wrench (:func:`twin.fmu.motion.motion_wrench` in Python), then under the
  FMU's start value of ``objective_kind`` 1 or 2 :func:`twin.objectives.solve_objective` from
  that answer (and its ``min_supply_pressure``), and the Pinocchio statics
  :meth:`twin.arm.FixtureArms.statics` for the pressures.
  fmpy's semantics: row k holds the answer for the inputs at t_(k-1) (row 0: t_0).
  Forces must agree to :data:`FORCE_RTOL` of the largest force, pressures to
  :data:`PRESSURE_RTOL` of the largest pressure; a row the API finds infeasible
  must have ``feasible = 0``;
- plant: :meth:`twin.fmu.plant.TransportRoll.kinematics` to 1e-9.

A difference is a build error. The run gives the Modelica Association's
cross-check files, under ``documentation/cross-check/`` in the FMU:
``<Model>_in.csv`` (the inputs), ``<Model>_ref.csv`` (the reference),
``<Model>_ref.opt`` (start, stop, step, tolerance) and ``ReadMe.txt`` (the rules: names as
in modelDescription.xml, time first and increasing, each file under 1 MB);
:func:`export_cross_check` lays them out beside the FMU as the cross-check repository and
``fmpy.cross_check.validate_vendor_repo`` expect
(``fmus/<fmi>/cs/<platform>/twin/<version>/<Model>/``, one per platform of the FMU).
"""

from __future__ import annotations

import shutil
import zipfile
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..errors import FmuError, InfeasibleLoad
from ..scenario import Scenario
from .compiler import PLATFORMS
from .host import reset_fmpy_logger
from .sources import twin_version
from .variables import ACCEL_NAMES, ALPHA_NAMES, GRAVITY_NAMES, WRENCH_NAMES

FORCE_RTOL, PRESSURE_RTOL, PLANT_TOL = 1e-7, 1e-6, 1e-9
"""Build-time limits: a gross-error detector (the FMU stops Newton at its ``tolerance``
parameter, 1e-9 by default, the reference at the API's 1e-11; the tests hold the shipped
scenarios to 1e-9)."""
MAX_CLAMPS_IN_CSV = 8  # the reference CSV must stay under 1 MB


def validate(path: str | Path) -> list[str]:
    """fmpy's validation problems of an FMU (empty when it is valid)."""
    from fmpy.validation import validate_fmu

    return [str(p) for p in validate_fmu(str(path))]


@dataclass
class CheckRun:
    """One cross-check run.

    Attributes:
        times: Communication points (K,) [s].
        inputs: Input signals by name (K,) each (empty for the plant).
        reference: Reference outputs by name (K,) each.
        result: The FMU's fmpy result (structured array).
        deviations: Largest relative deviation per quantity.
        step, stop: Step and stop time [s].
    """

    times: np.ndarray
    inputs: dict
    reference: dict
    result: np.ndarray
    deviations: dict
    step: float
    stop: float


def _signal(times: np.ndarray, inputs: dict) -> np.ndarray:
    sig = np.zeros(len(times), dtype=[("time", float)] + [(n, float) for n in inputs])
    sig["time"] = times
    for name, values in inputs.items():
        sig[name] = values
    return sig


def _simulate(fmu: Path, times: np.ndarray, inputs: dict, outputs: list[str]) -> np.ndarray:
    from fmpy import simulate_fmu

    step = float(times[1] - times[0])
    messages = []
    try:
        return simulate_fmu(str(fmu), start_time=0.0, stop_time=float(times[-1]),
                            output_interval=step, input=_signal(times, inputs) if inputs else None,
                            output=outputs, timeout=None, logger=lambda *a: messages.append(a[-1]))
    finally:
        reset_fmpy_logger()


def optimizer_signal(scenario: Scenario, variables, times: np.ndarray) -> dict:
    """Every input: the wrench varying about its start (10 % of the load and 1 % of its size),
    the motion inputs held at their starts."""
    start = np.asarray(scenario.load.wrench, dtype=float)
    total = scenario.wrench_N
    size = max(np.linalg.norm(total[:3]), 1.0)
    amplitude = 0.1 * np.abs(total) + 0.01 * size * np.r_[1, 1, 1, [scenario.part.radius_m] * 3]
    phase = 2 * np.pi * times[:, None] + np.arange(6)
    columns = start + amplitude * np.sin(phase)
    inputs = dict(zip(WRENCH_NAMES, columns.T))
    for v in variables:
        if v.causality == "input" and v.name not in inputs:
            inputs[v.name] = np.full(len(times), float(v.start))
    return inputs


def _optimizer_reference(scenario: Scenario, variables, inputs: dict, count: int) -> dict:
    """The API's answer row by row (row k: the inputs of row k - 1), as the FMU warm-starts."""
    from ..arm import FixtureArms
    from ..errors import CapacityExceeded
    from ..objectives import solve_objective
    from ..solvers import solve
    from .motion import gravity_vector, motion_wrench, shell_inertia
    from .variables import OBJECTIVE_KINDS

    start = {v.name: v.start for v in variables}
    problem = scenario.problem()
    supply = float(start["supply_pressure"])
    arms = FixtureArms.from_scenario(
        scenario if supply == scenario.arm.get("supply_pressure_Pa", supply)
        else scenario.updated({"arm.supply_pressure_Pa": supply}))
    kind = OBJECTIVE_KINDS[int(start["objective_kind"])]
    mass = float(start["part_mass"])
    com = np.array([start[f"center_of_mass_{a}"] for a in "xyz"])
    g_dir = np.array([start[n] for n in GRAVITY_NAMES])
    motion = np.zeros(6)
    if mass and (g_dir.any() or any(start[n] for n in ACCEL_NAMES + ALPHA_NAMES)):
        inertia = shell_inertia(mass, scenario.part.radius_m, scenario.part.length_m)
        motion = motion_wrench(mass, com, inertia, np.zeros(3), np.zeros(3),
                               gravity_vector(g_dir, float(start["gravity_magnitude"])))
    arm_g = (None if not g_dir.any() else gravity_vector(g_dir, float(start["gravity_magnitude"])))
    wrenches = np.column_stack([inputs[n] for n in WRENCH_NAMES]) + motion
    rows = wrenches[np.maximum(np.arange(len(wrenches)) - 1, 0)]
    out = {n: np.full(len(rows), np.nan) for n in _reference_names(count, kind)}
    out["feasible"] = np.zeros(len(rows))
    previous = None
    for k, w in enumerate(rows):
        try:
            result = solve(problem.with_load(w), init=previous or "cone")  # the API's tolerance
            if kind != "paper":  # the objective's forces, from the Eq. 14 answer (as the FMU)
                gravity = arms.default_gravity_mps2 if arm_g is None else arm_g
                result = solve_objective(problem.with_load(w), kind, arms, gravity_mps2=gravity,
                                         init=result)
                out["min_supply_pressure"][k] = result.capacity.min_supply_pressure_Pa
        except (InfeasibleLoad, CapacityExceeded):
            continue
        if not result.converged:
            continue
        previous = result
        statics = arms.statics(result.forces_N, gravity_mps2=arm_g)
        for i in range(min(count, MAX_CLAMPS_IN_CSV)):
            out[f"clamp_{i + 1}_normal_force"][k] = result.normal_forces_N[i]
            out[f"clamp_{i + 1}_pressure"][k] = statics.pressure_Pa[i]
            for a, f in zip("xyz", result.forces_N[i]):
                out[f"clamp_{i + 1}_force_{a}"][k] = f
        out["objective"][k] = result.objective
        out["min_cone_margin"][k] = result.cone_margins_N.min()
        out["max_pressure"][k] = statics.pressure_Pa.max()
        out["feasible"][k] = 1.0
    return out


def _reference_names(count: int, kind: str = "paper") -> list[str]:
    per_clamp = [f"clamp_{i + 1}_{f}" for i in range(min(count, MAX_CLAMPS_IN_CSV))
                 for f in ("force_x", "force_y", "force_z", "normal_force", "pressure")]
    capacity = ["min_supply_pressure"] if kind != "paper" else []
    return [*per_clamp, "objective", "min_cone_margin", "max_pressure", *capacity, "feasible"]


def _relative(got: np.ndarray, ref: np.ndarray, rows: np.ndarray) -> float:
    if not rows.any():
        return 0.0
    scale = max(float(np.abs(ref[rows]).max()), 1e-300)
    return float(np.abs(got[rows] - ref[rows]).max() / scale)


def check_optimizer(scenario: Scenario, variables, fmu: Path, times: np.ndarray) -> CheckRun:
    """Simulate the optimizer FMU and compare it with the API (see the module doc)."""
    inputs = optimizer_signal(scenario, variables, times)
    ref = _optimizer_reference(scenario, variables, inputs, scenario.count)
    res = _simulate(fmu, times, inputs, list(ref))
    good = ref["feasible"] == 1.0
    forces = [n for n in ref if "_force" in n]
    pressures = [n for n in ref if n.endswith("pressure")]
    pressures = [n for n in pressures if n != "min_supply_pressure"]
    dev = {
        "force": max(_relative(res[n], ref[n], good) for n in forces),
        "pressure": max(_relative(res[n], ref[n], good) for n in pressures),
        "objective": _relative(res["objective"], ref["objective"], good),
    }
    if "min_supply_pressure" in ref:
        dev["min_supply_pressure"] = _relative(res["min_supply_pressure"],
                                               ref["min_supply_pressure"], good)
        if dev["min_supply_pressure"] > PRESSURE_RTOL:
            dev["pressure"] = max(dev["pressure"], dev["min_supply_pressure"])
    problems = []
    if dev["force"] > FORCE_RTOL or dev["objective"] > FORCE_RTOL:
        problems.append(f"forces differ from the Python API by {dev['force']:.2e} relative "
                        f"(objective {dev['objective']:.2e}; allowed {FORCE_RTOL:g})")
    if dev["pressure"] > PRESSURE_RTOL:
        problems.append(f"pressures differ from the Pinocchio statics by {dev['pressure']:.2e} "
                        f"relative (allowed {PRESSURE_RTOL:g})")
    if np.any(res["feasible"][~good]):
        problems.append("the FMU reports feasible forces where twin.solve finds none")
    if problems:
        raise FmuError(f"{fmu.name}: the build-time cross-check failed: " + "; ".join(problems))
    step = float(times[1] - times[0])
    return CheckRun(times, inputs, ref, res, dev, step, float(times[-1]))


def check_plant(fmu: Path, times: np.ndarray) -> CheckRun:
    """Simulate the plant FMU and compare it with TransportRoll.kinematics."""
    from .plant import SCALAR_OUTPUTS, TransportRoll, plant_variables

    names = [v.name for v in plant_variables() if v.causality == "output"]
    k = TransportRoll().kinematics(times)
    scalars = {n for n, _, _ in SCALAR_OUTPUTS}
    ref = {n: k[n] if n in scalars else k[n[:-2]][:, "xyz".index(n[-1])] for n in names}
    res = _simulate(fmu, times, {}, names)
    dev = {"kinematics": max(float(np.abs(res[n] - ref[n]).max()) for n in names)}
    if dev["kinematics"] > PLANT_TOL:
        raise FmuError(f"{fmu.name}: the build-time cross-check failed: the outputs differ from "
                       f"TransportRoll.kinematics by {dev['kinematics']:.2e} "
                       f"(allowed {PLANT_TOL:g})")
    return CheckRun(times, {}, ref, res, dev, float(times[1] - times[0]), float(times[-1]))


def _csv(times: np.ndarray, columns: dict) -> bytes:
    lines = [",".join(["time", *columns])]
    for k, t in enumerate(times):
        lines.append(",".join([repr(float(t)), *(repr(float(c[k])) for c in columns.values())]))
    return ("\n".join(lines) + "\n").encode()


def cross_check_files(run: CheckRun, identifier: str, title: str) -> list[tuple[str, bytes]]:
    """The four cross-check files (names under ``documentation/``)."""
    ref = {n: v for n, v in run.reference.items() if np.all(np.isfinite(v))}
    opt = f"StartTime, 0.0\nStopTime, {run.stop!r}\nStepSize, {run.step!r}\nRelTol, 1e-06\n"
    readme = (
        f"{identifier}: {title}\n\n"
        "Cross-check files (Modelica Association rules): the FMU simulated with fmpy from "
        f"0 to {run.stop:g} s in steps of {run.step:g} s.\n"
        f"{identifier}_in.csv: the inputs (absent for a model without inputs).\n"
        f"{identifier}_ref.csv: the reference, computed independently by the twin Python API "
        "(twin.solve at its own tolerance, warm-started row by row, Pinocchio arm statics; "
        "for the plant its "
        "Python closed form). Row k holds the answer for the inputs of row k - 1 "
        "(co-simulation: doStep(t_(k-1), h) solves the inputs set before it); row 0 those of "
        "row 0. Columns of rows the API found infeasible are left out.\n"
        "Largest deviations of the FMU from the reference at build time: "
        + ", ".join(f"{k} {v:.2e}" for k, v in run.deviations.items()) + " (relative).\n")
    files = [(f"cross-check/{identifier}_ref.csv", _csv(run.times, ref)),
             (f"cross-check/{identifier}_ref.opt", opt.encode()),
             ("cross-check/ReadMe.txt", readme.encode())]
    if run.inputs:
        files.append((f"cross-check/{identifier}_in.csv", _csv(run.times, run.inputs)))
    return files


def platform_folders(fmu: str | Path) -> list[str]:
    """The ``binaries/`` folders an FMU carries (sorted)."""
    with zipfile.ZipFile(fmu) as z:
        return sorted({n.split("/")[1] for n in z.namelist()
                       if n.startswith("binaries/") and n.count("/") >= 2 and n.split("/")[2]})


def export_cross_check(fmu: str | Path, root: str | Path) -> list[Path]:
    """Lay the FMU and its cross-check files out as the FMI Cross-Check repository expects.

    One model directory ``root/fmus/<fmi>/cs/<platform>/twin/<version>/<Model>/`` per platform
    the FMU carries (FMI 2.0: ``linux64``, ``win64``, ``darwin64``, ``aarch64-linux``; FMI 3.0
    the tuples), each with ``<Model>.fmu``, ``<Model>_ref.csv``, ``<Model>_in.csv`` (inputs),
    ``<Model>_ref.opt`` and ``ReadMe.txt``: what ``python -m
    fmpy.cross_check.validate_vendor_repo root`` validates (it reads FMI 1.0 and 2.0, and
    the platforms c-code, darwin64, linux32/64 and win32/64).

    Returns:
        The model directories.
    """
    from fmpy import read_model_description

    fmu = Path(fmu)
    md = read_model_description(str(fmu))
    identifier = md.coSimulation.modelIdentifier
    with zipfile.ZipFile(fmu) as z:
        members = [n for n in z.namelist() if n.startswith("documentation/cross-check/")]
        if not members:
            raise FmuError(f"{fmu}: no documentation/cross-check/ files (not a native twin FMU)")
        files = {Path(n).name: z.read(n) for n in members}
    folders = platform_folders(fmu)
    if not folders:
        raise FmuError(f"{fmu}: no binaries/ (nothing to cross-check)")
    out = []
    for folder in folders:
        model_dir = (Path(root) / "fmus" / md.fmiVersion / "cs" / folder / "twin" / twin_version()
                     / identifier)
        model_dir.mkdir(parents=True, exist_ok=True)
        shutil.copyfile(fmu, model_dir / f"{identifier}.fmu")
        for name, data in files.items():
            (model_dir / name).write_bytes(data)
        out.append(model_dir)
    return out


def known_folders(fmi: int) -> set[str]:
    """Every ``binaries/`` folder name twin writes under FMI ``fmi``."""
    return {p.folder(fmi) for p in PLATFORMS.values() if p.folder(fmi)}

"""Co-simulation master: the plant FMU drives the optimizer FMU (fmpy, FMI 2.0 or 3.0).

Coupling (one way, plant -> optimizer): every optimizer input whose name is a
plant output (``gravity_dir_*``, ``accel_*``, ``alpha_*``) is connected; the
optimizer's wrench inputs are set to ``wrench`` (default zero, because the plant
already supplies the weight: the scenario's own ``[load]`` must not count twice).

Gauss-Seidel with a fixed step h: at each communication point the plant steps
first, t -> t + h, and the optimizer then solves for the plant's state at t + h
(it is quasi-static, its only memory is the warm start). So each row of the
result pairs the plant at t with the forces for it, with no one-step lag.
Row 0 is the state after initialization.

:func:`record_cosim` is the hook for the Rerun recorder (``twin.record``).
"""

from __future__ import annotations

import time
import zipfile
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from ..errors import FmuError
from ..io import atomic_write_text
from ..scenario import Scenario, scenario_from_dict
from .build import SCENARIO_RESOURCE
from .host import Slave
from .variables import WRENCH_NAMES


@dataclass
class CosimResult:
    """The time series of one co-simulation.

    Attributes:
        time_s: Communication points, (K,) [s].
        columns: Every plant and optimizer output by name, (K,) each (units in ``units``).
        units: Unit of each column ("" for dimensionless, flags and counts).
        connected: Optimizer inputs driven by the plant.
        messages: ``(instance, level, text)`` logged by the FMUs.
        wall_time_s: Wall time of the loop [s].
        supply_pressure_Pa: The optimizer's ``supply_pressure`` in the run (None if it has
            none).
    """

    time_s: np.ndarray
    columns: dict[str, np.ndarray]
    units: dict[str, str]
    connected: list[str]
    messages: list[tuple[str, str, str]] = field(default_factory=list)
    wall_time_s: float = 0.0
    supply_pressure_Pa: float | None = None

    @property
    def steps(self) -> int:
        return len(self.time_s) - 1


def bundled_scenario(optimizer_fmu: str | Path) -> Scenario:
    """The scenario inside an optimizer FMU (``resources/scenario.toml``)."""
    import tomllib

    with zipfile.ZipFile(optimizer_fmu) as z:
        try:
            text = z.read(f"resources/{SCENARIO_RESOURCE}").decode("utf-8")
        except KeyError:
            raise FmuError(f"{optimizer_fmu}: no resources/{SCENARIO_RESOURCE}, "
                           "not a twin optimizer FMU") from None
    return scenario_from_dict(tomllib.loads(text), source=str(optimizer_fmu))


def run_cosim(optimizer_fmu, plant_fmu, stop_time: float, step: float, *,
              optimizer_values: dict | None = None, plant_values: dict | None = None,
              wrench=(0.0,) * 6, progress: bool = False,
              connections: list[tuple[str, str]] | None = None) -> CosimResult:
    """Run the co-simulation from t = 0 to ``stop_time`` with step ``step`` [s].

    Args:
        optimizer_fmu, plant_fmu: Paths of the two FMUs.
        stop_time, step: [s]; the number of steps is round(stop_time / step).
        optimizer_values, plant_values: Parameter values by name, set in initialization mode.
        wrench: The optimizer's wrench inputs (6,) [N, N m], held constant.
        progress: Show a tqdm progress bar.
        connections: (plant output, optimizer input) pairs (an SSP's wiring); None: every
            plant output that is an optimizer input of the same name.

    Raises:
        FmuError: an FMU is missing or fails, a name is unknown, or the step is not positive.
    """
    if not (step > 0 and stop_time > 0):
        raise FmuError(f"step ({step!r} s) and stop time ({stop_time!r} s) must be > 0")
    for path in (optimizer_fmu, plant_fmu):
        if not Path(path).is_file():
            raise FmuError(f"{path}: no such FMU (build it with `twin fmu build`)")
    steps = round(stop_time / step)
    plant = optimizer = None
    try:
        plant = Slave(plant_fmu, "plant")
        optimizer = Slave(optimizer_fmu, "optimizer")
        plant_out = plant.outputs("real")
        if connections is None:
            connections = [(n, n) for n in plant_out if n in optimizer.variables
                           and optimizer.variables[n].causality == "input"]
        for out, inp in connections:
            if out not in plant_out or getattr(optimizer.variables.get(inp), "causality",
                                               None) != "input":
                raise FmuError(f"connection plant.{out} -> optimizer.{inp}: not a real plant "
                               "output and an optimizer input")
        connected = [inp for _, inp in connections]
        read_plant = plant.getter(plant_out)
        pick = [plant_out.index(out) for out, _ in connections]
        set_inputs = optimizer.setter(connected)
        readers = {kind: (names, optimizer.getter(names))
                   for kind in ("real", "integer", "boolean")
                   for names in [optimizer.outputs(kind)]}
        clash = set(plant_out) & {n for names, _ in readers.values() for n in names}
        if clash:
            raise FmuError(f"plant and optimizer share output names: {', '.join(sorted(clash))}")

        rows_p, rows_o = [], {k: [] for k in readers}

        def record():
            rows_p.append(y)
            for kind, (_, get) in readers.items():
                rows_o[kind].append(get())

        for s in (plant, optimizer):
            s.enter_initialization(0.0, steps * step)
        plant.set(plant_values or {})
        optimizer.set(optimizer_values or {})
        optimizer.set(dict(zip(WRENCH_NAMES, map(float, wrench))))
        y = read_plant()  # in Initialization Mode: the plant at the start time
        set_inputs([y[i] for i in pick])
        plant.exit_initialization()
        optimizer.exit_initialization()
        supply = (float(optimizer.getter(["supply_pressure"])()[0])
                  if "supply_pressure" in optimizer.variables else None)
        record()
        t0 = time.perf_counter()
        loop = range(steps)
        if progress:
            from tqdm import tqdm

            loop = tqdm(loop, desc="cosim", unit="step")
        for k in loop:
            t = k * step
            plant.do_step(t, step)
            y = read_plant()
            set_inputs([y[i] for i in pick])
            optimizer.do_step(t, step)
            record()
        wall = time.perf_counter() - t0
    finally:
        messages = []
        for s in (plant, optimizer):
            if s is not None:
                messages += [(s.name, level, text) for level, text in s.messages]
                s.close()
    columns = dict(zip(plant_out, np.array(rows_p, dtype=float).T))
    for kind, (names, _) in readers.items():
        dtype = {"real": float, "integer": int, "boolean": bool}[kind]
        values = np.array(rows_o[kind], dtype=dtype).reshape(len(rows_p), len(names))
        columns.update(zip(names, values.T))
    units = {n: _unit(plant, n) for n in plant_out}
    units.update({n: _unit(optimizer, n) for names, _ in readers.values() for n in names})
    return CosimResult(np.arange(steps + 1) * step, columns, units, connected, messages, wall,
                       supply)


def _unit(slave: Slave, name: str) -> str:
    return getattr(slave.variables[name], "unit", None) or ""


def write_csv(result: CosimResult, path: str | Path, header: str = "") -> Path:
    """Write the time series as CSV: ``#`` comment lines (run and units), then one header row."""
    names = ["time", *result.columns]
    units = {"time": "s", **result.units}
    lines = [f"# {line}" for line in header.splitlines()]
    lines.append("# units: " + ", ".join(f"{n} [{units[n]}]" for n in names if units[n]))
    lines.append(",".join(names))
    data = [result.time_s, *result.columns.values()]
    for k in range(len(result.time_s)):
        lines.append(",".join(_cell(column[k]) for column in data))
    return atomic_write_text(path, "\n".join(lines) + "\n")


def _cell(value) -> str:
    if isinstance(value, (bool, np.bool_)):
        return "1" if value else "0"
    if isinstance(value, (int, np.integer)):
        return str(int(value))
    return repr(float(value))


def record_cosim(result: CosimResult, scenario: Scenario, rrd_path: str | Path,
                 max_frames: int = 200) -> bool:
    """Write the co-simulation as a Rerun recording on a ``time`` timeline (``twin.record``).

    Each recorded step carries the FMU's clamp forces as a result (phi and KKT evaluated
    here, for the wrench the forces balance, the FMU's ``total_wrench_*``), the arms posed
    for the plant's apparent gravity g - a, and the pressures; steps where the FMU
    reported no feasible forces become log entries. At most ``max_frames`` steps,
    evenly spaced, keep the file small.

    Returns:
        True once the recording is written.
    """
    from ..errors import InfeasibleLoad
    from ..pipeline import Outcome, arm_model, evaluate
    from ..record import record_sequence
    from ..units import STANDARD_GRAVITY_MPS2
    from .motion import gravity_vector
    from .variables import ACCEL_NAMES, CLAMP_FIELDS, GRAVITY_NAMES, TOTAL_NAMES, clamp_output_names

    cols = result.columns
    count = scenario.count
    steps = len(result.time_s)
    rows = np.unique(np.linspace(0, steps - 1, min(max_frames, steps)).astype(int))
    per_clamp = np.array(clamp_output_names(count)).reshape(count, -1)
    force_names = per_clamp[:, [CLAMP_FIELDS.index(f) for f in ("force_x", "force_y", "force_z")]]
    arms = arm_model(scenario)
    outcomes = []
    for k in rows:
        t = float(result.time_s[k])
        w = np.array([cols[n][k] for n in TOTAL_NAMES])
        if not cols["feasible"][k]:
            infeasible = InfeasibleLoad(
                f"the FMU reported no feasible clamp forces at t = {t:.3f} s "
                f"(status {int(cols['status'][k])})",
                wrench_N=w, unbalanced_wrench_N=np.zeros(6), min_mu=np.nan, mu=scenario.fixture.mu)
            outcomes.append(Outcome(scenario, scenario.problem(wrench_N=w), infeasible=infeasible,
                                    arms=arms))
            continue
        forces = np.array([[cols[n][k] for n in row] for row in force_names])
        gravity = gravity_vector(np.array([cols[n][k] for n in GRAVITY_NAMES]),
                                 STANDARD_GRAVITY_MPS2)
        accel = np.array([cols[n][k] for n in ACCEL_NAMES])
        outcomes.append(evaluate(
            scenario, forces, wrench_N=w, gravity_mps2=gravity - accel, method="fmu",
            iterations=int(cols["iterations"][k]), arms=arms,
            message=f"clamp forces from the optimizer FMU at t = {t:.3f} s"))
    record_sequence(rrd_path, "time", result.time_s[rows], outcomes)
    return True

r"""The holding probability of set pressures: Monte Carlo over the ``[hold]`` uncertainties.

Each sample draws (uniform over the ranges, or normal with the range as +-3 sigma:
``[hold] distribution``) the friction coefficient, the part's mass and centre of mass, each
regulator's pressure error and each clamp's angle error (``angle_error_deg``), and runs the
nonlinear forward twin on the scenario's static load with them. The sample table is drawn
whole from the seed (numpy's PCG64 through SeedSequence) before any work is shared out, and
evaluated in fixed chunks of ``chunk_size`` samples, so the same seed gives the same table on
one worker, on a process pool and on Dask.

A chunk is evaluated batched (:mod:`.sticking`: every sample's touch and sticking equilibrium,
its clamps at their own angles). A sample is **held** on that fast path when its every pad
sticks at the sample's mu, its largest pad displacement is within the position tolerance, every
joint is within its travel, and
the load scaled by 1 -+ ``verdict_margin`` is still held by the same compliant fixture with
every pad inside its cone (so the load share 1 lies inside the admissible interval with that
margin to spare: the linear stick model's forces at those loads are statically admissible).
Every other sample goes to the full forward twin (:func:`twin.forward.hold`, Coulomb at every
pad) and takes its verdict.
"""

from __future__ import annotations

import time
from dataclasses import dataclass

import numpy as np
import pandas as pd

from .confidence import clopper_pearson_lower

CHUNK_SIZE = 250
"""Samples per task: Dask costs a few ms a task, the batched solve amortises its overhead."""
VERDICT_MARGIN = 0.02
"""The admissible interval's margin the fast path checks when ``[forward]`` gives none."""


def draw_samples(scenario, spec, n: int, seed: int) -> pd.DataFrame:
    """The sample table (n rows): sample, mu, mass_kg, com_x_m, com_y_m, com_z_m,
    angle_error_deg_<clamp>, regulator_error_Pa_<group>."""
    from .groups import clamp_groups

    rng = np.random.Generator(np.random.PCG64(np.random.SeedSequence(int(seed))))
    _, group_names = clamp_groups(scenario)

    def draw(centre, half, size):
        centre, half = np.asarray(centre, dtype=float), np.asarray(half, dtype=float)
        if spec.distribution == "normal":
            return centre + (half / 3.0) * rng.standard_normal(size)
        return centre + half * rng.uniform(-1.0, 1.0, size)

    lo, hi = spec.mu_range
    cols = {"sample": np.arange(n), "mu": draw(0.5 * (lo + hi), 0.5 * (hi - lo), n)}
    if spec.mass_range_kg is not None:
        m_lo, m_hi = spec.mass_range_kg
        cols["mass_kg"] = draw(0.5 * (m_lo + m_hi), 0.5 * (m_hi - m_lo), n)
    else:
        cols["mass_kg"] = np.full(n, np.nan)
    com = draw(spec.com_m, spec.com_box_m, (n, 3))
    for k, axis in enumerate("xyz"):
        cols[f"com_{axis}_m"] = com[:, k]
    angles = draw(0.0, spec.angle_error_deg, (n, scenario.count))
    for i, name in enumerate(scenario.clamp_names):
        cols[f"angle_error_deg_{name}"] = angles[:, i]
    errors = draw(0.0, spec.regulator_error_Pa, (n, len(group_names)))
    for g, name in enumerate(group_names):
        cols[f"regulator_error_Pa_{name}"] = errors[:, g]
    return pd.DataFrame(cols)


def _sample_arrays(scenario, table: pd.DataFrame):
    """(mu (S,), mass (S,), com (S, 3), angles (S, N) [deg], error per clamp (S, N) [Pa])."""
    from .groups import clamp_groups

    groups, group_names = clamp_groups(scenario)
    angles = scenario.angles_deg + table[[f"angle_error_deg_{n}"
                                          for n in scenario.clamp_names]].to_numpy()
    errors = table[[f"regulator_error_Pa_{g}" for g in group_names]].to_numpy()[:, groups]
    com = table[["com_x_m", "com_y_m", "com_z_m"]].to_numpy()
    return table["mu"].to_numpy(), table["mass_kg"].to_numpy(), com, angles, errors


def sample_loads(scenario, mass, com):
    """The static load of each sample, (S, 6) [N, N m]: the scenario's w with the weight of the
    sample's mass at its centre of mass (the load as given when there is no gravity)."""
    g = scenario.load.gravity_mps2
    S = len(com)
    if g is None:
        return np.broadcast_to(scenario.wrench_N, (S, 6)).copy()
    g = np.asarray(g, dtype=float)
    force = mass[:, None] * g
    weight = np.concatenate([force, np.cross(com, force)], axis=1)
    return np.asarray(scenario.load.wrench, dtype=float) - weight


@dataclass(frozen=True)
class ChunkJob:
    """What a worker needs to evaluate one chunk of samples."""

    scenario: object
    pressures_Pa: np.ndarray
    table: pd.DataFrame
    tolerance_m: float
    verdict_margin: float


_ARMS: dict = {}


def _arms(scenario):
    """The scenario's FixtureArms, built once per process."""
    from ..arm import FixtureArms

    key = scenario.model_dump_json()
    if key not in _ARMS:
        _ARMS.clear()
        _ARMS[key] = FixtureArms.from_scenario(scenario)
    return _ARMS[key]


def _fast_path(scenario, arms, fopts, pressures, table, tolerance_m, margin):
    """The batched sticking solve of every sample: (decided (S,), rows of results)."""
    from .model import linear_stick
    from .stack import base_fixture, stack_geometries
    from .sticking import solve_stacked

    mu, mass, com, angles, errors = _sample_arrays(scenario, table)
    S, N = angles.shape
    p = np.maximum(pressures[None, :] + errors, 0.0)
    w = sample_loads(scenario, mass, com)
    fx = base_fixture(scenario, arms, fopts)
    gravity = np.broadcast_to(arms.default_gravity_mps2, (S, 3))
    st = stack_geometries(scenario, arms, fx, angles, w, gravity, p)
    rows = st.fixture.rows
    press = np.abs((rows.efficiency * rows.clamp_area_m2 * rows.moment_arm_m
                    * p.ravel()) / rows.lever_m).reshape(S, N).sum(axis=1)
    tol_N = fopts.tolerance * np.maximum(np.maximum(np.linalg.norm(w[:, :3], axis=1), press), 1.0)
    states = solve_stacked(st, tol_N)
    f = states.f.reshape(S, N, 3)
    z = st.fixture.normals.reshape(S, N, 3)
    T = st.fixture.tangents.reshape(S, N, 3, 2)

    def cone_use(forces):
        n = np.einsum("smk,smk->sm", z, forces)
        t = np.linalg.norm(np.einsum("smka,smk->sma", T, forces), axis=-1)
        return np.where(n > 0, t / (mu[:, None] * np.maximum(n, 1e-300)), np.inf)

    use = cone_use(f)
    B = st.fixture.B.reshape(S, N, 3, 6)
    disp = np.linalg.norm(np.einsum("smkj,sj->smk", B, states.d), axis=-1).max(axis=1)
    ok = states.converged & (use.max(axis=1) <= 1.0) & (disp <= tolerance_m)
    if ok.any():  # every joint within its travel (else the forward twin has a stop to model)
        from .travel import beyond_travel

        ok &= ~beyond_travel(st, states).any(axis=(1, 2))
    if ok.any() and margin > 0:  # the load share 1 -+ margin: still inside the cones?
        model = linear_stick(st, states, p, p)
        for sign in (1.0, -1.0):
            forces, _ = model.predict(p, p, (1.0 + sign * margin) * w)
            ok &= cone_use(forces).max(axis=1) <= 1.0
    return ok, use.max(axis=1), disp


def _full(scenario, arms, pressures, row, tolerance_m):
    """One sample through the full forward twin: (held, verdict, largest cone use, displacement)."""
    from ..forward import hold

    changes = {"fixture.mu": float(row["mu"]),
               "forward.position_tolerance_m": float(tolerance_m)}
    if scenario.load.gravity_mps2 is not None and np.isfinite(row["mass_kg"]):
        changes["part.mass_kg"] = float(row["mass_kg"])
        changes["part.center_of_mass_m"] = [float(row[f"com_{a}_m"]) for a in "xyz"]
    for i, name in enumerate(scenario.clamp_names):
        changes[f"fixture.clamps[{i}].angle_deg"] = float(
            scenario.angles_deg[i] + row[f"angle_error_deg_{name}"])
    sample = scenario.updated(changes)
    from .groups import clamp_groups

    groups, names = clamp_groups(scenario)
    errors = np.array([row[f"regulator_error_Pa_{g}"] for g in names])[groups]
    from .stack import turned_arms

    r = hold(sample, np.maximum(pressures + errors, 0.0),
             arms=turned_arms(sample, arms, sample.angles_deg))
    return r.verdict == "held", r.verdict, float(np.max(r.cone_use)), float(r.pad_displacement_m)


def evaluate_chunk(job: ChunkJob) -> pd.DataFrame:
    """The results of one chunk of samples (its rows, plus held, verdict, path,
    max_cone_use, displacement_m)."""
    from ..forward import forward_options

    scenario, table = job.scenario, job.table.reset_index(drop=True)
    arms = _arms(scenario)
    fopts = forward_options(scenario)
    p = np.asarray(job.pressures_Pa, dtype=float)
    ok, use, disp = _fast_path(scenario, arms, fopts, p, table, job.tolerance_m,
                               job.verdict_margin)
    held = ok.copy()
    verdict = np.where(ok, "held", "").astype(object)
    path = np.where(ok, "stick", "forward").astype(object)
    for k in np.flatnonzero(~ok):
        held[k], verdict[k], use[k], disp[k] = _full(scenario, arms, p, table.iloc[k],
                                                     job.tolerance_m)
    out = table.copy()
    out["held"] = held
    out["verdict"] = verdict.astype(str)
    out["path"] = path.astype(str)
    out["max_cone_use"] = use
    out["displacement_m"] = disp
    return out


@dataclass(frozen=True)
class MonteCarloResult:
    """The holding probability of one set of pressures.

    Attributes:
        scenario: The scenario; pressures_Pa: the pressures checked (N,) [Pa].
        table: One row per sample (the draws and the results), sorted by sample.
        seed: The seed; executor: "serial", "processes" or "dask"; wall_time_s [s].
    """

    scenario: object
    pressures_Pa: np.ndarray
    table: pd.DataFrame
    seed: int
    executor: str
    wall_time_s: float
    label: str = ""

    @property
    def samples(self) -> int:
        return len(self.table)

    @property
    def held(self) -> int:
        return int(self.table["held"].sum())

    @property
    def held_share(self) -> float:
        return self.held / self.samples

    @property
    def held_share_lower_95(self) -> float:
        return clopper_pearson_lower(self.held, self.samples, 0.95)

    @property
    def failed(self) -> pd.DataFrame:
        return self.table[~self.table["held"]]

    @property
    def worst(self) -> pd.Series:
        """The worst sample: a failed one if any (the largest cone use among them), else the
        held one with the least friction margin."""
        t = self.table
        pool = t[~t["held"]] if (~t["held"]).any() else t
        return pool.loc[pool["max_cone_use"].fillna(np.inf).idxmax()]

    @property
    def samples_per_second(self) -> float:
        return self.samples / max(self.wall_time_s, 1e-12)

    def to_dict(self) -> dict:
        """The ``monte_carlo`` object of ``twin hold --json``."""
        worst = self.worst
        return {
            "samples": self.samples, "held": self.held, "held_share": self.held_share,
            "held_share_lower_95": self.held_share_lower_95, "seed": int(self.seed),
            "worst": {k: (v.item() if hasattr(v, "item") else v) for k, v in worst.items()},
            "fast_path": int((self.table["path"] == "stick").sum()),
            "wall_time_s": self.wall_time_s,
        }

    def lines(self) -> list[str]:
        w = self.worst
        label = f" ({self.label})" if self.label else ""
        return [
            (f"Monte Carlo{label}: {self.held} of {self.samples} samples held "
             f"({100 * self.held_share:.2f} %; at least {100 * self.held_share_lower_95:.2f} % "
             f"with 95 % confidence, Clopper-Pearson), seed {self.seed}"),
            (f"worst sample {int(w['sample'])}: {w['verdict']}, cone use "
             f"{100 * w['max_cone_use']:.1f} % at mu = {w['mu']:.3f}, displacement "
             f"{1e3 * w['displacement_m']:.3f} mm"),
            (f"{self.samples} forward samples in {self.wall_time_s:.2f} s "
             f"({self.samples_per_second:.0f} per second, {self.executor}; "
             f"{int((self.table['path'] == 'stick').sum())} on the batched stick path)"),
        ]

    def write_failed(self, path) -> str:
        """The failed samples and the worst one (column ``worst``) as a Parquet table."""
        from ..io import atomic_output

        table = self.failed.copy()
        worst = int(self.worst["sample"])
        if worst not in set(table["sample"]):
            table = pd.concat([table, self.table[self.table["sample"] == worst]])
        table["worst"] = table["sample"] == worst
        with atomic_output(path) as tmp:  # the project's output rules: whole or not at all
            table.reset_index(drop=True).to_parquet(tmp, index=False)
        return str(path)


def _chunks(table: pd.DataFrame, size: int):
    return [table.iloc[i:i + size] for i in range(0, len(table), size)]


def monte_carlo(scenario, pressures_Pa, samples: int, *, seed: int = 0, workers: int = 1,
                scheduler=None, chunk_size: int = CHUNK_SIZE, progress: bool = False,
                spec=None, label: str = "") -> MonteCarloResult:
    """The holding probability of the pressures under the ``[hold]`` uncertainties.

    Args:
        scenario: The scenario (its ``[hold]`` ranges, ``[forward]`` options).
        pressures_Pa: The set pressures (N,) [Pa].
        samples: N samples.
        seed: The seed of the sample table.
        workers: Processes (1: in this process); with ``scheduler="local"`` Dask workers.
        scheduler: A Dask scheduler address, ``"local"`` (a LocalCluster here) or a
            ``distributed.Client``; None: no Dask.
        chunk_size: Samples per task (the table does not depend on it... only on the seed).
        spec: The resolved ``[hold]`` (default: the scenario's).
    """
    from .options import hold_spec

    t0 = time.perf_counter()
    arms = _arms(scenario)
    spec = spec or hold_spec(scenario, arms)
    table = draw_samples(scenario, spec, int(samples), seed)
    margin = float(scenario.forward.get("verdict_margin", VERDICT_MARGIN))
    jobs = [ChunkJob(scenario, np.asarray(pressures_Pa, dtype=float), chunk,
                     spec.position_tolerance_m, margin) for chunk in _chunks(table, chunk_size)]
    if scheduler is not None:
        parts, executor = _dask(jobs, scheduler, workers), "dask"
    elif workers > 1 and len(jobs) > 1:
        parts, executor = _processes(jobs, workers), "processes"
    else:
        parts, executor = (evaluate_chunk(j) for j in jobs), "serial"
    from tqdm.auto import tqdm

    done = []
    with tqdm(total=len(table), unit="sample", desc="monte carlo", disable=not progress) as bar:
        for part in parts:
            done.append(part)
            bar.update(len(part))
    out = pd.concat(done).sort_values("sample", kind="stable").reset_index(drop=True)
    return MonteCarloResult(scenario, np.asarray(pressures_Pa, dtype=float), out, int(seed),
                            executor, time.perf_counter() - t0, label)


def _processes(jobs, workers: int):
    import multiprocessing
    from concurrent.futures import ProcessPoolExecutor, as_completed

    context = multiprocessing.get_context("forkserver")
    context.set_forkserver_preload(["twin.setpoints.montecarlo"])
    with ProcessPoolExecutor(max_workers=workers, mp_context=context) as pool:
        futures = [pool.submit(evaluate_chunk, j) for j in jobs]
        for future in as_completed(futures):
            yield future.result()


def _dask(jobs, scheduler, workers: int):
    from distributed import Client, LocalCluster
    from distributed import as_completed as dask_completed

    cluster = None
    if scheduler == "local":
        cluster = LocalCluster(n_workers=max(workers, 1), threads_per_worker=1, processes=True,
                               dashboard_address=None)
        client = Client(cluster)
    elif isinstance(scheduler, str):
        client = Client(scheduler)
    else:
        client = scheduler
    try:
        futures = client.map(evaluate_chunk, jobs, pure=False)
        for future in dask_completed(futures):
            yield future.result()
    finally:
        if client is not scheduler:
            client.close()
        if cluster is not None:
            cluster.close()

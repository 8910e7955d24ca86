"""Run a study: serial, over a process pool, or on a Dask distributed cluster.

Every executor runs the same chunks (:func:`twin.study.cases.plan_chunks`, which
does not depend on the executor) through :func:`twin.study.worker.solve_chunk`,
so their tables agree. Each finished chunk goes to the results store at once
(:class:`~twin.study.store.ResultStore`); a rerun with the same ``out`` skips
the stored cases. Dask costs a few milliseconds a task, so cases travel in
chunks of ``run.chunk_size`` (default 1000), not one by one.
"""

from __future__ import annotations

import multiprocessing
import signal
import time
from collections import defaultdict
from collections.abc import Callable, Iterator
from concurrent.futures import ProcessPoolExecutor, as_completed
from contextlib import contextmanager
from dataclasses import dataclass, field
from pathlib import Path

import pandas as pd
from tqdm.auto import tqdm

from .cases import Chunk, case_table, plan_chunks
from .spec import Study
from .store import ResultStore
from .table import normalise
from .warmup import warm
from .worker import solve_chunk


@dataclass
class StudyRun:
    """What a run produced.

    Attributes:
        study: The study.
        table: One row per case, sorted by case (see :mod:`twin.study.table`).
        out: The results directory, or None for an in-memory run.
        computed_cases: Cases solved by this run.
        reused_cases: Cases found finished in the store.
        stage_seconds: Seconds per stage: ``cases``, ``optimizer``, ``arms``, ``table`` (summed over
            workers), ``io`` (store writes and the final table) and ``wall``.
        arms: Whether the arm statics ran (``[run] arms`` of the study file).
        executor: ``"serial"``, ``"processes"`` or ``"dask"``.
    """

    study: Study
    table: pd.DataFrame
    out: Path | None
    computed_cases: int
    reused_cases: int
    stage_seconds: dict[str, float] = field(default_factory=dict)
    arms: bool = False
    executor: str = "serial"

    @property
    def cases_per_second(self) -> float:
        """Computed cases per second of wall time [1/s]."""
        return self.computed_cases / max(self.stage_seconds.get("wall", 0.0), 1e-12)


def _serial(chunks: list[Chunk]) -> Iterator:
    for chunk in chunks:
        yield solve_chunk(chunk)


WORKER_MODULES = ("twin.study.worker", "twin.study.warmup")
"""Imported by the process pool's fork server once, before the workers start."""


def _start_fork_server() -> None:
    """Start the fork server with Ctrl-C ignored, so that it and every worker it forks inherit
    that: a Ctrl-C in the terminal then interrupts this process only (one line, exit 130),
    which stops the workers itself (:func:`_stop_workers`), and no worker prints a traceback."""
    from multiprocessing import forkserver

    try:
        previous = signal.signal(signal.SIGINT, signal.SIG_IGN)
    except ValueError:  # not the main thread: signals are not ours to set
        forkserver.ensure_running()
        return
    try:
        forkserver.ensure_running()
    finally:
        signal.signal(signal.SIGINT, previous)


@contextmanager
def _interrupt_deferred():
    """Hold a Ctrl-C back until the block ends (then raise it), so that the workers the block
    starts are all known to the pool and stopped with it: a worker started after the run let
    go of the pool would print a traceback, reading a pool that is gone."""
    pending = []
    try:
        previous = signal.signal(signal.SIGINT, lambda signum, frame: pending.append(signum))
    except ValueError:  # not the main thread
        yield
        return
    try:
        yield
    finally:
        signal.signal(signal.SIGINT, previous)
        if pending:
            raise KeyboardInterrupt


def _stop_workers(pool: ProcessPoolExecutor) -> None:
    """Terminate the pool's workers now (an interrupted or failed run does not wait for
    their chunks)."""
    for process in list((getattr(pool, "_processes", None) or {}).values()):
        try:
            process.terminate()
        except (OSError, ValueError, AttributeError):
            pass  # gone already


def _processes(chunks: list[Chunk], workers: int) -> Iterator:
    context = multiprocessing.get_context("forkserver")
    context.set_forkserver_preload(list(WORKER_MODULES))
    _start_fork_server()
    pool = ProcessPoolExecutor(max_workers=workers, mp_context=context, initializer=warm)
    futures = []
    try:
        with _interrupt_deferred():  # submit starts the workers
            futures = [pool.submit(solve_chunk, c) for c in chunks]
        for future in as_completed(futures):
            yield future.result()
    except BaseException:  # KeyboardInterrupt, GeneratorExit (the caller stopped), an error
        for future in futures:
            future.cancel()
        _stop_workers(pool)
        raise
    finally:
        pool.shutdown(wait=True, cancel_futures=True)


def _dask(chunks: list[Chunk], scheduler, workers: int) -> Iterator:
    from distributed import Client, LocalCluster
    from distributed import as_completed as dask_completed

    cluster = None
    if scheduler == "local":
        cluster = LocalCluster(
            n_workers=workers, threads_per_worker=1, processes=True, dashboard_address=None
        )
        client = Client(cluster)
    elif isinstance(scheduler, str):
        client = Client(scheduler)
    else:
        client = scheduler  # a distributed.Client
    try:
        client.run(warm)
        futures = client.map(solve_chunk, chunks, pure=False)
        try:
            for future in dask_completed(futures):
                yield future.result()
        finally:
            client.cancel(futures)
    finally:
        if client is not scheduler:
            client.close()
        if cluster is not None:
            cluster.close()


def run_study(
    study: Study,
    out: str | Path | None = None,
    *,
    workers: int = 1,
    scheduler=None,
    chunk_size: int | None = None,
    restart: bool = False,
    progress: bool = False,
    mode: str = "batch",
    on_chunk: Callable[[pd.DataFrame], None] | None = None,
) -> StudyRun:
    """Run every case of ``study`` not already in the store at ``out``.

    Args:
        study: A loaded study (:func:`twin.study.load_study`).
        out: Results directory (resumable); None keeps everything in memory.
        workers: Processes (1: serial in this process); with ``scheduler="local"`` the
            number of LocalCluster workers.
        scheduler: Dask scheduler address (``"tcp://host:8786"``), ``"local"`` for a
            LocalCluster started here, or a ``distributed.Client``; None for no Dask.
        chunk_size: Cases per task (default ``run.chunk_size`` of the study file).
        restart: Discard stored results first (also those of another study in ``out``).
        progress: Show a tqdm progress bar.
        mode: ``"batch"`` or ``"per-case"`` (one cold twin.solve per case: the baseline).
        on_chunk: Called with each finished chunk's rows after they are stored.
    """
    t0 = time.perf_counter()
    seconds: dict[str, float] = defaultdict(float)
    cases = case_table(study)
    arms = study.file.run.arms
    store = ResultStore(out) if out is not None else None
    done: set[int] = set()
    if store is not None:
        t_io = time.perf_counter()
        manifest = {
            "name": study.name,
            "type": study.type,
            "fingerprint": f"{study.fingerprint}-arms{int(arms)}",
            "cases": len(cases),
            "arms": arms,
            "source": str(study.source or ""),
        }
        store.open(manifest, cases, restart=restart)
        done = store.done_cases()
        seconds["io"] += time.perf_counter() - t_io
    todo = [c for c in cases.index if c not in done]
    chunks = plan_chunks(study, cases, todo, chunk_size, mode, arms)
    seconds["cases"] += time.perf_counter() - t0
    if scheduler is not None:
        results, executor = _dask(chunks, scheduler, workers), "dask"
    elif workers > 1 and len(chunks) > 1:
        results, executor = _processes(chunks, workers), "processes"
    else:
        results, executor = _serial(chunks), "serial"
    fresh, computed = [], 0
    bar = tqdm(
        total=len(cases), initial=len(done), unit="case", desc=study.name, disable=not progress
    )
    try:
        for rows, stage in results:
            for name, value in stage.items():
                seconds[name] += value
            t_io = time.perf_counter()
            if store is not None:
                store.write_chunk(rows)
            else:
                fresh.append(rows)
            seconds["io"] += time.perf_counter() - t_io
            computed += len(rows)
            bar.update(len(rows))
            if on_chunk is not None:
                on_chunk(rows)
    finally:
        bar.close()
        results.close()
    t_io = time.perf_counter()
    if store is not None:
        table = normalise(store.table())
        store.write_results(table)
    else:
        table = pd.DataFrame()
        if fresh:
            table = pd.concat(fresh, ignore_index=True).sort_values("case", kind="stable")
            table = normalise(table.reset_index(drop=True))
    seconds["io"] += time.perf_counter() - t_io
    seconds["wall"] = time.perf_counter() - t0
    return StudyRun(
        study,
        table,
        Path(out) if out is not None else None,
        computed,
        len(done),
        dict(seconds),
        arms,
        executor,
    )

"""Execution of a campaign: batches of runs as tasks, in this process or on Dask (a LocalCluster or an
existing scheduler); each finished batch is handed to the caller's ``on_result`` as it completes."""

from __future__ import annotations

import contextlib
import os
import time
from collections.abc import Callable
from typing import Any

from .. import dispersions
from ..scenario import Scenario
from .simulate import BatchResult, Grid, run_batch
from .storage import config_hash

__all__ = ["MAX_BATCH", "QUIET_WORKERS", "batches", "local_cluster", "run_local", "run_threads", "run_dask"]

#: Runs per task at most: amortises the task overhead and the Moments sent back per task (about 3 MB for a
#: 3,000-sample grid), while keeping the tail, and the work a lost worker takes with it, short.
MAX_BATCH = 32


def batches(pending: list[int], workers: int, batch: int | None) -> list[list[int]]:
    """Split the pending runs into tasks: `batch` runs each if given, else guided self-scheduling (a
    quarter of the remaining runs per worker, at most MAX_BATCH), so tasks shrink to single runs at the
    end and no worker idles long on the tail."""
    out: list[list[int]] = []
    i = 0
    while i < len(pending):
        rest = len(pending) - i
        b = batch if batch is not None else max(1, min(MAX_BATCH, rest // max(1, 4 * workers)))
        out.append(pending[i : i + b])
        i += b
    return out


#: Dask configuration of the LocalCluster's workers. A worker's own background work runs on the cores the
#: runs need: the statistical profiler (every 10 ms), the memory and system monitors (100 and 500 ms),
#: 4-5 % of a core per worker; 2-2.5 % with the profiler off and the monitors at 1 s and 2 s
#: (docs/benchmarks.md). Memory limits still apply, checked every second.
QUIET_WORKERS = {
    "distributed.worker.profile.enabled": False,
    "distributed.worker.memory.monitor-interval": "1s",
    "distributed.admin.system-monitor.interval": "2s",
}

Job = tuple[Scenario, int, str, Grid, list[dispersions.Entry]]  # scenario, seed, nav, grid, path entries


def run_local(
    job: Job, pending: list[int], batch: int | None, on_result: Callable[[BatchResult], None]
) -> int:
    """Run the pending runs in this process (workers = 0: debugging, references); returns 1."""
    scenario, seed, nav, grid, paths = job
    for b in batches(pending, 1, batch or 1):
        on_result(run_batch(scenario, seed, b, nav, grid, paths))
    return 1


def run_threads(
    job: Job, pending: list[int], workers: int, batch: int | None, on_result: Callable[[BatchResult], None]
) -> int:
    """Run the pending runs on `workers` threads of this process (no Dask: no cluster to start, no results
    to serialise; the C++ loop releases the GIL, so the loops run in parallel and only the Python parts of
    the runs take turns); returns the thread count."""
    from concurrent.futures import ThreadPoolExecutor, as_completed

    scenario, seed, nav, grid, paths = job
    with ThreadPoolExecutor(max_workers=workers, thread_name_prefix="tse3gnc-mc") as pool:
        futures = {
            pool.submit(run_batch, scenario, seed, b, nav, grid, paths): b
            for b in batches(pending, workers, batch)
        }
        try:
            for fut in as_completed(futures):
                try:
                    res = fut.result()
                except Exception as exc:  # noqa: BLE001 - report its runs, as run_dask does
                    res = BatchResult(failed={i: f"{type(exc).__name__}: {exc}" for i in futures[fut]})
                on_result(res)
        finally:
            for f in futures:
                f.cancel()
    return workers


def local_cluster(n_workers: int) -> Any:
    """The campaign's LocalCluster: one single-threaded worker process each, QUIET_WORKERS, no dashboard."""
    import logging

    import dask
    from distributed import LocalCluster

    with dask.config.set(QUIET_WORKERS):  # the Nannies keep it for a worker they restart
        return LocalCluster(
            n_workers=n_workers,
            threads_per_worker=1,
            processes=True,
            dashboard_address=None,
            # no dashboard, and its HTTP server (health, metrics) on a free port rather than 8787
            scheduler_kwargs={"dashboard": False, "dashboard_address": ":0"},
            silence_logs=logging.ERROR,
        )


def run_dask(
    job: Job,
    pending: list[int],
    workers: int | None,
    scheduler: str | None,
    batch: int | None,
    retries: int,
    on_result: Callable[[BatchResult], None],
    clock: dict[str, float],
) -> int:
    """Submit the pending runs to a Dask cluster, hand each batch over when done; return the worker count
    (threads of the scheduler's workers, or the LocalCluster's processes)."""
    from distributed import Client, as_completed

    scenario, seed, nav, grid, paths = job
    cluster = None
    if scheduler is not None:
        client = Client(scheduler)
        n_workers = max(1, sum(client.nthreads().values()))
    else:
        n_workers = int(workers or os.cpu_count() or 1)
        n_workers = max(1, min(n_workers, len(pending)))
        cluster = local_cluster(n_workers)
        client = Client(cluster)

    futures = []
    try:
        client.wait_for_workers(1)
        if scheduler is not None:
            n_workers = max(1, sum(client.nthreads().values()))
        clock["ready"] = time.perf_counter()  # the cluster is up: from here on the runs' clock
        # The scenario travels inside each task (a few kB), not scattered: a scattered copy lives only on the
        # workers it was sent to, and tasks that depend on it are lost with them (seen as "already
        # forgotten" cancellations when a worker was killed).
        tag = config_hash(scenario)[:12]
        batch_of: dict[str, list[int]] = {}
        for b in batches(pending, n_workers, batch):
            key = f"tse3gnc-mc-{tag}-{seed}-{nav}-{b[0]}-{b[-1]}-{os.getpid()}"
            batch_of[key] = b
            fut = client.submit(
                run_batch, scenario, seed, b, nav, grid, paths, retries=retries, pure=False, key=key
            )
            futures.append(fut)
        for fut in as_completed(futures):
            try:
                res: Any = fut.result()
            except Exception as exc:  # noqa: BLE001 - e.g. KilledWorker after the retries: report its runs
                res = BatchResult(failed={i: f"{type(exc).__name__}: {exc}" for i in batch_of[fut.key]})
            on_result(res)
            fut.release()
    finally:
        for f in futures:
            with contextlib.suppress(Exception):
                f.cancel()
        with contextlib.suppress(Exception):
            client.close()
        if cluster is not None:
            with contextlib.suppress(Exception):
                cluster.close()
    return n_workers

"""Dask execution of a campaign: batches of runs as tasks on a LocalCluster or an existing scheduler."""

from __future__ import annotations

import contextlib
import os
import time
from collections.abc import Callable
from typing import Any

from ..scenario import Scenario
from .simulate import run_batch
from .storage import config_hash

__all__ = ["batches", "run_dask"]

MAX_BATCH = 8  # runs per Dask task: amortises task overhead while keeping the tail (and a lost batch) short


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


def run_dask(
    scenario: Scenario,
    seed: int,
    nav: str,
    pending: list[int],
    workers: int | None,
    scheduler: str | None,
    batch: int | None,
    retries: int,
    store: Callable[[list[tuple[int, Any]]], None],
    clock: dict[str, float],
) -> int:
    """Submit the pending runs to a Dask cluster, store each batch when done; return the worker count."""
    import logging

    from distributed import Client, LocalCluster, as_completed

    cluster = None
    if scheduler is not None:
        client = Client(scheduler)
        n_workers = max(1, sum(client.nthreads().values()))
    else:
        n_workers = int(workers or os.cpu_count() or 1)
        n_workers = max(1, min(n_workers, len(pending)))
        cluster = LocalCluster(
            n_workers=n_workers,
            threads_per_worker=1,
            processes=True,
            dashboard_address=None,
            # no dashboard, and its HTTP server (health, metrics) on a free port rather than 8787
            scheduler_kwargs={"dashboard": False, "dashboard_address": ":0"},
            silence_logs=logging.ERROR,
        )
        client = Client(cluster)
    futures = []
    try:
        client.wait_for_workers(1)
        clock["ready"] = time.perf_counter()  # the cluster is up: from here on the runs' clock
        scen = client.scatter(scenario, broadcast=True)
        tag = config_hash(scenario)[:12]
        batch_of: dict[str, list[int]] = {}
        for b in batches(pending, n_workers, batch):
            key = f"tse3gnc-mc-{tag}-{seed}-{nav}-{b[0]}-{b[-1]}-{os.getpid()}"
            batch_of[key] = b
            futures.append(client.submit(run_batch, scen, seed, b, nav, retries=retries, pure=False, key=key))
        for fut in as_completed(futures):
            try:
                res = fut.result()
            except Exception as exc:  # noqa: BLE001 - e.g. KilledWorker after the retries: report its runs
                res = [(i, f"{type(exc).__name__}: {exc}") for i in batch_of[fut.key]]
            store(res)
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

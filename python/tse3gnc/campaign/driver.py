"""The campaign: validate the arguments, open the store, run the pending runs, merge and store each batch
as it arrives, then summarise from the store."""

from __future__ import annotations

import json
import os
import sys
import threading
import time
from pathlib import Path
from typing import Any

import numpy as np

from .. import dispersions
from ..scenario import Scenario
from .execution import run_dask, run_local, run_threads
from .moments import Moments
from .report import open_campaign
from .simulate import BatchResult, Grid, resolve_nav
from .statistics import summarize_campaign
from .storage import Store, manifest, store_url, write_file

__all__ = ["montecarlo"]

_COMMIT_RUNS = 32


def _check_int(name: str, x: Any, lowest: int) -> None:
    if isinstance(x, bool) or not isinstance(x, int | np.integer) or x < lowest:
        kind = "positive" if lowest > 0 else "non-negative"
        raise ValueError(f"argument {name!r} must be a {kind} integer, got {x!r}")


def _preload(figures: bool) -> None:
    """Import the modules of the statistics and figures (xarray, which imports dask.array, and matplotlib's
    Figure and Agg), so that the end of the campaign does not wait for them."""
    import xarray  # noqa: F401

    xarray.Dataset({"x": ("t", np.zeros(1))})  # its first Dataset imports dask.array
    if figures:
        import matplotlib.backends.backend_agg  # noqa: F401
        import matplotlib.figure  # noqa: F401


def montecarlo(
    scenario: Scenario | str,
    runs: int,
    workers: int | None = None,
    scheduler: str | None = None,
    out: str | Path | None = None,
    seed: int = 0,
    nav: str | None = None,
    progress: bool = True,
    batch: int | None = None,
    retries: int = 3,
    figures: bool = True,
    filter: str | None = None,
    retention: str | None = None,
    commit_s: float = 10.0,
    processes: bool = True,
) -> dict[str, Any]:
    """Run (or resume) a Monte Carlo campaign of `runs` dispersed closed-loop runs and return its summary.

    scenario: a Scenario or a name/path for Scenario.load; its [dispersions] table declares the dispersions
      (tse3gnc.dispersions). workers: size of the LocalCluster (processes, one thread each; default
      os.cpu_count()); 0 runs in this process without Dask. scheduler: address of an existing Dask
      scheduler instead. out: campaign folder or fsspec URL (default mc_<scenario>); the store is
      out/campaign.zarr and finished runs already there are skipped. seed: master seed; run i uses
      SeedSequence(seed).spawn(runs)[i]. nav: "ukf", "truth" or the scenario's. filter: "ukf", "ekf" or
      "iekf" in place of the scenario's [filter] type. retention: "summary", "decimated" or "full" in place
      of the scenario's [dispersions] retention (both become part of the configuration hash). processes:
      False runs the batches on `workers` threads of this process instead of a Dask LocalCluster
      (execution.run_threads: the C++ loop releases the GIL; no cluster to start, no results to serialise;
      a crash in a run then ends the campaign, which a rerun resumes).
    batch: runs per task (default: guided, from 32 down to 1 at the end). retries: Dask retries of a task
      whose worker died or that raised. commit_s: the client buffers finished batches and commits them to
      the store at most every commit_s seconds, once 32 runs are waiting or 6 commit_s have passed (and
      at the end, or on Ctrl-C): one atomic commit per flush; a client killed without warning loses at
      most the runs of the last 6 commit_s seconds, which a resume reruns with the same results.

    The summary (also out/summary.json) has the statistics of all finished runs (statistics.summarize_
    campaign) and, for this invocation: wall_s (startup_s, runs_s, statistics_s its parts), runs_new,
    runs_per_s (over runs_s), workers, merge_s and store_s (client time merging and writing batches) and
    failed (run: error).
    """
    t0 = time.perf_counter()
    if isinstance(scenario, str | Path):
        scenario = Scenario.load(scenario)
    _check_int("runs", runs, 1)
    _check_int("seed", seed, 0)
    if workers is not None and scheduler is not None:
        raise ValueError("give either 'workers' (a local cluster) or 'scheduler' (an existing one), not both")
    if workers is not None:
        _check_int("workers", workers, 0)
    if batch is not None:
        _check_int("batch", batch, 1)
    if filter is not None:
        from ..run import FILTERS

        if filter not in FILTERS:
            raise ValueError(f"argument 'filter' must be one of {', '.join(FILTERS)}, got {filter!r}")
        scenario = scenario.with_overrides(filter={"type": filter})
    if retention is not None:
        Grid.of(scenario, retention)  # the argument's check
        scenario = scenario.with_overrides(dispersions={"retention": retention})
    nav = resolve_nav(scenario, nav)
    grid = Grid.of(scenario)
    paths = dispersions.check(scenario)
    root = str(out) if out is not None else f"mc_{scenario.name}"
    want = dict(manifest(scenario, int(seed), nav), filter=scenario.config["filter"]["type"])
    store = Store.open_for(store_url(root), want, grid)
    done = set(store.done_runs().tolist())
    pending = [i for i in range(runs) if i not in done]
    merged: Moments = store.moments(grid)  # type: ignore[assignment]
    failed: dict[int, str] = {}
    acc = {"merge_s": 0.0, "store_s": 0.0, "ready": time.perf_counter(), "last": time.perf_counter()}

    from tqdm import tqdm

    bar = tqdm(
        total=runs,
        initial=runs - len(pending),
        unit="run",
        desc=f"mc {scenario.name}",
        disable=not progress,
        smoothing=0.05,
        dynamic_ncols=True,
    )

    buffer: list[BatchResult] = []
    acc["flushed"] = time.perf_counter()

    def flush() -> None:
        if buffer:
            acc["store_s"] += store.append(BatchResult.concat(buffer), merged, grid, capacity=runs)
            buffer.clear()
        acc["flushed"] = time.perf_counter()

    def on_result(res: BatchResult) -> None:
        failed.update(res.failed)
        if res.rows:
            t = time.perf_counter()
            merged.merge(Moments.from_arrays(res.moments or {}))
            acc["merge_s"] += time.perf_counter() - t
            buffer.append(res)
            # a commit costs about 0.2 CPU-s (one write per array): at least commit_s apart, and with at
            # least _COMMIT_RUNS runs unless 6 commit_s have passed (a slow or loaded machine)
            waited = time.perf_counter() - acc["flushed"]
            if waited >= commit_s and (
                sum(len(b.rows) for b in buffer) >= _COMMIT_RUNS or waited >= 6 * commit_s
            ):
                flush()
        bar.update(len(res.rows) + len(res.failed))
        acc["last"] = time.perf_counter()

    job = (scenario, int(seed), nav, grid, paths)
    n_workers = 0
    # the statistics' imports, in the background while the runs go on (about 1 CPU-s); joined before the
    # statistics, whose figures fork (a fork during an import would leave the child without the module)
    preload = threading.Thread(target=_preload, args=(figures,), daemon=True)
    if pending:
        preload.start()
    try:
        if pending and workers == 0:
            n_workers = run_local(job, pending, batch, on_result)
        elif pending and not processes and scheduler is None:
            n = max(1, min(int(workers or os.cpu_count() or 1), len(pending)))
            n_workers = run_threads(job, pending, n, batch, on_result)
        elif pending:
            n_workers = run_dask(job, pending, workers, scheduler, batch, retries, on_result, acc)
        flush()
    except KeyboardInterrupt:
        flush()
        bar.close()
        print(
            f"\ninterrupted: {store.committed} runs are in {store.url}; rerun the same command to resume",
            file=sys.stderr,
        )
        raise
    finally:
        bar.close()
    t_stats = time.perf_counter()
    if preload.is_alive():
        preload.join()
    store.finish()
    runs_ds, stats = open_campaign(root)
    summary = summarize_campaign(runs_ds, stats, merged, store.manifest)
    if figures:
        from .figures import figures as make_figures

        for name, png in make_figures(summary, runs_ds, stats).items():
            write_file(root, name, png)
    new = len(pending) - len(failed)
    runs_s = acc["last"] - acc["ready"]
    summary.update(
        runs_requested=int(runs),
        runs_new=new,
        workers=n_workers,
        wall_s=time.perf_counter() - t0,
        startup_s=acc["ready"] - t0,
        runs_s=runs_s,
        statistics_s=time.perf_counter() - t_stats,
        merge_s=acc["merge_s"],
        store_s=acc["store_s"],
        runs_per_s=new / runs_s if new and runs_s > 0 else None,
        failed={str(k): v for k, v in sorted(failed.items())},
    )
    write_file(root, "summary.json", (json.dumps(summary, indent=2) + "\n").encode())
    if failed:
        first = min(failed)
        print(
            f"warning: {len(failed)} runs failed (run {first}: {failed[first]}); rerun to retry them",
            file=sys.stderr,
        )
    return summary

"""The campaign: validate the arguments, check the folder, run the pending runs, store, summarise."""

from __future__ import annotations

import sys
import time
from pathlib import Path
from typing import Any

import numpy as np

from ..scenario import Scenario
from .execution import run_dask
from .simulate import resolve_nav, run_batch
from .statistics import campaign_statistics
from .storage import check_or_create_manifest, finished_runs, manifest, remove_partials, write_json, write_run

__all__ = ["montecarlo"]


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
) -> dict[str, Any]:
    """Run (or resume) a Monte Carlo campaign of `runs` dispersed closed-loop runs and return its summary.

    scenario: a Scenario or a name/path for Scenario.load; its [dispersions] table declares the dispersions.
    workers: size of the LocalCluster (processes, one thread each; default os.cpu_count()); 0 runs in this
      process without Dask (debugging, references). scheduler: address of an existing Dask scheduler instead.
    out: the campaign folder (default mc_<scenario>); finished runs already there are skipped.
    seed: master seed; run i uses SeedSequence(seed).spawn(runs)[i]. nav: "ukf", "truth" or the scenario's.
    filter: "ukf", "ekf" or "iekf" in place of the scenario's [filter] type (it becomes part of the
      scenario, so of the campaign's configuration hash).
    batch: runs per Dask task (default: guided, from 8 down to 1 at the end). retries: Dask retries of a task
      whose worker died or that raised.

    The summary (also written to out/summary.json) has scenario, seed, nav, filter, runs (finished runs),
    converged_fraction (position within 5 % of its initial error and staying, in a run that completed),
    completed_fraction, collided_fraction, t_pos_5pct_s (quantiles 0.05, 0.5, 0.95 of the converged
    runs), mean_nees, mean_nis, nees/nis_band_fraction (share of samples whose across-run mean lies in
    its 95 % chi-square band), RMS errors, control effort, wall_s (this invocation; startup_s, runs_s and
    statistics_s its parts), runs_new, runs_per_s (over runs_s), workers and failed (run: error).
    """
    t0 = time.perf_counter()
    if isinstance(scenario, str | Path):
        scenario = Scenario.load(scenario)
    if isinstance(runs, bool) or not isinstance(runs, int | np.integer) or runs < 1:
        raise ValueError(f"argument 'runs' must be a positive integer, got {runs!r}")
    if isinstance(seed, bool) or not isinstance(seed, int | np.integer) or seed < 0:
        raise ValueError(f"argument 'seed' must be a non-negative integer, got {seed!r}")
    if workers is not None and scheduler is not None:
        raise ValueError("give either 'workers' (a local cluster) or 'scheduler' (an existing one), not both")
    if workers is not None and (isinstance(workers, bool) or not isinstance(workers, int) or workers < 0):
        raise ValueError(f"argument 'workers' must be a non-negative integer, got {workers!r}")
    if batch is not None and (not isinstance(batch, int) or batch < 1):
        raise ValueError(f"argument 'batch' must be a positive integer, got {batch!r}")
    if filter is not None:
        from ..run import FILTERS

        if filter not in FILTERS:
            raise ValueError(f"argument 'filter' must be one of {', '.join(FILTERS)}, got {filter!r}")
        scenario = scenario.with_overrides(filter={"type": filter})
    nav = resolve_nav(scenario, nav)
    folder = Path(out) if out is not None else Path(f"mc_{scenario.name}")
    check_or_create_manifest(folder, manifest(scenario, int(seed), nav))
    remove_partials(folder)
    done = finished_runs(folder)
    pending = [i for i in range(runs) if i not in done]
    failed: dict[int, str] = {}
    n_workers = 0
    clock = {"ready": time.perf_counter(), "last": time.perf_counter()}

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

    def store(results: list[tuple[int, Any]]) -> None:
        for i, res in results:
            if isinstance(res, str):
                failed[i] = res
            else:
                write_run(folder, i, res)
            bar.update(1)
        clock["last"] = time.perf_counter()

    try:
        if pending and workers == 0:
            n_workers = 1
            for i in pending:
                store(run_batch(scenario, int(seed), [i], nav))
        elif pending:
            n_workers = run_dask(
                scenario, int(seed), nav, pending, workers, scheduler, batch, retries, store, clock
            )
    except KeyboardInterrupt:
        bar.close()
        print(
            f"\ninterrupted: {len(finished_runs(folder))} runs are on disk in {folder}; "
            "rerun the same command to resume",
            file=sys.stderr,
        )
        raise
    finally:
        bar.close()
    t_stats = time.perf_counter()
    summary, _ = campaign_statistics(folder, runs=runs, figures=figures)
    wall = time.perf_counter() - t0
    new = len(pending) - len(failed)
    runs_s = clock["last"] - clock["ready"]
    summary.update(
        runs_requested=int(runs),
        runs_new=new,
        workers=n_workers,
        wall_s=wall,
        startup_s=clock["ready"] - t0,
        runs_s=runs_s,
        statistics_s=time.perf_counter() - t_stats,
        runs_per_s=new / runs_s if new and runs_s > 0 else None,
        failed={str(k): v for k, v in sorted(failed.items())},
    )
    write_json(folder / "summary.json", summary)
    if failed:
        first = min(failed)
        print(
            f"warning: {len(failed)} runs failed (run {first}: {failed[first]}); rerun to retry them",
            file=sys.stderr,
        )
    return summary

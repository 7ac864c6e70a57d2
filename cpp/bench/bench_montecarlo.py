"""Monte Carlo throughput: runs per second of the dispersed Bennu scenario (full duration) with 1 and 2 Dask
workers, the parallel efficiency, and optionally a whole 1000-run campaign as a user runs it.

    TSE3GNC_CORE_DIR=build/<you>/python/tse3gnc PYTHONPATH=python \
        .venv/bin/python cpp/bench/bench_montecarlo.py [--runs 100] [--full 1000] [--scenario bennu]

Throughput is measured on a LocalCluster started (and warmed up: modules imported) before the clock starts,
through montecarlo(scheduler=...), so it counts task overhead, result transfer and the client writing every
run file, but not the cluster start-up, which --full includes. Prints "BENCH <name> <value> <unit>" lines.
"""

from __future__ import annotations

import argparse
import logging
import shutil
import tempfile
import time
from pathlib import Path

from distributed import Client, LocalCluster

import tse3gnc.campaign as mc
from tse3gnc.scenario import Scenario

DISP = {
    "sigma_theta_deg": 5.0, "sigma_r_m": 50.0, "sigma_omega_dps": 1.0, "sigma_v_mps": 0.05,
    "mass_rel": 0.05, "inertia_rel": 0.05, "mu_rel": 0.05, "c20_rel": 0.2, "c22_rel": 0.2,
}  # fmt: skip


def report(name: str, value: float, unit: str) -> None:
    print(f"BENCH {name} {value:.6g} {unit}", flush=True)


def _warm() -> bool:
    import tse3gnc.campaign  # noqa: F401  (imports numpy, the C++ module and the package)

    return True


def throughput(scenario: Scenario, workers: int, runs: int, tmp: Path) -> float:
    cluster = LocalCluster(
        n_workers=workers,
        threads_per_worker=1,
        processes=True,
        dashboard_address=None,
        scheduler_kwargs={"dashboard": False, "dashboard_address": ":0"},
        silence_logs=logging.ERROR,
    )
    try:
        with Client(cluster) as client:
            client.run(_warm)
            out = tmp / f"w{workers}"
            s = mc.montecarlo(scenario, runs, scheduler=cluster.scheduler_address, out=out, progress=False,
                              figures=False)  # fmt: skip
            wall = s["runs_s"]  # first task submitted to last run file written
    finally:
        cluster.close()
    # Busy fraction: the share of the workers' wall time spent inside runs. Unlike the runs/s ratio it does
    # not depend on what else the machine runs, so it isolates the campaign's own overhead.
    busy = sum(mc.load_run(p)["summary"]["worker_s"] for p in mc.finished_runs(out).values())
    report(f"mc_worker_busy_fraction_{workers}_workers", 100.0 * busy / (workers * wall), "%")
    return runs / wall


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--scenario", default="bennu")
    p.add_argument("--runs", type=int, default=100, help="runs per throughput measurement")
    p.add_argument(
        "--full", type=int, default=0, help="also run a whole campaign of this many runs (2 workers)"
    )
    args = p.parse_args()
    scenario = Scenario.load(args.scenario).with_overrides(dispersions=DISP)
    dur = scenario.config["duration_s"]
    tmp = Path(tempfile.mkdtemp(prefix="bench_mc_"))
    try:
        n0 = max(5, args.runs // 10)
        s0 = mc.montecarlo(scenario, n0, workers=0, out=tmp / "serial", progress=False, figures=False)
        serial = s0["runs_per_s"]
        report(f"mc_{args.scenario}_{dur:.0f}s_in_process", serial, "runs/s")
        r1 = throughput(scenario, 1, args.runs, tmp)
        report(f"mc_{args.scenario}_{dur:.0f}s_1_worker", r1, "runs/s")
        r2 = throughput(scenario, 2, args.runs, tmp)
        report(f"mc_{args.scenario}_{dur:.0f}s_2_workers", r2, "runs/s")
        report("mc_parallel_efficiency_2_workers", 100.0 * r2 / (2.0 * r1), "%")
        report("mc_1000_runs_projected_2_workers", 1000.0 / r2, "s")
        if args.full:
            t0 = time.perf_counter()
            s = mc.montecarlo(scenario, args.full, workers=2, out=tmp / "full", progress=False)
            wall = time.perf_counter() - t0
            report(f"mc_{args.scenario}_{args.full}_runs_campaign_wall", wall, "s")
            report(f"mc_{args.scenario}_{args.full}_runs_converged", 100.0 * s["converged_fraction"], "%")
            if s.get("nees_band_fraction") is not None:
                report(f"mc_{args.scenario}_{args.full}_runs_nees_band", 100.0 * s["nees_band_fraction"], "%")
                report(f"mc_{args.scenario}_{args.full}_runs_mean_nees", s["mean_nees"], "1")
    finally:
        shutil.rmtree(tmp, ignore_errors=True)


if __name__ == "__main__":
    main()

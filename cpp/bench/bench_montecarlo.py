"""Monte Carlo campaigns: throughput with 1 and 2 Dask workers and where the time goes, and scaling with the
number of runs (wall time, client and worker peak memory, store size, report time).

    TSE3GNC_CORE_DIR=<dir of _core*.so> PYTHONPATH=python .venv/bin/python cpp/bench/bench_montecarlo.py \
        [--scenario bennu_clear] [--runs 60] [--scaling 100,1000] [--scaling-duration 30] \
        [--summary-from 10000] [--threads] [--campaign 1000 --campaign-modes processes,threads]

scripts/bench_mc.sh runs the issue-14 set: Bennu, 60 runs on 1 worker against 120 on 2 (processes and
threads), and the whole 1000-run `tse3gnc mc bennu --workers 2` command in both modes.

Throughput: a LocalCluster is started (and warmed up: modules imported) before the clock starts, and the
campaign is run through montecarlo(scheduler=...), so runs/s counts task overhead, result transfer, merging
and storing, not the cluster start-up. Each run records its own time split (setup, C++ loop, Python
post-processing and reduction, the client's storage); the busy fraction is the workers' summed run time over
workers x wall, so 1 - busy is the Dask and idle share. Worker CPU seconds come from the worker processes'
getrusage. The load average is printed before each part: on a shared machine it is part of the figure.

Scaling: each size is a fresh process (so its peak RSS is its own) running montecarlo on a 2-worker
LocalCluster of the short scenario; sizes from --summary-from on use the "summary" retention policy.
Prints "BENCH <name> <value> <unit>" lines.
"""

from __future__ import annotations

import argparse
import json
import os
import resource
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

DISP = {
    "sigma_theta_deg": 5.0, "sigma_r_m": 50.0, "sigma_omega_dps": 1.0, "sigma_v_mps": 0.05,
    "mass_rel": 0.05, "inertia_rel": 0.05, "mu_rel": 0.05, "c20_rel": 0.2, "c22_rel": 0.2,
}  # fmt: skip


def report(name: str, value: float, unit: str) -> None:
    print(f"BENCH {name} {value:.6g} {unit}", flush=True)


def load() -> str:
    return " ".join(Path("/proc/loadavg").read_text().split()[:3])


def _warm() -> bool:
    import tse3gnc.campaign  # noqa: F401  (imports numpy, the C++ module and the package)

    return True


def _cpu_s() -> float:
    r = resource.getrusage(resource.RUSAGE_SELF)
    return r.ru_utime + r.ru_stime


def _maxrss_mb() -> float:
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0


def _cluster(workers: int):
    from tse3gnc.campaign.execution import local_cluster  # the workers montecarlo starts

    return local_cluster(workers)


def throughput(scenario, workers: int, runs: int, tmp: Path, processes: bool = True) -> dict:
    """runs/s of a campaign on a warm cluster, and where the workers' time goes (each run's own split)."""
    import numpy as np
    from distributed import Client

    import tse3gnc.campaign as mc

    mode = "processes" if processes else "threads"
    print(f"# {workers} worker(s) ({mode}), {runs} runs, load average {load()}", flush=True)
    out = tmp / f"w{workers}{mode}"
    if not processes:  # threads of this process (montecarlo(processes=False)): its CPU is the campaign's
        cpu0 = _cpu_s()
        s = mc.montecarlo(scenario, runs, workers=workers, processes=False, out=out, progress=False,
                          figures=False)  # fmt: skip
        cpu = _cpu_s() - cpu0
    else:
        cluster = _cluster(workers)
        try:
            with Client(cluster) as client:
                client.run(_warm)
                cpu0 = sum(client.run(_cpu_s).values())
                addr = cluster.scheduler_address
                s = mc.montecarlo(scenario, runs, scheduler=addr, out=out, progress=False, figures=False)
                cpu = sum(client.run(_cpu_s).values()) - cpu0  # the workers' CPU
        finally:
            cluster.close()
    runs_ds, _ = mc.open_campaign(out)
    part = {
        k: float(np.sum(runs_ds[k].values))
        for k in ("setup_s", "loop_s", "post_s", "worker_s", "store_s", "loop_cpu_s", "cpu_s")
    }
    wall = s["runs_s"]
    tag = f"{workers}_worker{'s' if workers > 1 else ''}{'' if processes else '_threads'}"
    report(f"mc_runs_per_s_{tag}", runs / wall, "runs/s")
    report(f"mc_worker_busy_fraction_{tag}", 100.0 * part["worker_s"] / (workers * wall), "%")
    report(f"mc_cpu_per_run_{tag}", cpu / runs, "s")
    report(f"mc_run_cpu_per_run_{tag}", part["cpu_s"] / runs, "s")
    report(f"mc_loop_cpu_per_run_{tag}", part["loop_cpu_s"] / runs, "s")
    report(f"mc_loop_wall_per_run_{tag}", part["loop_s"] / runs, "s")
    for k in ("loop_s", "setup_s", "post_s"):
        report(f"mc_share_{k[:-2]}_{tag}", 100.0 * part[k] / part["worker_s"], "% of worker time")
    report(f"mc_client_store_per_run_{tag}", 1e3 * s["store_s"] / runs, "ms")
    report(f"mc_client_merge_per_run_{tag}", 1e3 * s["merge_s"] / runs, "ms")
    return {"rate": runs / wall, "loop": part["loop_s"] / runs, "loop_cpu": part["loop_cpu_s"] / runs,
            "busy": part["worker_s"] / (workers * wall)}  # fmt: skip


def campaign(scenario: str, runs: int, workers: int, tmp: Path, threads: bool) -> None:
    """The whole `tse3gnc mc` command (a fresh process: imports, cluster, runs, statistics, figures): its wall
    time, its CPU (with its worker processes) and the shares of its parts."""
    import numpy as np

    import tse3gnc.campaign as mc

    mode = "threads" if threads else "processes"
    out = tmp / f"campaign_{mode}"
    print(f"# campaign: tse3gnc mc {scenario} --runs {runs} --workers {workers} ({mode}), load average "
          f"{load()}", flush=True)  # fmt: skip
    cmd = [sys.executable, "-m", "tse3gnc.cli", "mc", scenario, "--runs", str(runs), "--workers",
           str(workers), "--out", str(out), "--quiet"] + (["--threads"] if threads else [])  # fmt: skip
    r0 = resource.getrusage(resource.RUSAGE_CHILDREN)
    t0 = time.perf_counter()
    res = subprocess.run(cmd, capture_output=True, text=True, check=True)
    wall = time.perf_counter() - t0
    r1 = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = (r1.ru_utime - r0.ru_utime) + (r1.ru_stime - r0.ru_stime)
    s = json.loads(res.stdout)
    runs_ds, _ = mc.open_campaign(out)
    part = {k: float(np.sum(runs_ds[k].values)) for k in ("loop_s", "post_s", "setup_s", "worker_s", "cpu_s",
                                                          "loop_cpu_s")}  # fmt: skip
    tag = f"campaign_{runs}_{mode}"
    report(f"mc_{tag}_wall", wall, "s")
    report(f"mc_{tag}_cpu", cpu, "s (user+sys, with the worker processes)")
    report(f"mc_{tag}_converged_fraction", s["converged_fraction"], "")
    fixed = s["startup_s"] + s["statistics_s"] + (wall - s["wall_s"])  # + interpreter start and imports
    for k, v in (("startup", s["startup_s"]), ("runs", s["runs_s"]), ("statistics", s["statistics_s"]),
                 ("interpreter_imports", wall - s["wall_s"]), ("fixed", fixed)):  # fmt: skip
        report(f"mc_{tag}_{k}", v, f"s ({100.0 * v / wall:.1f} % of the wall time)")
    busy = part["worker_s"] / (workers * s["runs_s"])
    report(f"mc_{tag}_share_loop", 100.0 * part["loop_s"] / (workers * s["runs_s"]), "% of workers x runs_s")
    report(f"mc_{tag}_share_python", 100.0 * (part["post_s"] + part["setup_s"]) / (workers * s["runs_s"]),
           "% of workers x runs_s")  # fmt: skip
    report(f"mc_{tag}_share_dask_idle", 100.0 * (1.0 - busy), "% of workers x runs_s")
    report(f"mc_{tag}_client_store_merge", s["store_s"] + s["merge_s"], "s")
    report(f"mc_{tag}_loop_cpu_per_run", part["loop_cpu_s"] / runs, "s")
    report(f"mc_{tag}_run_cpu_per_run", part["cpu_s"] / runs, "s")


def one(n: int, retention: str, duration: float, scenario_name: str, out: Path) -> dict:
    """A campaign of n runs in this (fresh) process: its figures as a dict."""
    from distributed import Client

    import tse3gnc.campaign as mc
    from tse3gnc.scenario import Scenario

    s = Scenario.load(scenario_name).with_overrides(top={"duration_s": duration}, dispersions=DISP)
    cluster = _cluster(2)
    try:
        with Client(cluster) as client:
            client.run(_warm)
            t0 = time.perf_counter()
            summ = mc.montecarlo(s, n, scheduler=cluster.scheduler_address, out=out, progress=False,
                                 retention=retention)  # fmt: skip
            wall = time.perf_counter() - t0
            worker_mb = max(client.run(_maxrss_mb).values())
    finally:
        cluster.close()
    size = sum(p.stat().st_size for p in out.rglob("*") if p.is_file())
    return {
        "wall_s": wall,
        "client_mb": _maxrss_mb(),
        "worker_mb": worker_mb,
        "store_mb": size / 1e6,
        "fixed_s": summ["startup_s"] + summ["statistics_s"],
    }


def scaling(sizes: list[int], summary_from: int, duration: float, scenario: str, tmp: Path) -> None:
    for n in sizes:
        ret = "summary" if n >= summary_from else "decimated"
        print(f"# scaling: {n} runs ({ret}), {scenario} {duration:g} s, load average {load()}", flush=True)
        out = tmp / f"scale_{n}"
        cmd = [sys.executable, __file__, "--one", str(n), ret, str(duration), scenario, str(out)]
        res = subprocess.run(cmd, capture_output=True, text=True, check=True)
        r = json.loads(res.stdout.strip().splitlines()[-1])
        t0 = time.perf_counter()
        subprocess.run(
            [sys.executable, "-m", "tse3gnc.cli", "report", str(out)], capture_output=True, check=True
        )
        r["report_s"] = time.perf_counter() - t0
        for k, unit in (("wall_s", "s"), ("client_mb", "MB"), ("worker_mb", "MB"), ("store_mb", "MB"),
                        ("report_s", "s"), ("fixed_s", "s")):  # fmt: skip
            report(f"mc_scaling_{n}_{ret}_{k[:-3] if k.endswith('_mb') else k[:-2]}", r[k], unit)
        report(f"mc_scaling_{n}_{ret}_store_per_run", 1e3 * r["store_mb"] / n, "kB")
        shutil.rmtree(out, ignore_errors=True)


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--scenario", default="bennu_clear")
    p.add_argument("--runs", type=int, default=60, help="runs per worker for the throughput measurement")
    p.add_argument("--scaling", default="100,1000", help="campaign sizes for the scaling table ('' for none)")
    p.add_argument("--scaling-duration", type=float, default=30.0, help="scenario duration for scaling [s]")
    p.add_argument("--summary-from", type=int, default=10000, help="sizes from this on keep summaries only")
    p.add_argument("--threads", action="store_true", help="also measure threads of one process (no Dask)")
    p.add_argument("--campaign", type=int, default=0, help="also time a whole `tse3gnc mc` of this many runs")
    p.add_argument("--campaign-modes", default="processes", help="processes,threads: the campaigns to time")
    p.add_argument("--one", nargs=5, help=argparse.SUPPRESS)
    args = p.parse_args()
    if args.one:
        n, ret, dur, name, out = args.one
        print(json.dumps(one(int(n), ret, float(dur), name, Path(out))))
        return
    from tse3gnc.scenario import Scenario

    print(f"# {os.cpu_count()} cores; {_cpu_model()}; load average {load()}", flush=True)
    tmp = Path(tempfile.mkdtemp(prefix="bench_mc_"))
    try:
        if args.runs:
            scenario = Scenario.load(args.scenario)
            if args.scenario == "bennu_clear":  # the earlier benchmarks' dispersions
                scenario = scenario.with_overrides(dispersions=DISP)
            for processes in (True, False) if args.threads else (True,):
                t = "" if processes else "_threads"
                r1 = throughput(scenario, 1, args.runs, tmp, processes)
                r2 = throughput(scenario, 2, 2 * args.runs, tmp, processes)
                report(f"mc_parallel_efficiency_2_workers{t}", 100.0 * r2["rate"] / (2.0 * r1["rate"]), "%")
                # hardware share: the C++ loop is slower with two running at once (shared core or caches)
                report(f"mc_loop_slowdown_2_vs_1_workers{t}", r2["loop"] / r1["loop"], "x (wall)")
                report(f"mc_loop_cpu_slowdown_2_vs_1_workers{t}", r2["loop_cpu"] / r1["loop_cpu"], "x (CPU)")
                report(f"mc_1000_runs_projected_2_workers{t}", 1000.0 / r2["rate"], "s")
        for mode in args.campaign_modes.split(","):
            if args.campaign and mode:
                campaign(args.scenario, args.campaign, 2, tmp, threads=mode == "threads")
        sizes = [int(x) for x in args.scaling.split(",") if x.strip()]
        if sizes:
            scaling(sizes, args.summary_from, args.scaling_duration, args.scenario, tmp)
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    print(f"# load average at the end {load()}", flush=True)


def _cpu_model() -> str:
    for line in Path("/proc/cpuinfo").read_text().splitlines():
        if line.startswith("model name"):
            return line.split(":", 1)[1].strip()
    return "?"


if __name__ == "__main__":
    main()

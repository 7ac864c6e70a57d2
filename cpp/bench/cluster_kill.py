"""The surviving worker of a killed pair: is it slower than a lone worker, and why?

Starts `dask scheduler` and `dask worker` processes on the loopback interface (as test_campaign_cluster.py
does), runs a campaign on them with --scheduler, and in the "kill" case SIGKILLs one worker (and its nanny)
after a third of the runs. It prints, for the runs committed after the kill (and for a lone worker from the
start, same scenario, same machine), runs/s, the mean wall and CPU seconds of the C++ loop per run, and the
CPU share the loop got (CPU / wall): if the survivor's loop gets the same share of a core as a lone
worker's, any gap in runs/s is not Dask's.

    TSE3GNC_CORE_DIR=... PYTHONPATH=python .venv/bin/python cpp/bench/cluster_kill.py [--runs 120]
        [--nthreads 1] [--duration 60]
"""

from __future__ import annotations

import argparse
import json
import os
import signal
import subprocess
import sys
import tempfile
import threading
import time
from pathlib import Path

import tse3gnc.campaign as mc
from tse3gnc.campaign.storage import Store, store_url
from tse3gnc.scenario import Scenario

DISP = {"sigma_r_m": 50.0, "sigma_v_mps": 0.05, "mass_rel": 0.05, "c20_rel": 0.2}


def _start(args: list[str], log: Path) -> subprocess.Popen:
    return subprocess.Popen(args, stdout=log.open("w"), stderr=subprocess.STDOUT, start_new_session=True)


def _kill(p: subprocess.Popen) -> None:
    try:
        os.killpg(p.pid, signal.SIGKILL)
    except ProcessLookupError:
        pass
    p.wait()


def case(tmp: Path, n_workers: int, kill: bool, runs: int, nthreads: int, duration: float) -> dict:
    dask = str(Path(sys.executable).with_name("dask"))
    sf = tmp / f"sched-{n_workers}-{kill}.json"
    sched = _start([dask, "scheduler", "--host", "127.0.0.1", "--port", "0", "--no-dashboard",
                    "--scheduler-file", str(sf)], tmp / "s.log")  # fmt: skip
    workers = []
    try:
        while not sf.exists():
            time.sleep(0.1)
        addr = json.loads(sf.read_text())["address"]
        for k in range(n_workers):
            workers.append(_start([dask, "worker", addr, "--nthreads", str(nthreads), "--host", "127.0.0.1",
                                   "--no-dashboard"], tmp / f"w{k}.log"))  # fmt: skip
        from distributed import Client

        with Client(addr) as c:
            c.wait_for_workers(n_workers, timeout=120)
        s = Scenario.load("bennu_clear").with_overrides(top={"duration_s": duration}, dispersions=DISP)
        out = tmp / f"camp-{n_workers}-{kill}"
        th = threading.Thread(target=lambda: mc.montecarlo(s, runs, scheduler=addr, out=out, progress=False,
                                                           figures=False, batch=2, commit_s=0))  # fmt: skip
        t_start = time.perf_counter()
        th.start()
        t_kill, n_kill = None, 0
        while th.is_alive():
            time.sleep(0.05)
            if kill and t_kill is None:
                try:
                    n = Store(store_url(out)).committed
                except Exception:  # noqa: BLE001 - the store is not there yet
                    n = 0
                if n >= runs // 3:
                    _kill(workers[0])
                    t_kill, n_kill = time.perf_counter(), n
        t_end = time.perf_counter()
    finally:
        for p in workers:
            _kill(p)
        _kill(sched)
    st = Store(store_url(out))  # the arrays in commit order (open_campaign sorts by run index)
    tail = slice(n_kill + 4, st.committed) if kill else slice(4, st.committed)  # skip the start, the kill
    loop, cpu = st.group["loop_s"][tail], st.group["loop_cpu_s"][tail]
    rate = (runs - n_kill) / (t_end - t_kill) if kill else runs / (t_end - t_start)
    return {"runs_per_s": rate, "loop_s": float(loop.mean()), "loop_cpu_s": float(cpu.mean()),
            "cpu_share": float(cpu.sum() / loop.sum()), "load": os.getloadavg()}  # fmt: skip


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--runs", type=int, default=120)
    p.add_argument("--nthreads", type=int, default=1)
    p.add_argument("--duration", type=float, default=60.0)
    a = p.parse_args()
    tmp = Path(tempfile.mkdtemp(prefix="cluster_kill_"))
    lone = case(tmp, 1, False, a.runs, a.nthreads, a.duration)
    killed = case(tmp, 2, True, a.runs, a.nthreads, a.duration)
    print(json.dumps({"lone": lone, "survivor": killed, "nthreads": a.nthreads}, indent=1))


if __name__ == "__main__":
    main()

"""A real Dask cluster on the loopback interface: `dask scheduler` and two `dask worker` processes started
the way a user would start them, one worker SIGKILLed halfway through a campaign."""

from __future__ import annotations

import json
import os
import shutil
import signal
import subprocess
import sys
import threading
import time
from pathlib import Path

import numpy as np
import pytest

import tse3gnc.campaign as mc
from tse3gnc.campaign.storage import Store, store_url
from tse3gnc.scenario import Scenario

DISP = {"sigma_r_m": 50.0, "sigma_v_mps": 0.05, "mass_rel": 0.05, "c20_rel": 0.2}
RUNS, SEED = 32, 21
TIMINGS = ("setup_s", "loop_s", "post_s", "worker_s", "store_s", "loop_cpu_s", "cpu_s")


def _dask_cli() -> list[str] | None:
    exe = Path(sys.executable).with_name("dask")
    if exe.exists():
        return [str(exe)]
    return [shutil.which("dask")] if shutil.which("dask") else None


def _env() -> dict[str, str]:
    env = dict(os.environ)
    here = str(Path(mc.__file__).parents[2])  # the python/ folder this test imports tse3gnc from
    env["PYTHONPATH"] = os.pathsep.join(p for p in (here, env.get("PYTHONPATH")) if p)
    return env


def _start(args: list[str], log: Path) -> subprocess.Popen:
    # its own session, so that a SIGKILL of its group takes the worker and its nanny together
    return subprocess.Popen(
        args, stdout=log.open("w"), stderr=subprocess.STDOUT, env=_env(), start_new_session=True
    )


def _kill(p: subprocess.Popen) -> None:
    try:
        os.killpg(p.pid, signal.SIGKILL)
    except ProcessLookupError:
        pass
    p.wait()


def _committed(folder: Path) -> int:
    try:
        return Store(store_url(folder)).committed
    except (mc.CampaignError, FileNotFoundError, KeyError):
        return 0


@pytest.mark.skipif(_dask_cli() is None, reason="the dask command line is not installed")
def test_campaign_survives_a_worker_killed_on_a_loopback_cluster(tmp_path):
    dask = _dask_cli()
    sched_file = tmp_path / "scheduler.json"
    scheduler = _start(
        [*dask, "scheduler", "--host", "127.0.0.1", "--port", "0", "--no-dashboard",
         "--scheduler-file", str(sched_file)],
        tmp_path / "scheduler.log",
    )  # fmt: skip
    workers: list[subprocess.Popen] = []
    try:
        deadline = time.monotonic() + 60
        while not sched_file.exists() and time.monotonic() < deadline:
            time.sleep(0.1)
        address = json.loads(sched_file.read_text())["address"]
        for k in range(2):
            workers.append(
                _start(
                    [*dask, "worker", address, "--nthreads", "1", "--nworkers", "1", "--host", "127.0.0.1",
                     "--no-dashboard", "--name", f"w{k}"],
                    tmp_path / f"worker{k}.log",
                )
            )  # fmt: skip
        from distributed import Client

        with Client(address) as client:
            client.wait_for_workers(2, timeout=60)
        s = Scenario.load("bennu").with_overrides(top={"duration_s": 30.0}, dispersions=DISP)
        out = tmp_path / "camp"
        res: dict = {}

        def campaign() -> None:
            res.update(mc.montecarlo(s, RUNS, scheduler=address, out=out, seed=SEED, progress=False,
                                     figures=False, batch=2, commit_s=0, retries=3))  # fmt: skip

        th = threading.Thread(target=campaign)
        th.start()
        deadline = time.monotonic() + 300
        while _committed(out) < RUNS // 4 and time.monotonic() < deadline and th.is_alive():
            time.sleep(0.01)
        killed_at = _committed(out)
        _kill(workers[0])  # worker and nanny, without warning
        th.join(timeout=600)
        assert not th.is_alive(), "the campaign did not finish on the surviving worker"
    finally:
        for p in workers:
            _kill(p)
        _kill(scheduler)
    assert 0 < killed_at < RUNS, "the worker was not killed halfway"
    assert res["runs"] == RUNS and res["failed"] == {} and res["runs_new"] == RUNS
    runs, stats = mc.open_campaign(out)
    assert runs["run"].values.tolist() == list(range(RUNS))  # nothing lost, nothing twice
    ref = tmp_path / "ref"
    mc.montecarlo(s, RUNS, workers=0, out=ref, seed=SEED, progress=False, figures=False)
    r_ref, s_ref = mc.open_campaign(ref)
    for k in s_ref.data_vars:
        np.testing.assert_array_equal(stats[k].values, s_ref[k].values, err_msg=k)
    for k in r_ref.data_vars:
        if k not in TIMINGS:
            np.testing.assert_array_equal(runs[k].values, r_ref[k].values, err_msg=k)

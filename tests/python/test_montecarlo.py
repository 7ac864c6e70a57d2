"""Monte Carlo campaigns: seeding, dispersions, storage and resume, Dask execution, consistency statistics."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import textwrap
import time
from pathlib import Path

import numpy as np
import pytest

import tse3gnc.campaign as mc
from tse3gnc import dispersions
from tse3gnc.filter import chi2_interval, chi2_quantile
from tse3gnc.scenario import Scenario

# --------------------------------------------------------------------------------------------------
# Chi-square quantiles and the consistency band (no closed loop needed)


@pytest.mark.parametrize("dof", [1, 2, 3, 12, 24, 120, 1200, 12000, 120000])
def test_chi2_quantile_matches_scipy(dof):
    # The campaign's bands come from the bound C++ functions (cpp/include/tse3gnc/filter/consistency.hpp).
    stats = pytest.importorskip("scipy.stats")
    for p in (1e-6, 0.001, 0.025, 0.3, 0.5, 0.7, 0.975, 0.999, 1 - 1e-6):
        want = stats.chi2.ppf(p, dof)
        got = float(chi2_quantile(p, dof))
        assert got == pytest.approx(want, rel=1e-10), (p, dof)


def test_chi2_mean_band_is_the_chi2_of_the_sum():
    stats = pytest.importorskip("scipy.stats")
    for n in (1, 7, 100, 1000):
        lo, hi = chi2_interval(12, n)
        want = stats.chi2.ppf([0.025, 0.975], 12 * n) / n
        assert (lo, hi) == pytest.approx(tuple(want), rel=1e-10)
    with pytest.raises(ValueError, match="'level'"):
        chi2_interval(12, 3, 1.0)


def _gaussian_nees(rng, runs, steps, scale=1.0, dim=12):
    """NEES of Gaussian errors drawn from scale * P, evaluated with P (a random SPD covariance)."""
    A = rng.standard_normal((dim, dim))
    P = A @ A.T + dim * np.eye(dim)
    L = np.linalg.cholesky(P)
    e = np.sqrt(scale) * rng.standard_normal((runs, steps, dim)) @ L.T
    Pinv = np.linalg.inv(P)
    return np.einsum("rki,ij,rkj->rk", e, Pinv, e)


def test_nees_band_on_consistent_gaussian_errors():
    # Errors truly distributed as N(0, P): the across-run mean NEES lies in its 95 % band 95 % of the time.
    rng = np.random.default_rng(1)
    steps = 2000
    nees = _gaussian_nees(rng, runs=40, steps=steps)
    c = mc.consistency(nees, dof=12)
    sd = np.sqrt(0.95 * 0.05 / steps)
    assert abs(c["fraction"] - 0.95) < 4 * sd, c["fraction"]
    assert np.all(c["count"] == 40)
    # The same with missing samples (as NIS without an update): bands follow the per-sample count.
    nis = nees.copy()
    nis[rng.random(nis.shape) < 0.3] = np.nan
    c2 = mc.consistency(nis, dof=12)
    assert len(np.unique(c2["count"])) > 3
    assert abs(c2["fraction"] - 0.95) < 4 * sd, c2["fraction"]


def test_nees_band_detects_an_optimistic_filter():
    # Errors 30 % larger in variance than the covariance claims: the mean falls outside most of the time.
    rng = np.random.default_rng(2)
    c = mc.consistency(_gaussian_nees(rng, runs=40, steps=500, scale=1.3), dof=12)
    assert c["fraction"] < 0.1
    # and a pessimistic one (covariance too large) falls below the band
    c = mc.consistency(_gaussian_nees(rng, runs=40, steps=500, scale=0.7), dof=12)
    assert c["fraction"] < 0.1
    assert np.mean(c["mean"] < c["lo"]) > 0.9


def test_consistency_from_sums_equals_the_direct_one():
    # The mergeable form (per-sample sums and counts) gives the same band test as the (runs, K) array.
    rng = np.random.default_rng(4)
    x = _gaussian_nees(rng, runs=30, steps=200)
    x[rng.random(x.shape) < 0.2] = np.nan
    a = mc.consistency(x, dof=12)
    fin = np.isfinite(x)
    b = mc.statistics.consistency_from_sums(np.where(fin, x, 0).sum(0), fin.sum(0), dof=12)
    for k in ("mean", "lo", "hi", "inside", "count"):
        np.testing.assert_array_equal(a[k], b[k])
    assert a["fraction"] == b["fraction"]


# --------------------------------------------------------------------------------------------------
# Seeds and dispersions


def test_run_seeds_come_from_spawned_children():
    children = np.random.SeedSequence(42).spawn(5)
    for i, child in enumerate(children):
        sim_seed, rng = mc.run_seed(42, i)
        words = child.generate_state(2, dtype=np.uint64)
        assert sim_seed == int(words[0]) & (2**63 - 1)
        assert rng.random() == np.random.default_rng(int(words[1])).random()
    seeds = {mc.run_seed(42, i)[0] for i in range(200)}
    assert len(seeds) == 200


def test_dispersion_draws_have_the_declared_spread():
    table = {
        "sigma_theta_rad": 0.1, "sigma_r_m": 50.0, "sigma_omega_rps": 0.01, "sigma_v_mps": 0.02,
        "mass_rel": 0.05, "inertia_rel": 0.1, "mu_rel": 0.02, "c20_rel": 0.2, "c22_rel": 0.0,
    }  # fmt: skip
    rng = np.random.default_rng(3)
    draws = [dispersions.draw(table, rng) for _ in range(4000)]
    for key, s in (("dtheta", 0.1), ("dr", 50.0), ("domega", 0.01), ("dv", 0.02)):
        x = np.array([d[key] for d in draws])
        assert np.std(x, axis=0) == pytest.approx([s] * 3, rel=0.06)
        assert np.all(np.abs(np.mean(x, axis=0)) < 4 * s / np.sqrt(len(draws)))
    for key, rel in (("mass", 0.05), ("mu", 0.02), ("c20", 0.2)):
        f = np.array([d[key] for d in draws])
        assert f.min() >= 1 - rel and f.max() <= 1 + rel
        assert np.std(f) == pytest.approx(rel / np.sqrt(3), rel=0.06)  # uniform on [-rel, rel]
    assert all(d["c22"] == 1.0 for d in draws)
    # Turning a dispersion on does not change the draws of the others (same stream layout).
    a = dispersions.draw({"sigma_r_m": 1.0}, np.random.default_rng(9))
    b = dispersions.draw({"sigma_r_m": 1.0, "mass_rel": 0.1}, np.random.default_rng(9))
    assert np.array_equal(a["dr"], b["dr"]) and a["mass"] == 1.0 and b["mass"] != 1.0


def _nominal_config():
    from tse3gnc import _core

    cfg = _core.sim.ClosedLoopConfig()
    x0 = _core.dynamics.State()
    x0.R, x0.r, x0.omega, x0.v = np.eye(3), np.array([1000.0, 0, 0]), np.zeros(3), np.zeros(3)
    cfg.x0 = x0
    cfg.set_body(60.0, np.diag([4.97, 6.16, 8.37]))
    cfg.field = cfg.truth_field = _core.dynamics.Degree2(5.2, -0.03, 0.005, 282.5)
    return cfg


def test_dispersions_apply_to_the_truth_only():
    from tse3gnc import _core

    cfg = _nominal_config()
    table = {"sigma_theta_rad": 0.2, "sigma_r_m": 10.0, "mass_rel": 0.05, "inertia_rel": 0.3, "c20_rel": 0.2}
    rng = np.random.default_rng(5)
    for _ in range(50):
        d = dispersions.draw(table, rng)
        out = dispersions.apply(cfg, d, rng)
        R = np.asarray(out.x0.R)
        assert np.allclose(R.T @ R, np.eye(3), atol=1e-14) and np.linalg.det(R) > 0
        # R0 exp(dtheta^): the relative rotation's angle is |dtheta|
        ang = np.arccos(np.clip((np.trace(np.asarray(cfg.x0.R).T @ R) - 1) / 2, -1, 1))
        assert ang == pytest.approx(np.linalg.norm(d["dtheta"]), rel=1e-9)
        assert np.allclose(np.asarray(out.x0.r) - np.asarray(cfg.x0.r), d["dr"])
        # the truth differs in mass, inertia and c20 only; the nominal models stay
        tb, tf = out.truth_body, out.truth_field
        assert tb.mass == pytest.approx(60.0 * d["mass"])
        ev = np.sort(np.linalg.eigvalsh(tb.inertia))
        assert ev[0] + ev[1] >= ev[2] and np.allclose(tb.inertia, np.asarray(tb.inertia).T)
        assert not np.allclose(tb.inertia, out.body.inertia)
        assert tf.c20 == pytest.approx(-0.03 * d["c20"]) and tf.c22 == 0.005 and tf.mu == 5.2
        assert out.body.mass == 60.0 and out.field.c20 == -0.03
        assert cfg.truth_body.mass == 60.0 and cfg.truth_field.c20 == -0.03  # the nominal config is untouched
        assert np.array_equal(cfg.x0.r, [1000.0, 0, 0])
    with pytest.raises(ValueError, match="c22_rel"):
        g = _nominal_config()
        g.field = g.truth_field = _core.dynamics.PointMass(5.2)
        dispersions.apply(g, dispersions.draw({"c22_rel": 0.1}, rng))


def test_c20_dispersion_of_a_zero_c20_leaves_it_zero():
    # regression: a relative C20 dispersion of a body whose nominal C20 is 0 divided 0 by 0
    from tse3gnc import _core

    cfg = _nominal_config()
    cfg.field = cfg.truth_field = _core.dynamics.Degree2(5.2, 0.0, 0.005, 282.5)
    d = dispersions.draw({"c20_rel": 0.2, "c22_rel": 0.2}, np.random.default_rng(3))
    out = dispersions.apply(cfg, d)
    assert out.truth_field.c20 == 0.0 and out.truth_field.c22 == pytest.approx(0.005 * d["c22"])


# --------------------------------------------------------------------------------------------------
# Campaigns on the closed loop


def _has_sim() -> bool:
    from tse3gnc import _core

    return hasattr(getattr(_core, "sim", None), "ClosedLoop")


needs_sim = pytest.mark.skipif(
    not _has_sim(), reason="the C++ closed loop (_core.sim.ClosedLoop) is not built"
)

DISP = {
    "sigma_theta_deg": 5.0, "sigma_r_m": 50.0, "sigma_omega_dps": 1.0, "sigma_v_mps": 0.05,
    "mass_rel": 0.05, "inertia_rel": 0.05, "mu_rel": 0.05, "c20_rel": 0.2, "c22_rel": 0.2,
}  # fmt: skip
#: Per-run variables that measure time, not results.
TIMINGS = ("setup_s", "loop_s", "post_s", "worker_s", "store_s", "loop_cpu_s", "cpu_s")


def _small(duration: float = 20.0) -> Scenario:
    return Scenario.load("bennu").with_overrides(top={"duration_s": duration}, dispersions=DISP)


def _runs(folder: Path):
    return mc.open_campaign(folder)[0].load()


def _committed(folder: Path) -> int:
    from tse3gnc.campaign.storage import Store, store_url

    try:
        return Store(store_url(folder)).committed
    except (mc.CampaignError, FileNotFoundError, KeyError):
        return 0


def _assert_same_runs(a, b) -> None:
    """Two per-run Datasets hold the same runs with identical results (timings aside)."""
    np.testing.assert_array_equal(a["run"].values, b["run"].values)
    assert set(a.data_vars) == set(b.data_vars)
    for k in a.data_vars:
        if k not in TIMINGS:
            np.testing.assert_array_equal(a[k].values, b[k].values, err_msg=k)


def _assert_same_stats(folder_a: Path, folder_b: Path) -> None:
    """The merged statistics of two campaigns are identical (every variable of the time Dataset; the
    double-double parts themselves may differ in their low words, not in what they round to)."""
    sa, sb = mc.open_campaign(folder_a)[1], mc.open_campaign(folder_b)[1]
    assert set(sa.data_vars) == set(sb.data_vars)
    for k in sa.data_vars:
        np.testing.assert_array_equal(sa[k].values, sb[k].values, err_msg=k)


@needs_sim
def test_runs_identical_with_one_and_two_workers(tmp_path):
    s = _small()
    mc.montecarlo(s, runs=6, workers=0, out=tmp_path / "w0", seed=7, progress=False, figures=False)
    mc.montecarlo(s, runs=6, workers=1, out=tmp_path / "w1", seed=7, progress=False, figures=False)
    two = mc.montecarlo(s, runs=6, workers=2, out=tmp_path / "w2", seed=7, progress=False, batch=1)
    r0, r1, r2 = (_runs(tmp_path / w) for w in ("w0", "w1", "w2"))
    assert r0.sizes["run"] == 6
    _assert_same_runs(r0, r1)
    _assert_same_runs(r0, r2)
    _assert_same_stats(tmp_path / "w0", tmp_path / "w2")
    # the dispersions really differ between runs, and the runs with them
    assert len(set(r0["mass_scale"].values.tolist())) == 6
    assert len(set(r0["pos_err"].values[:, 0].tolist())) == 6
    # a small campaign on a LocalCluster: its summary and figures
    assert two["workers"] == 2 and two["runs"] == 6 and two["runs_new"] == 6 and two["failed"] == {}
    for key in ("scenario", "seed", "runs", "converged_fraction", "t_pos_5pct_s", "mean_nees", "mean_nis",
                "wall_s", "nees_band_fraction", "nis_band_fraction"):  # fmt: skip
        assert key in two
    assert two["scenario"] == "bennu" and two["seed"] == 7
    on_disk = json.loads((tmp_path / "w2" / "summary.json").read_text())
    assert on_disk["runs"] == 6 and on_disk["converged_fraction"] == two["converged_fraction"]
    for png in ("nees.png", "envelopes.png", "convergence.png"):
        assert (tmp_path / "w2" / png).stat().st_size > 1000
    # the same campaign with nothing left to do resumes instantly and changes nothing
    again = mc.montecarlo(s, runs=6, workers=2, out=tmp_path / "w2", seed=7, progress=False, figures=False)
    assert again["runs_new"] == 0 and again["converged_fraction"] == two["converged_fraction"]
    _assert_same_runs(r0, _runs(tmp_path / "w2"))
    # extending a campaign keeps the first runs and adds runs that equal a fresh campaign's
    mc.montecarlo(s, runs=8, workers=0, out=tmp_path / "w0", seed=7, progress=False, figures=False)
    mc.montecarlo(s, runs=8, workers=0, out=tmp_path / "f8", seed=7, progress=False, figures=False)
    r8 = _runs(tmp_path / "w0")
    assert r8["run"].values.tolist() == list(range(8))
    _assert_same_runs(r8.isel(run=slice(0, 6)), r0)
    _assert_same_runs(r8, _runs(tmp_path / "f8"))
    _assert_same_stats(tmp_path / "w0", tmp_path / "f8")  # extended in two steps = all at once


@needs_sim
def test_threads_give_the_runs_and_statistics_of_one_process(tmp_path):
    # processes=False (tse3gnc mc --threads): the batches on threads of this process, the C++ loops in
    # parallel without the GIL; the same runs and statistics as in process
    s = _small(5.0)
    kw = {"seed": 5, "progress": False, "figures": False}
    mc.montecarlo(s, runs=4, workers=0, out=tmp_path / "w0", **kw)
    two = mc.montecarlo(s, runs=4, workers=2, processes=False, out=tmp_path / "t2", batch=1, **kw)
    assert two["workers"] == 2 and two["runs_new"] == 4 and two["failed"] == {}
    _assert_same_runs(_runs(tmp_path / "w0"), _runs(tmp_path / "t2"))
    _assert_same_stats(tmp_path / "w0", tmp_path / "t2")


@needs_sim
def test_manifest_mismatch_is_a_clear_error(tmp_path):
    s = _small(5.0)
    mc.montecarlo(s, runs=1, workers=0, out=tmp_path, seed=1, progress=False, figures=False)
    with pytest.raises(mc.CampaignError, match=r"master seed: 1 there, 2 here"):
        mc.montecarlo(s, runs=1, workers=0, out=tmp_path, seed=2, progress=False)
    with pytest.raises(mc.CampaignError, match=r"nav: 'estimate' there, 'truth' here"):
        mc.montecarlo(s, runs=1, workers=0, out=tmp_path, seed=1, nav="truth", progress=False)
    other = s.with_overrides(dispersions={"mass_rel": 0.1})
    with pytest.raises(mc.CampaignError, match=r"scenario configuration"):
        mc.montecarlo(other, runs=1, workers=0, out=tmp_path, seed=1, progress=False)
    with pytest.raises(mc.CampaignError, match=r"retention policy: 'decimated' there, 'full' here"):
        mc.montecarlo(s, runs=1, workers=0, out=tmp_path, seed=1, progress=False, retention="full")
    pan = Scenario.load("pan").with_overrides(top={"duration_s": 5.0})
    with pytest.raises(mc.CampaignError, match=r"scenario: 'bennu' there, 'pan' here"):
        mc.montecarlo(pan, runs=1, workers=0, out=tmp_path, seed=1, progress=False)
    assert _committed(tmp_path) == 1  # nothing was mixed in
    with pytest.raises(ValueError, match="'runs'"):
        mc.montecarlo(s, runs=0, workers=0, out=tmp_path / "x")
    with pytest.raises(ValueError, match="not both"):
        mc.montecarlo(s, runs=1, workers=1, scheduler="tcp://127.0.0.1:1", out=tmp_path / "x")
    with pytest.raises(ValueError, match="'retention'"):
        mc.montecarlo(s, runs=1, workers=0, out=tmp_path / "x", retention="some")


@needs_sim
def test_campaign_runs_the_chosen_filter(tmp_path):
    # The campaign's loop is the scenario's [filter] type (or the filter argument), recorded in the
    # manifest; a store made with one filter refuses runs of another (the type is part of the hash).
    s = _small(5.0)
    base = mc.montecarlo(s, runs=2, workers=0, out=tmp_path / "u", seed=4, progress=False, figures=False)
    inv = mc.montecarlo(
        s, runs=2, workers=0, out=tmp_path / "i", seed=4, progress=False, figures=False, filter="iekf"
    )
    assert base["filter"] == "ukf" and inv["filter"] == "iekf"
    ru, ri = _runs(tmp_path / "u"), _runs(tmp_path / "i")
    assert ri.attrs["manifest"]["filter"] == "iekf"
    # same seeds, same truth start: the measurements agree, the filters' NEES records do not
    np.testing.assert_array_equal(ru["pos_err"].values[0, :1], ri["pos_err"].values[0, :1])
    assert not np.array_equal(ru["nees"].values, ri["nees"].values)
    with pytest.raises(mc.CampaignError, match=r"scenario configuration"):
        mc.montecarlo(s, runs=2, workers=0, out=tmp_path / "u", seed=4, progress=False, filter="ekf")
    with pytest.raises(ValueError, match="'filter'"):
        mc.montecarlo(s, runs=1, workers=0, out=tmp_path / "x", filter="pf")


_CHILD = textwrap.dedent(
    """
    import sys
    import tse3gnc.campaign as mc
    from tse3gnc.scenario import Scenario
    disp = {disp!r}
    s = Scenario.load("bennu").with_overrides(top={{"duration_s": {duration}}}, dispersions=disp)
    if __name__ == "__main__":
        mc.montecarlo(s, runs={runs}, workers=2, out=sys.argv[1], seed=3, progress=False, batch=1, commit_s=0,
                      figures=False)
    """
)


@needs_sim
def test_resume_after_the_client_is_killed(tmp_path):
    runs, duration = 40, 20.0
    script = tmp_path / "campaign.py"
    script.write_text(_CHILD.format(disp=DISP, duration=duration, runs=runs))
    folder = tmp_path / "camp"
    env = dict(os.environ)
    env["PYTHONPATH"] = os.pathsep.join(
        p for p in (str(Path(mc.__file__).parents[2]), env.get("PYTHONPATH")) if p
    )
    proc = subprocess.Popen([sys.executable, str(script), str(folder)], env=env, start_new_session=True)
    try:
        deadline = time.monotonic() + 120
        while time.monotonic() < deadline and _committed(folder) < 5 and proc.poll() is None:
            time.sleep(0.005)
        os.kill(proc.pid, signal.SIGKILL)  # the client dies mid-campaign, without any clean-up
        proc.wait()
    finally:
        # its LocalCluster's worker processes live in the session we gave it: end them too
        try:
            os.killpg(proc.pid, signal.SIGKILL)
        except ProcessLookupError:
            pass
    killed_with = _committed(folder)
    assert 5 <= killed_with < runs, "the campaign was not interrupted midway"
    s = _small(duration)
    summary = mc.montecarlo(s, runs=runs, workers=2, out=folder, seed=3, progress=False, figures=False)
    assert summary["runs"] == runs and summary["runs_new"] == runs - killed_with
    got = _runs(folder)
    assert got["run"].values.tolist() == list(range(runs))  # each run exactly once
    ref = tmp_path / "ref"
    mc.montecarlo(s, runs=runs, workers=0, out=ref, seed=3, progress=False, figures=False)
    _assert_same_runs(_runs(ref), got)
    _assert_same_stats(ref, folder)


@needs_sim
def test_a_killed_worker_has_its_runs_retried(tmp_path):
    import logging
    import threading

    from distributed import Client, LocalCluster

    s = _small(20.0)
    runs = 40
    cluster = LocalCluster(
        n_workers=2,
        threads_per_worker=1,
        processes=True,
        dashboard_address=None,
        scheduler_kwargs={"dashboard": False, "dashboard_address": ":0"},
        silence_logs=logging.ERROR,
    )
    try:
        with Client(cluster) as client:
            victim = next(iter(client.run(os.getpid).values()))
            out = tmp_path / "camp"
            res: dict = {}

            def campaign():
                res.update(mc.montecarlo(s, runs, scheduler=cluster.scheduler_address, out=out, seed=4,
                                         progress=False, figures=False, batch=3, commit_s=0))  # fmt: skip

            th = threading.Thread(target=campaign)
            th.start()
            deadline = time.monotonic() + 120
            while _committed(out) < 4 and time.monotonic() < deadline:
                time.sleep(0.005)
            n_before = _committed(out)
            os.kill(victim, signal.SIGKILL)  # a worker process of the cluster this test started
            th.join(timeout=240)
            assert not th.is_alive()
            assert victim not in client.run(os.getpid).values()  # the nanny replaced it
    finally:
        cluster.close()
    assert n_before < runs, "the worker was not killed mid-campaign"
    assert res["runs"] == runs and res["failed"] == {}
    ref = tmp_path / "ref"
    mc.montecarlo(s, runs, workers=0, out=ref, seed=4, progress=False, figures=False)
    _assert_same_runs(_runs(ref), _runs(out))
    _assert_same_stats(ref, out)


@needs_sim
def test_c20_dispersion_of_a_zero_nominal_c20_is_finite():
    # Regression (issue 13 item 4): a relative C20 dispersion of a body whose nominal C20 is 0 made the
    # truth's scale 0/0 = NaN. The dispersed value of a zero coefficient is zero: the run stays finite and
    # equals the undispersed one.
    s = Scenario.load("bennu").with_overrides(top={"duration_s": 5.0}, gravity={"c20": 0.0})
    d = s.with_overrides(dispersions={"c20_rel": 0.2})
    _, a = mc.simulate(s, seed=1, index=0)
    _, b = mc.simulate(d, seed=1, index=0)
    assert np.all(np.isfinite(b["pos_err"])) and np.all(np.isfinite(b["nees"]))
    np.testing.assert_array_equal(a["pos_err"], b["pos_err"])

"""Streaming statistics of a campaign against a direct computation over all its runs; report from a store."""

from __future__ import annotations

import json
import warnings

import numpy as np
import pytest

import tse3gnc.campaign as mc
from tse3gnc.campaign.moments import Moments
from tse3gnc.campaign.simulate import SERIES
from tse3gnc.filter import chi2_interval
from tse3gnc.scenario import Scenario

DISP = {
    "sigma_theta_deg": 5.0, "sigma_r_m": 50.0, "sigma_omega_dps": 1.0, "sigma_v_mps": 0.05,
    "mass_rel": 0.05, "inertia_rel": 0.05, "mu_rel": 0.05, "c20_rel": 0.2, "c22_rel": 0.2,
    "spacecraft.mass_kg": {"normal": 1.0},
}  # fmt: skip
RUNS, SEED = 200, 11


def _scenario() -> Scenario:
    # 3 s (31 samples): cheap, and the estimation errors still vary a lot between runs and over time
    return Scenario.load("bennu").with_overrides(top={"duration_s": 3.0}, dispersions=DISP)


def _direct(s: Scenario) -> tuple[list[dict], dict[str, np.ndarray]]:
    """Every run simulated on its own, its float64 series stacked (runs, K)."""
    rows, series = [], {}
    for i in range(RUNS):
        row, ser = mc.simulate(s, SEED, i)
        rows.append(row)
        for k, v in ser.items():
            series.setdefault(k, []).append(v)
    return rows, {k: np.stack(v) for k, v in series.items()}


@pytest.fixture(scope="module")
def campaigns(tmp_path_factory):
    s = _scenario()
    base = tmp_path_factory.mktemp("camp")
    one = mc.montecarlo(s, RUNS, workers=0, out=base / "one", seed=SEED, progress=False, figures=False)
    two = mc.montecarlo(s, RUNS, workers=2, out=base / "two", seed=SEED, progress=False, figures=False)
    return s, base, one, two


def test_merged_statistics_equal_the_direct_computation(campaigns):
    s, base, one, _ = campaigns
    rows, x = _direct(s)
    runs, st = mc.open_campaign(base / "one")
    rel = 1e-12
    for k in SERIES:
        v = x[k]
        fin = np.isfinite(v)
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", RuntimeWarning)  # samples no run reached: NaN, as stored
            want = {
                "mean": np.nanmean(v, 0),
                "std": np.nanstd(v, 0, ddof=1),
                "rms": np.sqrt(np.nanmean(v * v, 0)),
                "min": np.nanmin(v, 0),
                "max": np.nanmax(v, 0),
            }
        np.testing.assert_array_equal(st[f"{k}_count"].values, fin.sum(0), err_msg=k)
        for part, w in want.items():
            np.testing.assert_allclose(st[f"{k}_{part}"].values, w, rtol=rel, atol=0, err_msg=f"{k}_{part}")
    np.testing.assert_allclose(st["rms_err"].values, np.sqrt(np.mean(x["err"] ** 2, 0)), rtol=rel, atol=0)
    np.testing.assert_allclose(
        st["mean_sigma"].values, np.sqrt(np.mean(x["sigma"] ** 2, 0)), rtol=rel, atol=0
    )
    # the chi-square band of the mean NEES is the band for the number of runs that have a value there
    n = int(st["nees_count"].values[-1])
    assert (st["nees_band_lo"].values[-1], st["nees_band_hi"].values[-1]) == chi2_interval(12, n)
    # per-run scalars: the stored rows are the runs' own; quantiles exact over them
    for key in ("pos_err_late_rms_m", "delta_v_mps", "spacecraft_mass_kg", "mass_scale"):
        np.testing.assert_array_equal(runs[key].values, [r[key] for r in rows], err_msg=key)
    want_q = np.quantile([r["delta_v_mps"] for r in rows], [0.05, 0.5, 0.95])
    assert list(one["delta_v_mps"].values()) == pytest.approx(want_q.tolist(), rel=1e-15)
    after = st["time"].values >= one["stats_after_s"]
    v = x["nees"][:, after]
    assert one["mean_nees"] == pytest.approx(np.nanmean(v), rel=rel)


def test_one_and_two_workers_give_identical_statistics(campaigns):
    _, base, one, two = campaigns
    assert two["workers"] == 2 and two["runs"] == RUNS and two["failed"] == {}
    r1, s1 = mc.open_campaign(base / "one")
    r2, s2 = mc.open_campaign(base / "two")
    for k in s1.data_vars:
        np.testing.assert_array_equal(s1[k].values, s2[k].values, err_msg=k)
    for k in r1.data_vars:
        if k not in ("setup_s", "loop_s", "post_s", "worker_s", "store_s", "loop_cpu_s", "cpu_s"):
            np.testing.assert_array_equal(r1[k].values, r2[k].values, err_msg=k)
    timing = {"wall_s", "startup_s", "runs_s", "statistics_s", "merge_s", "store_s", "runs_per_s", "workers"}
    for k in one:
        if k not in timing and not k.startswith("run_") or k in ("runs_requested", "runs_new"):
            assert one[k] == two[k], k


def test_moments_add_is_the_double_double_formulas_bit_for_bit():
    # Moments.add writes into preallocated buffers; it must give exactly what the double-double formulas
    # (two-sum, Dekker's product) give on fresh arrays, NaN gaps, short runs and signed zeros included
    from tse3gnc.campaign import moments as mm

    rng = np.random.default_rng(11)
    k = 257
    m = Moments({"e": (k, 3)}, extrema=("e",))
    ref = {n: np.zeros((k, 3)) for n in ("hi", "lo", "sq_hi", "sq_lo")}
    lo_, hi_ = np.full((k, 3), np.inf), np.full((k, 3), -np.inf)
    for r in range(12):
        n = k if r % 3 else int(rng.integers(1, k))
        x = rng.normal(size=(n, 3)) * 10.0 ** rng.integers(-9, 9)
        x[rng.random(n) < 0.1, 1] = np.nan
        x[:2] = -0.0 if r % 4 == 0 else x[:2]
        m.add("e", x)
        v = np.full((k, 3), np.nan)
        v[:n] = x
        ok = np.isfinite(v).all(axis=1)
        z = np.where(ok[:, None], v, 0.0)
        ref["hi"], ref["lo"] = mm._dd_add(ref["hi"], ref["lo"], z, np.zeros_like(z))
        ref["sq_hi"], ref["sq_lo"] = mm._dd_add(ref["sq_hi"], ref["sq_lo"], *mm._two_prod(z, z))
        lo_ = np.where(ok[:, None], np.minimum(lo_, z), lo_)
        hi_ = np.where(ok[:, None], np.maximum(hi_, z), hi_)
    p = m.parts["e"]
    for got, want in ((p["sum_hi"], ref["hi"]), (p["sum_lo"], ref["lo"]), (p["sq_hi"], ref["sq_hi"]),
                      (p["sq_lo"], ref["sq_lo"]), (p["min"], lo_), (p["max"], hi_)):  # fmt: skip
        assert np.array_equal(got, want) and np.array_equal(np.signbit(got), np.signbit(want))


def test_moments_merge_in_any_order_and_round_trip_through_their_flat_form():
    rng = np.random.default_rng(3)
    x = 1e4 + rng.standard_normal((300, 40))  # mean far above the spread: the variance needs care
    x[rng.random(x.shape) < 0.1] = np.nan
    parts = []
    for chunk in np.array_split(x, 7):
        m = Moments({"a": (40,)}, extrema=("a",))
        for r in chunk:
            m.add("a", r)
        parts.append(m)
    fwd, bwd = Moments({"a": (40,)}, ("a",)), Moments({"a": (40,)}, ("a",))
    for p in parts:
        fwd.merge(p)
    for p in parts[::-1]:
        bwd.merge(Moments.from_arrays(p.to_arrays()))
    for f in ("mean", "std", "rms", "minimum", "maximum", "count"):
        np.testing.assert_array_equal(getattr(fwd, f)("a"), getattr(bwd, f)("a"), err_msg=f)
    with np.errstate(invalid="ignore"):
        np.testing.assert_allclose(fwd.std("a"), np.nanstd(x, 0, ddof=1), rtol=1e-12)
    with pytest.raises(ValueError, match="not a part"):
        Moments.from_arrays({"a/median": np.zeros(3)})


def test_report_rederives_summary_and_figures_from_the_store(campaigns, tmp_path):
    _, base, one, _ = campaigns
    from tse3gnc.cli import main

    folder = base / "one"
    for png in ("nees.png", "envelopes.png", "convergence.png"):
        (folder / png).unlink(missing_ok=True)
    assert main(["report", str(folder)]) == 0
    again = json.loads((folder / "summary.json").read_text())
    timing = {"wall_s", "startup_s", "runs_s", "statistics_s", "merge_s", "store_s", "runs_per_s", "workers"}
    for k, v in again.items():
        if k not in timing:
            assert one[k] == v, k
    for png in ("nees.png", "envelopes.png", "convergence.png"):
        assert (folder / png).stat().st_size > 1000
    # the .zarr path itself works too, and a folder without a store is a clear error
    assert mc.report(folder / "campaign.zarr", figures=False)["runs"] == RUNS
    with pytest.raises(mc.CampaignError, match="no campaign store"):
        mc.report(tmp_path / "nothing", figures=False)


def test_retention_policies_keep_what_they_say(tmp_path):
    s = _scenario()
    sizes = {}
    for ret in ("summary", "decimated", "full"):
        mc.montecarlo(
            s, 4, workers=0, out=tmp_path / ret, seed=1, progress=False, figures=False, retention=ret
        )
        runs, st = mc.open_campaign(tmp_path / ret)
        sizes[ret] = runs.sizes.get("time", 0)
        assert st.sizes["time"] == 31  # the statistics always cover the whole grid
    assert sizes == {"summary": 0, "decimated": 4, "full": 31}
    full, dec = mc.open_campaign(tmp_path / "full")[0], mc.open_campaign(tmp_path / "decimated")[0]
    np.testing.assert_array_equal(dec["nees"].values, full["nees"].values[:, ::10])
    assert dec["err"].dims == ("run", "time", "component")


def test_the_store_can_be_an_fsspec_url():
    # An object store on a cluster is a URL like s3://bucket/campaign; fsspec's in-memory file system
    # stands in for it here: the campaign writes, resumes and reports through the URL alone.
    fsspec = pytest.importorskip("fsspec")
    s = _scenario()
    url = "memory://tse3gnc-test/campaign"
    try:
        first = mc.montecarlo(s, 3, workers=0, out=url, seed=2, progress=False, figures=False)
        more = mc.montecarlo(s, 5, workers=0, out=url, seed=2, progress=False, figures=False)
        assert first["runs"] == 3 and more["runs"] == 5 and more["runs_new"] == 2
        names = {
            p.rsplit("/", 1)[-1]
            for p in fsspec.filesystem("memory").ls("/tse3gnc-test/campaign", detail=False)
        }
        assert {"campaign.zarr", "summary.json"} <= names
        assert mc.open_campaign(url)[0]["run"].values.tolist() == [0, 1, 2, 3, 4]
    finally:
        fsspec.filesystem("memory").rm("/tse3gnc-test", recursive=True)

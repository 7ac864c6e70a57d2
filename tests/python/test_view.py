"""The run view, campaign report and demo index pages, without a browser (tests/python/test_view_browser.py
opens them in one): file size, no network references, decimation, and the data behind the scene checked
against independent references (the scenario's spin rate, the mesh file's own lines, the ellipsoid
equation, the saved file's round trip)."""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np
import pytest

from tse3gnc import Scenario, _core, run, view_data, view_index, view_page
from tse3gnc.view_html import CSP

ROOT = Path(__file__).resolve().parents[2]
MESH = ROOT / "scenarios" / "data" / "bennu_ellipsoid_1280.obj"


@pytest.fixture(scope="module")
def short_run():
    return run(Scenario.load("bennu").with_overrides(top={"duration_s": 30.0}), seed=1)


def _outside_plotlyjs(text: str) -> str:
    from plotly.offline import get_plotlyjs

    js = get_plotlyjs()
    assert text.count(js) == 1, "plotly.js must be inlined exactly once"
    return text.replace(js, "")


def test_view_page_is_self_contained_and_decimated(short_run, tmp_path):
    rd = view_data.from_result(short_run)
    n = len(rd.data["t"])  # 301 samples
    out = view_page.write_view(rd, tmp_path / "v.html", max_points=50, max_frames=12)
    text = out.read_text()
    rest = _outside_plotlyjs(text)
    # No reference to anything outside the file: no URL, no src/href to a resource, and a CSP that forbids it.
    assert not re.search(r"https?://", rest), re.search(r".{40}https?://.{40}", rest)
    assert not re.search(r"<(script|link|img|iframe)[^>]*\s(src|href)=", text)
    assert CSP in text and "connect-src 'none'" in CSP and "default-src 'none'" in CSP
    # The decimation the page states is the one it applies.
    fig, info = view_page.build_figure(rd, max_points=50, max_frames=12)
    step = view_data.stride(n, 50)
    assert step == 7 and info["path_stride"] == step  # ceil(300 / 49)
    assert f"every {step}th sample" in text and f"{step}x fewer" in text
    true = next(tr for tr in fig["data"] if tr.get("name") == "true trajectory")
    assert _decode(true["x"]).size == len(range(0, n, step)) + 1  # every 7th sample and the last
    assert len(fig["frames"]) == 12 and "12 frames" in text
    # Frames carry coordinates only (the layer contract), and the first frame is t = 0, the last the end.
    for fr in fig["frames"]:
        for d in fr["data"]:
            assert set(d) <= {"type", "x", "y", "z"}
    assert fig["frames"][0]["name"] == "0.00" and fig["frames"][-1]["name"] == "30.00"
    # Every frame carries each coordinate that changes in some frame, the first one too (going back to t = 0
    # must put the triad back), and what it carries for t = 0 is the initial trace.
    ti = next(i for i, tr in enumerate(fig["data"]) if tr.get("name") == "spacecraft x_S")
    for fr in fig["frames"]:
        upd = fr["data"][fr["traces"].index(ti)]
        assert {"x", "y", "z"} <= set(upd)
    first = fig["frames"][0]["data"][fig["frames"][0]["traces"].index(ti)]
    np.testing.assert_array_equal(_decode(first["x"]), _decode(fig["data"][ti]["x"]))


def _decode(spec) -> np.ndarray:
    import base64

    if isinstance(spec, dict):
        return np.frombuffer(base64.b64decode(spec["bdata"]), dtype=np.dtype(spec["dtype"]))
    return np.asarray(spec)


def test_a_1200_s_run_stays_under_10_mb(tmp_path):
    res = run(Scenario.load("bennu_realistic"), seed=0)
    out = view_page.write_view(view_data.from_result(res), tmp_path / "v.html")
    size = out.stat().st_size
    assert size < 10e6, size
    assert "every 7th sample" in out.read_text()  # 12001 samples, at most 2000 points


def test_saved_run_round_trip_and_recovered_fields(short_run, tmp_path):
    short_run.save(tmp_path / "r", figures=False)
    rd = view_data.load(tmp_path / "r")
    live = view_data.from_result(short_run)
    for k in ("true_r", "est_r", "true_R", "sigma", "err", "nees"):
        np.testing.assert_array_equal(rd.data[k], live.data[k])
    assert str(rd.data["mode"]) == "hover"
    # The body angle recovered from r_N and r_B is the scenario's spin rate times t.
    w = Scenario.load("bennu").config["body"]["spin_rate_rps"]
    np.testing.assert_allclose(view_data.body_angle(rd.data), w * rd.data["t"], rtol=0, atol=1e-9)
    # The wrench: run.nc keeps moment and force, so a saved run has its control panel and figure.
    assert "u" in rd.data and "u" not in rd.missing
    np.testing.assert_array_equal(rd.data["u"], live.data["u"])
    with pytest.raises(ValueError, match="run.nc"):
        view_data.load(tmp_path / "nothing_here")


def test_orbit_mode_is_recognised():
    res = run(Scenario.load("pan").with_overrides(top={"duration_s": 5.0}), seed=0)
    d = {k: v for k, v in res.data.items() if k != "mode"}
    assert view_data._infer_mode(d) == str(res.data["mode"]) == "orbit"


def test_mesh_and_ellipsoid_from_the_cpp_reader():
    V, F, label = view_data.body_shape(np.array([282.5, 267.5, 254.0]), MESH)
    lines = MESH.read_text().splitlines()
    assert len(V) == sum(ln.startswith("v ") for ln in lines) and len(F) == sum(
        ln.startswith("f ") for ln in lines
    )
    first = next(ln for ln in lines if ln.startswith("v ")).split()[1:]
    np.testing.assert_allclose(V[0], [float(x) for x in first])
    assert F.min() == 0 and F.max() == len(V) - 1 and "1280 faces" in label
    a = np.array([3.0, 2.0, 1.0])
    V, F, _ = view_data.body_shape(a, None, level=2)
    assert len(F) == 20 * 4**2
    np.testing.assert_allclose(np.sum((V / a) ** 2, axis=1), 1.0, atol=1e-12)
    with pytest.raises(ValueError, match="level"):
        _core.dynamics.ellipsoid_mesh(1.0, 1.0, 1.0, 9)
    with pytest.raises(FileNotFoundError):
        _core.dynamics.read_mesh("/nonexistent.obj")


def test_sigma_ellipsoid_is_the_3_sigma_surface():
    rng = np.random.default_rng(3)
    S = rng.normal(size=(200, 3))
    S /= np.linalg.norm(S, axis=1, keepdims=True)
    R = np.linalg.qr(rng.normal(size=(3, 3)))[0]
    R *= np.sign(np.linalg.det(R))
    c, sig = np.array([10.0, -5.0, 2.0]), np.array([1.0, 2.0, 0.5])
    P = view_data.sigma_ellipsoid(c, R, sig, S)
    C = R @ np.diag((3 * sig) ** 2) @ R.T  # the 3-sigma covariance of rho = R^T (r - c)
    q = np.einsum("ki,ij,kj->k", P - c, np.linalg.inv(C), P - c)
    np.testing.assert_allclose(q, 1.0, rtol=1e-12)


def test_decimation_helpers():
    assert view_data.stride(12001, 2000) == 7 and view_data.stride(10, 2000) == 1
    idx = view_data.frame_indices(12001, 200)
    assert len(idx) == 200 and idx[0] == 0 and idx[-1] == 12000
    assert np.all(np.diff(idx) > 0)
    assert len(view_data.frame_indices(5, 200)) == 5
    with pytest.raises(ValueError, match="max_points"):
        view_data.stride(10, 1)


def test_index_links_every_case(short_run, tmp_path):
    short_run.save(tmp_path / "a_ukf", figures=False)
    (tmp_path / "a_ukf" / "view.html").write_text("x")
    s2 = dict(short_run.summary, nav="truth")
    out = view_index.write_index(tmp_path, [("a_ukf", short_run.summary), ("b_truth", s2)], "demo")
    text = out.read_text()
    assert "a_ukf/view.html" in text and "a_ukf/run.nc" in text and "a_ukf/summary.json" in text
    assert "b_truth/view.html" not in text  # only files that exist are linked
    assert "t_pos_5pct_s" in text and not re.search(r"https?://", text)


def test_report_page_from_a_campaign(tmp_path):
    from tse3gnc.campaign import montecarlo, simulate
    from tse3gnc.scenario import Scenario
    from tse3gnc.view_campaign import datasets, replay
    from tse3gnc.view_report import build_figures, parameters, write_report

    toml = tmp_path / "b.toml"
    text = (ROOT / "scenarios" / "bennu.toml").read_text().replace("duration_s = 300.0", "duration_s = 10.0")
    toml.write_text(text + "\n[dispersions]\nsigma_r_m = 20.0\nmu_rel = 0.1\n")
    montecarlo(str(toml), runs=4, workers=0, out=tmp_path / "mc", seed=3, progress=False, figures=False)
    runs, stats = datasets(tmp_path / "mc")
    assert list(runs["run"].values) == [0, 1, 2, 3]
    assert set(parameters(runs)) == {"|dr_m|", "mu_scale"}  # the two dispersed ones; the others do not vary
    row, _ = simulate(Scenario.load(toml), 3, 2)  # run 2 again, outside the campaign
    want = row["t_pos_5pct_s"]
    assert runs["t_pos_5pct_s"].sel(run=2).item() == pytest.approx(want, nan_ok=True)
    assert runs["dr_m"].sel(run=2).values == pytest.approx(row["dr_m"])
    # the time figure draws the store's chi-square band of the mean NEES and the error envelopes
    traces = {tr.name: tr for tr in build_figures(runs, stats)["time"].data if tr.name}
    assert {"NEES band (12 dof)", "mean NEES", "min-max", "mean -+ 1.96 sd", "mean"} <= set(traces)
    assert np.asarray(traces["NEES band (12 dof)"].y) == pytest.approx(stats["nees_band_lo"].values)
    out = write_report(runs, stats, tmp_path / "mc" / "report.html", campaign="mc")
    page = _outside_plotlyjs(out.read_text())
    assert "tse3gnc view mc --run 3" in page and "run %{customdata}" in page
    assert not re.search(r"https?://", page)
    # A run's view command replays it exactly (same summary as in the store).
    rd = replay(tmp_path / "mc", 2)
    assert rd.summary["t_pos_5pct_s"] == pytest.approx(want, nan_ok=True) or (
        rd.summary["t_pos_5pct_s"] is None and np.isnan(want)
    )
    with pytest.raises(ValueError, match="not a finished run"):
        replay(tmp_path / "mc", 4)


def test_cli_view_and_plot_from_a_saved_run(short_run, tmp_path, capsys):
    from tse3gnc.cli import main

    short_run.save(tmp_path / "r", figures=False)
    assert main(["view", str(tmp_path / "r"), "--max-frames", "5", "--max-points", "100"]) == 0
    assert (tmp_path / "r" / "view.html").stat().st_size > 4e6  # plotly.js inline
    assert main(["plot", str(tmp_path / "r" / "run.nc"), "--out", str(tmp_path / "png")]) == 0
    made = {p.name for p in (tmp_path / "png").iterdir()}
    assert {"trajectory.png", "states.png", "estimation_errors.png", "tracking.png"} <= made
    rd = view_data.load(tmp_path / "r")
    assert ("control.png" in made) == ("u" not in rd.missing)
    assert main(["view", str(tmp_path / "r"), "--run", "3"]) == 2  # not a campaign: a clear error
    assert "not a campaign" in capsys.readouterr().err

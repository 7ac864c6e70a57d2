"""Optical navigation from Python (issue 15): the [optical] table, the C++ loop in one call, its record, its
figures, the campaign path, and bad input named by its TOML key. Short runs (a few seconds of flight); the
longer ones are marked slow."""

from __future__ import annotations

import json

import numpy as np
import pytest

from tse3gnc import Scenario, ScenarioError, run
from tse3gnc._core import sensors
from tse3gnc.optical import Setup

pytestmark = pytest.mark.filterwarnings("ignore::RuntimeWarning")


@pytest.fixture(scope="module")
def base() -> Scenario:
    return Scenario.load("bennu_optical")


@pytest.fixture(scope="module")
def short(base: Scenario):
    return run(base.with_overrides(top={"duration_s": 12.0}), seed=3)


def test_the_scenario_builds_an_optical_setup(base):
    setup = base.sim_config(seed=1)
    assert isinstance(setup, Setup)
    o = setup.optical
    assert o.first_invalid(setup.config.spin_rate) is None
    assert len(o.landmarks) == 500 and o.truth_landmarks is None  # map_sigma_m = 0: the truth's map
    assert (o.camera_every, o.altimeter_every, o.tracker_every, o.gyro_every) == (10, 10, 5, 1)
    assert o.gyro.arw == pytest.approx(0.005 * np.pi / 180 / 60)  # deg/sqrt(h) -> rad/s^0.5
    assert o.camera.fx == pytest.approx(3207.7)
    # the filter's field is degree 2, the truth's the v20 polyhedron
    assert type(setup.config.field).__name__ == "Degree2"
    assert type(setup.config.truth_field).__name__ == "Polyhedron"


def test_the_run_records_landmarks_altimeter_nis_and_bias(short, base):
    d, s = short.data, short.summary
    t = d["t"]
    assert len(t) == 121 and s["termination"] == "completed"
    seen, used = d["landmarks_seen"], d["landmarks_used"]
    images = np.isfinite(seen)
    assert images.sum() == 12  # 1 Hz, from the first step (k = 1, 11, ...)
    n_map, n_max = 500, int(d["max_landmarks_per_image"])
    assert np.all((seen[images] >= 0) & (seen[images] <= n_map))
    assert np.all((used[images] >= 0) & (used[images] <= np.minimum(seen[images], n_max)))
    assert seen[images].min() > n_max  # 1 km over the lit side: more visible than one update takes
    # the altimeter: a return every second, the range along the boresight ~ the 1 km altitude
    rng = d["altimeter_range"][np.isfinite(d["altimeter_range"])]
    assert len(rng) == 12 and np.all(np.abs(rng - 1000.0) < 30.0)
    # NIS per sensor with its dof where it updated, NaN elsewhere
    assert np.isfinite(d["nis_gyro"][1:]).all() and np.isnan(d["nis_gyro"][0])
    assert np.isfinite(d["nis_tracker"]).sum() == 24 and np.nanmax(d["dof_tracker"]) == 3
    cam = np.isfinite(d["nis_camera"])
    assert np.array_equal(d["dof_camera"][cam], 2 * used[cam])
    opt = s["optical"]
    for sensor, v in opt["nis_per_dof"].items():
        assert 0.2 < v < 5.0, (sensor, v)
    # the gyro bias: its error starts at the turn-on bias (sigma 1 deg/h) and the filter's sigma with it
    assert d["bias_err"].shape == (121, 3) and d["bias_sigma"][0] == pytest.approx(np.full(3, 4.848e-6), 1e-3)
    assert np.all(d["bias_sigma"][-1] < d["bias_sigma"][0])
    # the estimate is at the centimetre-decimetre level after 12 s (prior 10 m)
    assert np.linalg.norm(d["est_r"][-1] - d["true_r"][-1]) < 1.0


def test_the_record_is_written(short, tmp_path):
    import xarray as xr

    short.save(tmp_path, figures=False)
    ds = xr.open_dataset(tmp_path / "run.nc", engine="h5netcdf")
    for name in ("landmarks_seen", "landmarks_used", "altimeter_range", "nis_camera", "bias_err", "nees"):
        assert name in ds, name
    assert ds["bias_err"].dims == ("time", "axis")
    summary = json.loads((tmp_path / "summary.json").read_text())
    assert summary["optical"]["nees_dof"] == 15 and summary["filter"] == "ekf"


def test_the_optical_figure(short, tmp_path):
    from tse3gnc import plots

    plots.optical(short, tmp_path / "optical.png")
    assert (tmp_path / "optical.png").stat().st_size > 10_000


def test_sun_set_no_landmark_is_lit_and_the_covariance_grows(base):
    s = base.with_overrides(top={"duration_s": 20.0}, optical={"sunset_start_s": 5.0, "sunset_end_s": 15.0})
    d = run(s, seed=2).data
    t, seen = d["t"], d["landmarks_seen"]
    dark = (t >= 5.0) & (t < 15.0) & np.isfinite(seen)
    lit = ~((t >= 5.0) & (t < 15.0)) & np.isfinite(seen)
    assert np.all(seen[dark] == 0) and np.all(seen[lit] > 0)
    sig = np.linalg.norm(d["sigma"][:, 3:6], axis=1)
    i5, i15 = np.searchsorted(t, 5.0), np.searchsorted(t, 14.95)
    assert sig[i15] > sig[i5]  # no landmark: the position sigma grows
    assert sig[-1] < sig[i15]  # and falls again once they are lit


def _bad(base: Scenario, **optical) -> str:
    with pytest.raises(ScenarioError) as e:
        base.with_overrides(optical=optical)
    return str(e.value)


def test_bad_input_names_the_toml_key(base, tmp_path):
    assert "[optical] camera_fx_px:" in _bad(base, camera_fx_px=0.0)
    assert "focal length" in _bad(base, camera_fx_px=0.0)
    assert "[optical] camera_period_s:" in _bad(base, camera_period_s=0.15)  # not a multiple of 0.1 s
    assert "[optical] altimeter_period_s:" in _bad(base, altimeter_period_s=-1.0)
    assert "[optical] altimeter_sigma_m:" in _bad(base, altimeter_sigma_m=0.0)
    assert "[optical] tracker_sigma_cross_arcsec:" in _bad(base, tracker_sigma_cross_arcsec=-5.0)
    assert "[optical] gyro_arw_deg_rth:" in _bad(base, gyro_arw_deg_rth=0.0)
    assert "[optical] altimeter_boresight:" in _bad(base, altimeter_boresight=[0.0, 0.0, 2.0])
    assert "[optical] sunset_end_s:" in _bad(base, sunset_start_s=10.0, sunset_end_s=5.0)
    assert "[optical] landmark_count:" in _bad(base, landmark_count=0)
    # a landmark file with NaN, or with a duplicate id: the file's line and field, under the key
    good = "1 300 0 0 1 0 0\n2 0 300 0 0 1 0\n"
    for text, what in (
        (good + "3 nan 0 0 1 0 0\n", "line 3: field 'x'"),
        (good + "2 0 0 250 0 0 1\n", "duplicate id 2"),
    ):
        f = tmp_path / "map.txt"
        f.write_text(text)
        msg = _bad(base, landmark_count=None, landmark_file=str(f))
        assert "[optical] landmark_file:" in msg and what in msg, msg
    assert "give exactly one" in _bad(base, landmark_file=str(tmp_path / "map.txt"))
    # an empty mesh
    empty = tmp_path / "empty.obj"
    empty.write_text("# no faces\n")
    msg = _bad(base, shape_file=str(empty))
    assert "[optical] shape_file:" in msg and ("empty" in msg or "no faces" in msg), msg
    # an unknown key and a wrong type are the schema's, as for every table
    assert "[optical] camera_fz_px: unknown key" in _bad(base, camera_fz_px=1.0)
    assert "[optical] camera_width_px: expected an integer" in _bad(base, camera_width_px=10.5)


def test_the_map_error_is_the_truths_only_and_per_run(base):
    s = base.with_overrides(optical={"map_sigma_m": 0.2})
    a, b = s.sim_config(seed=1).optical, s.sim_config(seed=2).optical
    nominal = a.landmarks.positions
    assert np.array_equal(nominal, b.landmarks.positions)  # the filter's map: the mission's, in every run
    da, db = a.truth_landmarks.positions - nominal, b.truth_landmarks.positions - nominal
    assert 0.15 < np.std(da) < 0.25 and not np.allclose(da, db)


def test_a_landmark_file_is_read(base, tmp_path):
    shape = sensors.Shape.from_file(str(base.source).rsplit("/", 1)[0] + "/data/bennu_v20_spc_5000f.obj")
    m = sensors.LandmarkMap.generate(shape, 50, 7)
    m.write(str(tmp_path / "map.txt"))
    o = base.with_overrides(optical={"landmark_count": None, "landmark_file": str(tmp_path / "map.txt")})
    got = o.sim_config().optical.landmarks
    assert len(got) == 50 and np.allclose(got.positions, m.positions)


@pytest.mark.slow
def test_campaign_and_cli_run(base, tmp_path):
    from tse3gnc.campaign import montecarlo
    from tse3gnc.cli import main

    s = base.with_overrides(top={"duration_s": 10.0})
    summary = montecarlo(s, runs=3, workers=0, out=tmp_path / "mc", progress=False, figures=False)
    assert summary["runs"] == 3 and summary["nees_dof"] == 15 and summary["nis_dof"] == 3
    toml = tmp_path / "short.toml"
    text = (base.source and open(base.source).read()).replace("duration_s = 300.0", "duration_s = 5.0")
    toml.write_text(text.replace('file = "data/', f'file = "{base.source.rsplit("/", 1)[0]}/data/'))
    assert main(["run", str(toml), "--out", str(tmp_path / "run"), "--quiet"]) == 0
    for f in ("run.nc", "summary.json", "optical.png", "estimation_errors.png"):
        assert (tmp_path / "run" / f).exists(), f

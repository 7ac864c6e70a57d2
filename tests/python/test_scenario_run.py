"""Scenario loading and validation, the closed loop end to end, results on disk, the CLI."""

from __future__ import annotations

import json
import math
import subprocess
import sys

import numpy as np
import pytest
import xarray as xr

import tse3gnc
from tse3gnc import plots
from tse3gnc.cli import main as cli_main
from tse3gnc.lie import so3_exp
from tse3gnc.results import SUMMARY_KEYS, settle_time
from tse3gnc.run import run, sim_config
from tse3gnc.scenario import Scenario, ScenarioError, list_scenarios


def short(name: str, duration: float = 30.0, **tables) -> Scenario:
    return Scenario.load(name).with_overrides(top={"duration_s": duration}, **tables)


def test_builtin_scenarios_load_in_si():
    assert {"bennu", "pan", "bennu_realistic", "bennu_clear"} <= set(list_scenarios())
    b = Scenario.load("bennu").config
    assert b["body"]["spin_rate_rps"] == pytest.approx(2 * math.pi / (4.296 * 3600))
    assert b["initial"]["omega_rps"] == pytest.approx(np.radians([115, 60, 96]))
    assert b["sensors"]["sigma_theta_rad"] == pytest.approx(math.radians(28.65))
    p = Scenario.load("pan").config
    assert p["guidance"]["i_rad"] == pytest.approx(math.radians(25))
    # Table 1's Theta0 read as a rotation vector has |Theta| = 156 deg (docs/design.md section 9).
    assert np.degrees(np.linalg.norm(p["initial"]["rotation_vector_rad"])) == pytest.approx(155.88, abs=0.01)


def test_v0_is_inertial_and_converted_to_body_frame():
    s = Scenario.load("bennu")
    cfg = sim_config(s)
    r0 = np.array([1600.0, -1300.0, -1000.0])
    v_N = math.sqrt(5.2 / np.linalg.norm(r0)) * np.array([0.3, 1.0, 0.1])
    np.testing.assert_allclose(cfg.x0.R @ cfg.x0.v, v_N, rtol=1e-14)
    np.testing.assert_allclose(cfg.x0.R, so3_exp(np.radians([-30, -25, 18])), atol=1e-15)


@pytest.mark.parametrize(
    "tables, match",
    [
        ({"spacecraft": {"mass_kg": -60.0}}, r"\[spacecraft\] mass_kg"),
        ({"spacecraft": {"inertia_kgm2": [1.0, 1.0, 5.0]}}, r"triangle inequality"),
        (
            {"spacecraft": {"inertia_kgm2": [[1.0, 2.0, 0.0], [2.0, 1.0, 0.0], [0.0, 0.0, 1.0]]}},
            r"positive-definite",
        ),
        ({"initial": {"r_m": [1.0, 2.0]}}, r"\[initial\] r_m: expected a list of 3 numbers"),
        ({"initial": {"r_m": [10.0, 0.0, 0.0]}}, r"outside the body"),
        ({"control": {"a": [1.0, 1.1, 1.2]}}, r"a1 > a2 > a3 >= 1"),
        ({"control": {"k11": "fast"}}, r"\[control\] k11: expected a number"),
        ({"filter": {"nav": "gps"}}, r"\[filter\] nav: expected one of"),
        ({"sensors": {"sigma_r_m": 0.0}}, r"\[sensors\] sigma_r_m"),
        ({"sensors": {"colour": "red"}}, r"\[sensors\] colour: unknown key"),
        ({"top": {"filter_dt_s": 0.015}}, r"filter_dt_s: expected a whole multiple"),
        ({"guidance": {"mode": "orbit"}}, r"\[guidance\] a_m: missing"),
    ],
)
def test_bad_scenarios_name_the_key(tables, match):
    with pytest.raises(ScenarioError, match=match):
        Scenario.load("bennu").with_overrides(**tables)


def test_both_unit_spellings_is_an_error_and_km_converts():
    s = Scenario.load("bennu")
    raw = s.raw
    raw["initial"]["r_km"] = [1.6, -1.3, -1.0]
    with pytest.raises(ScenarioError, match="give one of r_m and r_km"):
        Scenario.from_dict(raw)
    del raw["initial"]["r_m"]
    assert Scenario.from_dict(raw).config["initial"]["r_m"] == pytest.approx([1600, -1300, -1000])


def test_malformed_toml_file(tmp_path):
    p = tmp_path / "bad.toml"
    p.write_text("name = 'x'\nduration_s = [1, \n")
    with pytest.raises(ScenarioError, match="not valid TOML"):
        Scenario.load(p)
    with pytest.raises(ScenarioError, match="no such file or built-in scenario"):
        Scenario.load("no_such_scenario")


def test_missing_table_named(tmp_path):
    raw = Scenario.load("bennu").raw
    del raw["control"]
    with pytest.raises(ScenarioError, match=r"\[control\]: missing table"):
        Scenario.from_dict(raw)


def test_run_is_deterministic_and_seed_dependent():
    s = short("bennu_clear", 10.0)
    a, b, c = run(s, seed=3), run(s, seed=3), run(s, seed=4)
    np.testing.assert_array_equal(a.data["est_r"], b.data["est_r"])
    np.testing.assert_array_equal(a.data["meas"], b.data["meas"])
    assert not np.array_equal(a.data["meas"], c.data["meas"])
    # The truth does not depend on the seed when nav = truth and there is no truth noise.
    ta, tc = run(s, seed=3, nav="truth"), run(s, seed=4, nav="truth")
    np.testing.assert_array_equal(ta.data["true_r"], tc.data["true_r"])


def test_summary_keys_and_consistency_on_bennu():
    res = run(short("bennu", 60.0), seed=1)
    s = res.summary
    for k in SUMMARY_KEYS:
        assert k in s
    assert s["pos_err0_m"] == pytest.approx(4141.26, abs=0.01)
    # The filter is consistent: 12-dof NIS near 12, errors inside 3 sigma.
    assert 10.0 < s["mean_nis"] < 14.0
    assert s["frac_inside_3sigma"] > 0.97
    # Table 2's transfer crosses the body: flagged, not hidden.
    assert s["collided"] and s["t_collision_s"] is not None and s["min_surface_level"] < 1.0


def test_collision_stops_the_run_when_asked():
    res = run(short("bennu", 60.0).with_overrides(top={"on_collision": "stop"}), seed=0, nav="truth")
    assert res.summary["termination"] == "collision"
    assert res.data["t"][-1] < 20.0


def test_nav_truth_bennu_clear_converges():
    res = run(short("bennu_clear", 120.0), seed=0, nav="truth")
    s = res.summary
    assert not s["collided"]
    assert s["t_pos_1pct_s"] is not None and s["t_pos_1pct_s"] < 100
    assert s["t_att_1deg_s"] is not None and s["t_att_1deg_s"] < 30


def test_settle_time():
    t = np.arange(6.0)
    assert settle_time(t, np.array([5, 4, 0.5, 2, 0.5, 0.1]), 1.0) == 4.0
    assert settle_time(t, np.array([5, 4, 0.5, 2, 0.5, 3]), 1.0) is None
    assert settle_time(t, np.zeros(6), 1.0) == 0.0


def test_save_writes_netcdf_summary_and_figures(tmp_path):
    xr = pytest.importorskip("xarray")
    res = run(short("pan", 20.0), seed=0)
    out = res.save(tmp_path / "pan")
    summary = json.loads((out / "summary.json").read_text())
    assert summary["scenario"] == "pan" and summary["nav"] == "estimate"
    ds = xr.open_dataset(out / "run.nc", engine="h5netcdf")
    assert ds["true_r"].attrs["units"] == "m"
    assert ds["true_r"].dims == ("time", "axis")
    assert ds.sizes["time"] == len(res.data["t"])
    for name in ("trajectory.png", "states.png", "estimation_errors.png", "control.png", "tracking.png"):
        assert (out / name).stat().st_size > 10_000


def test_figures_drawn_in_forked_processes_equal_those_drawn_here(tmp_path):
    # tse3gnc run draws its figures in two forked processes (tse3gnc.forked) while it writes run.nc: byte
    # for byte the figures one process draws (two of them here, for the sake of time)
    import functools

    from tse3gnc import plots
    from tse3gnc.forked import Pending

    res = run(short("bennu", 3.0), seed=1)
    for where, n in (("h", 0), ("f", 2)):  # here first: the forked processes inherit its matplotlib
        (tmp_path / where).mkdir()
        tasks = {
            k: functools.partial(getattr(plots, k), res, tmp_path / where / f"{k}.png")
            for k in ("control", "tracking")
        }
        done = Pending(tasks, n).wait()
        assert set(done) == set(tasks) and all(wall > 0 and cpu > 0 for _, wall, cpu in done.values())
    for k in ("control", "tracking"):
        assert (tmp_path / "f" / f"{k}.png").read_bytes() == (tmp_path / "h" / f"{k}.png").read_bytes()
    assert {"setup", "loop (C++)", "post-processing"} <= set(res.timings)
    assert set(plots.FIGURES) == {"trajectory", "states", "estimation_errors", "control", "tracking"}


def test_cli_run_and_errors(tmp_path, capsys):
    p = tmp_path / "short.toml"
    text = (tse3gnc.scenario.scenario_dir() / "bennu_clear.toml").read_text()
    p.write_text(text.replace("duration_s = 300.0", "duration_s = 5.0"))
    assert (
        cli_main(["run", str(p), "--out", str(tmp_path / "o"), "--seed", "2", "--quiet", "--no-figures"]) == 0
    )
    assert json.loads((tmp_path / "o" / "summary.json").read_text())["seed"] == 2
    capsys.readouterr()
    assert (
        cli_main(["run", str(p), "--out", str(tmp_path / "t"), "--quiet", "--no-figures", "--timings"]) == 0
    )
    printed = capsys.readouterr().out
    for part in (
        "interpreter and imports",
        "loop (C++)",
        "dataset (xarray)",
        "netcdf write",
        "whole command",
    ):
        assert part in printed
    p.write_text(text.replace("mass_kg = 60.0", "mass_kg = -1.0"))
    assert cli_main(["run", str(p), "--quiet"]) == 2
    assert "[spacecraft] mass_kg" in capsys.readouterr().err


def test_console_script_run_exits_fast_with_its_files_and_output(tmp_path):
    # The console script (cli.entry) ends `run` without the interpreter's teardown: its table is printed,
    # its files are complete and its exit code is main()'s, for a run that succeeds and one that fails.
    p = tmp_path / "short.toml"
    text = (tse3gnc.scenario.scenario_dir() / "bennu_clear.toml").read_text()
    p.write_text(text.replace("duration_s = 300.0", "duration_s = 5.0"))
    entry = [sys.executable, "-c", "from tse3gnc.cli import entry; entry()"]
    out = tmp_path / "o"
    done = subprocess.run(
        [*entry, "run", str(p), "--out", str(out), "--quiet"], capture_output=True, text=True
    )
    assert done.returncode == 0, done.stderr
    assert "position within 5 % after" in done.stdout and f"wrote {out}/" in done.stdout
    assert json.loads((out / "summary.json").read_text())["seed"] == 0
    with xr.open_dataset(out / "run.nc") as ds:
        assert ds.sizes["time"] > 10
    assert all((out / f"{k}.png").stat().st_size > 1000 for k in plots.FIGURES)
    p.write_text(text.replace("mass_kg = 60.0", "mass_kg = -1.0"))
    bad = subprocess.run([*entry, "run", str(p), "--quiet"], capture_output=True, text=True)
    assert bad.returncode == 2 and "[spacecraft] mass_kg" in bad.stderr


def test_run_argument_errors():
    with pytest.raises(ValueError, match="'nav'"):
        run("bennu", nav="gps")
    with pytest.raises(ValueError, match="'seed'"):
        run("bennu", seed=-1)


def test_binding_config_errors_name_the_key():
    cfg = sim_config(Scenario.load("bennu"))
    x0 = cfg.x0
    x0.R = np.eye(3) * 2.0
    cfg.x0 = x0
    with pytest.raises(ValueError, match=r"config\.x0\.R: expected a rotation matrix"):
        tse3gnc._core.sim.ClosedLoop(cfg)
    cfg = sim_config(Scenario.load("bennu"))
    sigma = np.ones(12)
    sigma[5] = 0.0
    cfg.P0_sigma = sigma
    with pytest.raises(ValueError, match=r"config\.P0_sigma\[5\]: expected a number"):
        tse3gnc._core.sim.ClosedLoop(cfg)
    with pytest.raises(TypeError):
        cfg.P0_sigma = np.ones(11)  # the struct's Vec12: a wrong shape cannot even be stored


@pytest.mark.parametrize("baseline", ["ekf", "iekf"])
def test_baseline_filters_run_the_same_loop_consistently(baseline):
    s = short("bennu_clear", 40.0)
    u, e = run(s, seed=5), run(s, seed=5, filter=baseline)
    assert e.summary["filter"] == baseline and u.summary["filter"] == "ukf"
    # Same truth start, same sensors: both filters consistent, estimates close to each other.
    np.testing.assert_array_equal(u.data["meas"][0], e.data["meas"][0])
    assert 10.0 < e.summary["mean_nis"] < 14.0
    assert e.summary["frac_inside_3sigma"] > 0.97
    with pytest.raises(ValueError, match="'filter'"):
        run(s, filter="pf")


def test_srp_disturbs_the_truth_and_bad_srp_is_named():
    base = Scenario.load("bennu_realistic").with_overrides(top={"duration_s": 20.0})
    off = base.with_overrides(srp={"model": "none"})
    a, b = run(base, seed=0, nav="truth"), run(off, seed=0, nav="truth")
    d = np.abs(a.data["true_r"] - b.data["true_r"]).max()
    # ~1e-7 m/s^2 of SRP over 20 s moves the truth by ~1e-5 m: measurable, small, not zero.
    assert 1e-8 < d < 1e-2
    with pytest.raises(ScenarioError, match=r"\[srp\] sun_direction"):
        base.with_overrides(srp={"sun_direction": [0.0, 0.0, 0.0]})

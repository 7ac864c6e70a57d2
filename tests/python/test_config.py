"""The one configuration path (scenario -> C++ ClosedLoopConfig -> ClosedLoop) and the read-through fixes:
C++ range errors named as TOML keys, the shared checks, status and nav enums, the common error frame,
the Euler convention, complex inertia, unit-suffixed overrides, SRP naming."""

from __future__ import annotations

import copy

import numpy as np
import pytest

from tse3gnc import _core, config, guidance, lie
from tse3gnc import control as tcontrol
from tse3gnc import dynamics as tdynamics
from tse3gnc import gravity as tgravity
from tse3gnc.results import summarize
from tse3gnc.run import closed_loop, postprocess, run, sim_config
from tse3gnc.scenario import Scenario, ScenarioError

sim = _core.sim


def short(name: str = "bennu_clear", duration: float = 10.0) -> Scenario:
    return Scenario.load(name).with_overrides(top={"duration_s": duration})


def test_config_is_the_bound_struct_and_copies_are_independent():
    cfg = sim_config(short())
    assert isinstance(cfg, sim.ClosedLoopConfig)
    assert cfg.first_invalid() is None
    assert cfg.nav == sim.Nav.estimate and cfg.filter == sim.FilterType.ukf
    other = copy.copy(cfg)
    other.duration = 1.0
    assert cfg.duration == 10.0
    cfg.duration = -1.0
    assert cfg.first_invalid() == ("duration", -1, "a number (> 0)")


@pytest.mark.parametrize(
    "tables, match",
    [
        (
            {"spacecraft": {"mass_kg": -1.0}},
            r"^\[spacecraft\] mass_kg: expected a number \(> 0\), got -1\.0$",
        ),
        (
            {"sensors": {"sigma_omega_dps": 0.0}},
            r"^\[sensors\] sigma_omega_dps: expected a number \(in \[1e-150",
        ),
        ({"filter": {"sigma0_v_mps": 1e200}}, r"^\[filter\] sigma0_v_mps: expected"),
        (
            {"faults": {"burst_duration_min": -1.0}},
            r"^\[faults\] burst_duration_min: expected a number \(>= 0\)",
        ),
        (
            {"top": {"filter_dt_s": 0.105}},
            r"^filter_dt_s: expected a whole multiple of truth_dt_s, got 0\.105$",
        ),
        ({"control": {"kappa": 0.0}}, r"^\[control\] kappa: expected a number \(> 0\)"),
        ({"initial": {"r_km": [0.1, 0.0, 0.0]}}, r"^\[initial\] r_km: expected a position outside the body"),
    ],
)
def test_cpp_range_errors_name_the_toml_key_as_written(tables, match):
    base = Scenario.load("bennu_clear")
    with pytest.raises(ScenarioError, match=match):
        base.with_overrides(**tables)


def test_with_overrides_accepts_unit_suffixed_spellings():
    s = Scenario.load("bennu_clear")
    t = s.with_overrides(top={"duration_min": 0.5})  # replaces duration_s (was: "give one of ... not both")
    assert t.top.duration_s == 30.0
    g = s.with_overrides(guidance={"point_km": [-1.5, 1.0, 0.5]})
    np.testing.assert_allclose(g.guidance.point_m, [-1500.0, 1000.0, 500.0])


def test_one_rotation_check_and_tolerance():
    assert lie.ROTATION_TOL == 1e-6
    cfg = sim_config(short())
    for eps, ok in ((4e-7, True), (2e-6, False)):  # R^T R - I is about 2 eps
        R = np.eye(3)
        R[0, 0] += eps
        x0 = cfg.x0
        x0.R = R
        cfg.x0 = x0
        assert (cfg.first_invalid() is None) == ok
        # The same tolerance in the bindings' argument check.
        if ok:
            lie.so3_log(R)
        else:
            with pytest.raises(ValueError, match="rotation"):
                lie.so3_log(R)


def test_one_inertia_check():
    d = _core.dynamics
    assert d.check_body(60.0, [4.97, 6.16, 8.37]) is None
    msg = d.check_body(60.0, [1.0, 2.0, 8.37])
    assert "triangle inequality" in msg
    with pytest.raises(ValueError, match="triangle inequality"):
        d.RigidBody(60.0, [1.0, 2.0, 8.37])
    with pytest.raises(ScenarioError, match=r"\[spacecraft\] inertia_kgm2: .*triangle inequality"):
        Scenario.load("bennu_clear").with_overrides(spacecraft={"inertia_kgm2": [1.0, 2.0, 8.37]})


def test_rate_ratio_is_one_function():
    f = sim.truth_steps_per_filter_step
    assert f(0.1, 0.01) == 10 and f(0.1 * (1 + 5e-10), 0.01) == 10 and f(0.1 * (1 + 5e-9), 0.01) == 0
    with pytest.raises(ScenarioError, match="whole multiple"):
        Scenario.load("bennu_clear").with_overrides(top={"filter_dt_s": 0.1 * (1 + 5e-9)})


def test_status_codes_come_from_the_enum():
    assert {s.name for s in sim.Status.__members__.values()} >= {"ok", "gated", "rejected"}
    from tse3gnc import results

    assert results._STATUS_GATED == int(sim.Status.gated)
    data = {
        "t": np.arange(3.0),
        "meas": np.zeros((3, 12)),
        "filter_status": np.full(3, int(sim.Status.gated)),
    }
    assert results._fault_flags(data)["updates_gated"] == 3


def test_nav_ukf_is_an_alias_of_estimate():
    s = short()
    assert s.filter.nav == "estimate"
    assert s.with_overrides(filter={"nav": "ukf"}).filter.nav == "estimate"
    a, b = run(s, seed=1, nav="ukf"), run(s, seed=1, nav="estimate")
    assert a.summary["nav"] == b.summary["nav"] == "estimate"
    np.testing.assert_array_equal(a.data["est_r"], b.data["est_r"])


def test_every_filter_records_its_error_in_the_common_frame():
    s = short(duration=5.0)
    for name in ("ukf", "ekf", "iekf"):
        d = run(s, seed=2, filter=name).data
        # Independent reference: [log(g_hat^-1 g); V - V_hat] from the recorded states.
        g = np.zeros((len(d["t"]), 4, 4))
        g[:, :3, :3], g[:, :3, 3], g[:, 3, 3] = d["true_R"], d["true_r"], 1.0
        gh = np.zeros_like(g)
        gh[:, :3, :3], gh[:, :3, 3], gh[:, 3, 3] = d["est_R"], d["est_r"], 1.0
        xi = lie.se3_log(np.linalg.inv(gh) @ g)
        ref = np.concatenate([xi, d["true_omega"] - d["est_omega"], d["true_v"] - d["est_v"]], axis=1)
        np.testing.assert_allclose(d["err"], ref, atol=1e-9 * (1 + np.abs(ref).max()))
        same = np.allclose(d["err_filter"], d["err"], rtol=0, atol=1e-12)
        assert same == (name != "iekf")  # the invariant EKF's own coordinates differ


def test_zero_nominal_c20_disperses_without_0_over_0():
    s = short().with_overrides(gravity={"from_ellipsoid": False, "c20": 0.0, "c22": 0.005, "r_ref_m": 282.5})
    cfg = config.with_truth(sim_config(s), c20=0.0 * 1.05, c22=0.005 * 1.05, mu=5.2 * 0.99)
    f = cfg.truth_field
    assert f.c20 == 0.0 and f.c22 == pytest.approx(0.00525) and f.mu == pytest.approx(5.148)
    assert cfg.field.c20 == 0.0 and cfg.field.mu == 5.2  # the nominal is untouched
    data = closed_loop(cfg)
    assert np.all(np.isfinite(data["true_r"]))


def test_euler_convention_is_the_guidance_one():
    ang = [20.0, -35.0, 50.0]
    s = short().with_overrides(initial={"rotation_vector_deg": None, "euler_xyz_deg": ang})
    R = sim_config(s).x0.R
    np.testing.assert_allclose(R, guidance.rotation_from_euler(np.radians(ang), "xyz"), atol=1e-15)
    Rotation = pytest.importorskip("scipy.spatial.transform").Rotation
    np.testing.assert_allclose(R, Rotation.from_euler("xyz", np.radians(ang)).as_matrix(), atol=1e-14)


def test_complex_inertia_is_refused_not_truncated():
    J = np.array([4.97 + 1e-3j, 6.16, 8.37])
    with pytest.raises(TypeError, match="real numbers"):
        tcontrol.TrackingController(60.0, J, (1.0, 1.0), (1.0, 0.1), 0.001, (1.2, 1.1, 1.0))
    with pytest.raises(TypeError, match="real numbers"):
        tdynamics.RigidBody(60.0, J)
    with pytest.raises(TypeError, match="real numbers"):
        sim.ClosedLoopConfig().set_body(60.0, J)
    with pytest.raises(ScenarioError, match=r"\[spacecraft\] inertia_kgm2: expected a list"):
        Scenario.load("bennu_clear").with_overrides(spacecraft={"inertia_kgm2": list(J)})


def test_srp_model_is_called_plates_everywhere():
    s = Scenario.load("bennu_realistic").with_overrides(top={"duration_s": 1.0})
    assert s.srp.model == "plates"
    assert isinstance(sim_config(s).srp, tgravity.SrpPlates)
    old = s.with_overrides(srp={"model": "box"})  # the former name is still read
    assert isinstance(sim_config(old).srp, tgravity.SrpPlates)


def test_postprocess_is_public_and_closed_loop_matches_run():
    s = short(duration=3.0)
    res = run(s, seed=4)
    data = closed_loop(sim_config(s, seed=4))
    np.testing.assert_array_equal(res.data["est_r"], data["est_r"])
    assert summarize(data, s.name, 4, "estimate")["pos_err0_m"] == res.summary["pos_err0_m"]
    assert callable(postprocess)

"""Fault injection in the Bennu closed loop (issue 8, item 4): properties that must hold, not exact numbers.

For each fault: the filter stays consistent, or the fault is flagged (gated updates, NIS far above its
expectation, repeated measurements). The measured table is docs/faults.md (scripts/fault_report.py).
Runs are 150 s of scenarios/bennu_clear.toml (0.4 s each in C++), fault windows at [60, 80) s.
"""

from __future__ import annotations

from functools import cache
from pathlib import Path
from typing import Any

import numpy as np
import pytest

import tse3gnc
from tse3gnc import Scenario

SCENARIO = Path(__file__).resolve().parents[2] / "scenarios" / "bennu_clear.toml"
GATE = 0.9999
T0, LEN = 60.0, 20.0
DOF = 12
SEEDS = (0, 1)


@cache
def _run(key: str, seed: int) -> Any:
    overrides = eval(key)  # noqa: S307  (our own literal dicts, made hashable for the cache)
    base = Scenario.load(SCENARIO).with_overrides(top={"duration_s": 150.0})
    return tse3gnc.run(base.with_overrides(**overrides) if overrides else base, seed=seed)


def run(overrides: dict[str, Any], seed: int) -> Any:
    return _run(repr(overrides), seed)


def window(res: Any, t0: float = T0, t1: float = T0 + LEN) -> np.ndarray:
    t = res.data["t"]
    return (t >= t0) & (t < t1)


def consistent(s: dict[str, Any]) -> bool:
    # Nominal runs give frac ~0.999 and mean NEES ~7-10 (the attitude error is not Gaussian at 28 deg noise);
    # a filter that trusts wrong data gives NEES in the hundreds or more.
    return s["frac_inside_3sigma"] >= 0.98 and s["mean_nees"] <= 2.0 * DOF


@pytest.mark.parametrize("seed", SEEDS)
def test_nominal_is_consistent_and_gate_rarely_fires(seed: int) -> None:
    s = run({}, seed).summary
    assert s["termination"] == "completed" and consistent(s)
    g = run({"filter": {"gate_probability": GATE}}, seed).summary
    assert consistent(g)
    # 1500 updates at a 1e-4 false-alarm rate: a handful at most.
    assert g["updates_gated"] <= 5
    assert s["updates_gated"] == 0 and s["meas_repeated"] == 0 and s["meas_dropped"] == 0


@pytest.mark.parametrize("seed", SEEDS)
def test_dropouts_keep_the_filter_consistent(seed: int) -> None:
    s = run({"faults": {"dropout_probability": 0.1}}, seed).summary
    n = 1501
    assert 0.05 * n < s["meas_dropped"] < 0.15 * n  # the fault happened (and is reported)
    assert consistent(s)
    nominal = run({}, seed).summary
    assert s["pos_err_late_rms_m"] < 1.5 * nominal["pos_err_late_rms_m"] + 10.0


@pytest.mark.parametrize("seed", SEEDS)
def test_outliers_are_gated_and_the_filter_stays_consistent(seed: int) -> None:
    f = {"outlier_probability": 0.01, "outlier_sigma": 20.0}
    gated = run({"faults": f, "filter": {"gate_probability": GATE}}, seed)
    s = gated.summary
    # ~15 outliers expected in 1500 updates; a 20-sigma outlier has NIS ~ 400 * 12 >> the gate (42.6).
    assert 5 <= s["updates_gated"] <= 40
    assert consistent(s)
    # Without the gate the same outliers enter the filter: it is visibly worse (or, at least, flagged by NIS).
    s0 = run({"faults": f}, seed).summary
    assert s0["updates_gated"] == 0
    assert s0["mean_nees"] > s["mean_nees"] and s0["mean_nis"] > 2 * DOF


@pytest.mark.parametrize("seed", SEEDS)
def test_noise_burst_is_gated_or_flagged_by_nis(seed: int) -> None:
    f = {"burst_start_s": T0, "burst_duration_s": LEN, "burst_factor": 10.0}
    on = run({"faults": f, "filter": {"gate_probability": GATE}}, seed)
    w = window(on)
    status = on.data["filter_status"]
    # With the gate nearly every burst measurement is rejected (NIS ~ 100 * 12); the filter stays consistent.
    assert np.mean(status[w] == 4) > 0.5
    # Consistent, or the loop flagged a gate lock-out and re-initialised (which, from a 10x-noisy measurement,
    # is not consistent in the window: see docs/faults.md); either way it recovers after the burst.
    assert consistent(on.summary) or on.summary.get("gate_recoveries", 0) > 0
    assert np.nanmean(on.data["nees"][on.data["t"] >= 130.0]) < 2 * DOF
    # Without it the filter takes them in and is inconsistent in the window, but the NIS flags the burst.
    off = run({"faults": f}, seed)
    assert np.nanmean(off.data["nis"][w]) > 10 * DOF
    assert np.nanmean(off.data["nees"][w]) > 5 * DOF  # inconsistent in the window: the filter assumes R
    after = off.data["t"] >= 130.0
    assert np.nanmean(off.data["nees"][after]) < 2 * DOF  # and it recovers


@pytest.mark.parametrize("seed", SEEDS)
def test_stuck_sensor_is_flagged_and_skipped(seed: int) -> None:
    # A NIS gate alone cannot see a stuck sensor (its frozen output is self-consistent: measured before the
    # closed loop learned to skip stale measurements, NIS ~5 with NEES ~2e4). The loop now flags a
    # measurement bit-identical to the previous one as stale and does not use it.
    f = {"stuck_start_s": T0, "stuck_duration_s": LEN}
    res = run({"faults": f}, seed)
    w = window(res)
    flagged = res.summary["meas_repeated"] + res.summary.get("stale_rejected", 0)
    assert flagged >= int(w.sum()) - 1  # flagged
    assert np.mean(np.isnan(res.data["nis"][w])) > 0.9  # and not used (no update, no NIS)
    assert np.nanmean(res.data["nees"][w]) < 5 * DOF  # the filter coasts on its prediction
    after = res.data["t"] >= 130.0
    assert np.nanmean(res.data["nees"][after]) < 2 * DOF


@pytest.mark.parametrize("seed", SEEDS)
def test_stuck_sensor_with_gate_recovers(seed: int) -> None:
    # Before the stale-measurement check this case locked the gate out for good (every live measurement
    # gated after the stuck window, the spacecraft drifting km away): see docs/faults.md.
    f = {"stuck_start_s": T0, "stuck_duration_s": LEN}
    res = run({"faults": f, "filter": {"gate_probability": GATE}}, seed)
    after = res.data["t"] >= 130.0
    assert np.nanmean(res.data["nees"][after]) < 2 * DOF
    assert res.summary["updates_gated"] < 100


@pytest.mark.parametrize("seed", SEEDS)
def test_actuator_saturation_holds_limits_and_filter_stays_consistent(seed: int) -> None:
    fmax, mmax = 500.0, 2.0
    res = run({"control": {"max_force_N": fmax, "max_torque_Nm": mmax}}, seed)
    u = res.data["u"]
    assert np.all(np.linalg.norm(u[:, 3:6], axis=1) <= fmax * (1 + 1e-12))
    assert np.all(np.linalg.norm(u[:, 0:3], axis=1) <= mmax * (1 + 1e-12))
    nominal = run({}, seed).summary
    assert nominal["peak_force_N"] > fmax  # the limit binds
    assert consistent(res.summary)  # the filter is told the applied (saturated) wrench
    assert res.summary["termination"] == "completed"

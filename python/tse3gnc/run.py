"""Run a scenario: the whole closed loop runs in C++ in one call (chunked only to drive a progress bar)."""

from __future__ import annotations

import time
from typing import Any

import numpy as np

from . import _core
from .config import FILTERS, NAV, nav_name
from .optical import Setup, run_summary
from .results import STATS_AFTER_S, Result, summarize
from .scenario import Scenario

__all__ = ["FILTERS", "NAV", "closed_loop", "make_loop", "postprocess", "run", "sim_config"]


def sim_config(scenario: Scenario, seed: int = 0, nav: str | None = None, filter: str | None = None) -> Any:
    """The C++ closed-loop configuration of a scenario (tse3gnc._core.sim.ClosedLoopConfig, sim/config.hpp);
    for a scenario with an [optical] table, a tse3gnc.optical.Setup (it and the OpticalConfig).

    nav: "estimate" (or its former name "ukf") or "truth"; filter: "ukf", "ekf" or "iekf"; None takes the
    scenario's [filter] nav and type. The result is a mutable C++ struct (copy.copy makes an independent one).
    """
    return scenario.sim_config(seed=seed, nav=nav, filter=filter)


def make_loop(config: Any) -> Any:
    """The C++ loop of a configuration: ClosedLoop(ClosedLoopConfig), or OpticalClosedLoop of an
    optical.Setup (a scenario with an [optical] table)."""
    if isinstance(config, Setup):
        return _core.sim.OpticalClosedLoop(config.config, config.optical)
    return _core.sim.ClosedLoop(config)


def closed_loop(config: Any) -> dict[str, np.ndarray]:
    """Run one configuration to its end and return its post-processed arrays (see postprocess)."""
    loop = make_loop(config)
    loop.advance(loop.steps_total)
    return postprocess(loop.results(), config, loop)


def postprocess(raw: dict[str, Any], config: Any, loop: Any = None) -> dict[str, np.ndarray]:
    """The record of a ClosedLoop (its results()) as numpy arrays, with the positions in the body frame B,
    the measurement split by block, the run's constants and, for an orbit (loop given), the orbit."""
    optical = isinstance(config, Setup)
    config = config.config if optical else config
    data: dict[str, Any] = {k: np.asarray(v) for k, v in raw.items() if k != "termination"}
    t = data["t"]
    w = float(config.spin_rate)
    c, s = np.cos(w * t), np.sin(w * t)
    # r_B = R_NB(t)^T r_N, R_NB(t) = exp(w t e_z^)
    for who in ("true", "est", "ref"):
        r = data[f"{who}_r"]
        data[f"{who}_r_body"] = np.stack(
            [c * r[:, 0] + s * r[:, 1], -s * r[:, 0] + c * r[:, 1], r[:, 2]], axis=1
        )
    if optical:  # no full-state measurement: "nis" is the gyro's (3 dof, every step), the others nis_*
        data["nis"] = data["nis_gyro"]
    else:
        meas = data["meas"]
        data["meas_theta"], data["meas_r"] = meas[:, 0:3], meas[:, 3:6]
        data["meas_omega"], data["meas_v"] = meas[:, 6:9], meas[:, 9:12]
    data["moment"], data["force"] = data["u"][:, 0:3], data["u"][:, 3:6]  # kept in run.nc (time x axis)
    data["mass"] = np.asarray(config.body.mass)
    data["semi_axes"] = np.asarray(config.surface_semi_axes, dtype=float)
    orbit = isinstance(config.guidance, _core.control.Orbit)
    data["mode"] = np.asarray("orbit" if orbit else "hover")
    data["wall_s"] = np.asarray(float(raw["wall_s"]))
    data["termination"] = np.asarray(raw["termination"].name)
    data["collided"] = np.asarray(bool(raw["collided"]))
    data["stale_rejected"] = np.asarray(int(raw.get("stale_rejected", 0)))
    data["gate_recoveries"] = np.asarray(int(raw.get("gate_recoveries", 0)))
    if orbit and loop is not None:
        data["orbit_N"] = np.asarray(loop.reference_orbit())
    return data


def run(
    scenario: Scenario | str,
    seed: int = 0,
    nav: str | None = None,
    progress: bool = False,
    filter: str | None = None,
) -> Result:
    """Run a scenario end to end and return its Result (dataset, summary, raw arrays).

    nav: "estimate" (guidance and control use the filter's estimate; "ukf" is accepted, its former name) or
    "truth" (the controller sees the true state, to separate control from estimation); None takes the
    scenario's [filter] nav. filter: "ukf" (the paper's UKF on TSE(3)), "ekf" (the Lie-group EKF baseline)
    or "iekf" (the invariant EKF baseline); None takes the scenario's [filter] type.
    """
    if isinstance(scenario, str):
        scenario = Scenario.load(scenario)
    if nav is not None and nav not in NAV:
        raise ValueError(f"argument 'nav' must be 'estimate' (or 'ukf') or 'truth', got {nav!r}")
    if isinstance(seed, bool) or not isinstance(seed, int | np.integer) or seed < 0:
        raise ValueError(f"argument 'seed' must be a non-negative integer, got {seed!r}")
    if filter is not None and filter not in FILTERS:
        raise ValueError(f"argument 'filter' must be one of {', '.join(FILTERS)}, got {filter!r}")
    t0, c0 = time.perf_counter(), time.thread_time()
    cfg = sim_config(scenario, seed=int(seed), nav=nav, filter=filter)
    loop = make_loop(cfg)
    t1, c1 = time.perf_counter(), time.thread_time()
    total = loop.steps_total
    if progress and total > 0:
        from tqdm import tqdm

        chunk = max(1, total // 50)
        with tqdm(total=total, unit="step", desc=scenario.name, leave=False) as bar:
            while not loop.done:
                bar.update(loop.advance(chunk))
    else:
        loop.advance(total)
    t2, c2 = time.perf_counter(), time.thread_time()
    data = postprocess(loop.results(), cfg, loop)
    summary = summarize(data, scenario.name, int(seed), nav_name(nav or scenario.filter.nav))
    summary["filter"] = (cfg.config if isinstance(cfg, Setup) else cfg).filter.name
    if isinstance(cfg, Setup):
        summary["optical"] = run_summary(data, min(STATS_AFTER_S, 0.5 * float(data["t"][-1])))
    res = Result(data=data, summary=summary, scenario=scenario)
    res.timings.update(
        {
            "setup": (t1 - t0, c1 - c0),
            "loop (C++)": (t2 - t1, c2 - c1),
            "post-processing": (time.perf_counter() - t2, time.thread_time() - c2),
        }
    )
    return res

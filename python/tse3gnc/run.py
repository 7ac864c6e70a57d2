"""Run a scenario: the whole closed loop runs in C++ in one call (chunked only to drive a progress bar)."""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from . import _core
from .results import Result, summarize
from .scenario import Scenario

__all__ = ["run", "sim_config", "postprocess", "rotation_from_rotvec", "rotation_from_euler_xyz"]


#: The navigation filters of the closed loop and their C++ loop classes (tse3gnc._core.sim).
FILTERS = {"ukf": "ClosedLoop", "ekf": "ClosedLoopEkf", "iekf": "ClosedLoopIekf"}


def rotation_from_rotvec(theta: np.ndarray) -> np.ndarray:
    """R = exp(Theta^) (Eq. 8), Theta = angle * axis (Eq. 5)."""
    theta = np.asarray(theta, dtype=float)
    t = float(np.linalg.norm(theta))
    K = np.array([[0, -theta[2], theta[1]], [theta[2], 0, -theta[0]], [-theta[1], theta[0], 0]])
    if t < 1e-12:
        return np.eye(3) + K
    return np.eye(3) + math.sin(t) / t * K + (1 - math.cos(t)) / t**2 * (K @ K)


def rotation_from_euler_xyz(angles: np.ndarray) -> np.ndarray:
    """R = Rx(a) Ry(b) Rz(c): intrinsic x-y-z sequence (the authors' code's reading of Theta)."""
    a, b, c = np.asarray(angles, dtype=float)

    def rx(x: float) -> np.ndarray:
        return np.array([[1, 0, 0], [0, math.cos(x), -math.sin(x)], [0, math.sin(x), math.cos(x)]])

    def ry(x: float) -> np.ndarray:
        return np.array([[math.cos(x), 0, math.sin(x)], [0, 1, 0], [-math.sin(x), 0, math.cos(x)]])

    def rz(x: float) -> np.ndarray:
        return np.array([[math.cos(x), -math.sin(x), 0], [math.sin(x), math.cos(x), 0], [0, 0, 1]])

    return rx(a) @ ry(b) @ rz(c)


def _attitude(table: dict[str, Any]) -> np.ndarray:
    if table.get("rotation_vector_rad") is not None:
        return rotation_from_rotvec(table["rotation_vector_rad"])
    return rotation_from_euler_xyz(table["euler_xyz_rad"])


def _sigmas(table: dict[str, Any], prefix: str = "sigma_") -> np.ndarray:
    s = [
        table[f"{prefix}theta_rad"],
        table[f"{prefix}r_m"],
        table[f"{prefix}omega_rps"],
        table[f"{prefix}v_mps"],
    ]
    return np.repeat(np.asarray(s, dtype=float), 3)


def _gravity(cfg: dict[str, Any], source: str = "<dict>") -> dict[str, Any]:
    g, body = cfg["gravity"], cfg["body"]
    a, b, c = (float(x) for x in body["semi_axes_m"])
    out: dict[str, Any] = {"model": g["model"], "mu": float(body["mu"]), "a": a, "b": b, "c": c}
    if g["model"] == "degree2":
        if g["from_ellipsoid"]:
            out.update(
                c20=(2 * c * c - a * a - b * b) / (10 * a * a), c22=(a * a - b * b) / (20 * a * a), r_ref=a
            )
        else:
            out.update(c20=float(g["c20"]), c22=float(g["c22"]), r_ref=float(g["r_ref_m"]))
    if g.get("file"):
        # Data files are relative to the scenario file's folder (or absolute).
        from pathlib import Path

        path = Path(g["file"])
        if not path.is_absolute() and source != "<dict>":
            path = Path(source).resolve().parent / path
        out["file"] = str(path)
    return out


def sim_config(
    scenario: Scenario, seed: int = 0, nav: str | None = None, filter: str | None = None
) -> dict[str, Any]:
    """The flat SI dictionary the C++ closed loop takes (see bindings/sim.cpp)."""
    cfg = scenario.config
    R0 = _attitude(cfg["initial"])
    r0 = np.asarray(cfg["initial"]["r_m"], dtype=float)
    mu = float(cfg["body"]["mu"])
    if cfg["initial"]["v_mps"] is not None:
        v0_N = np.asarray(cfg["initial"]["v_mps"], dtype=float)
    else:
        v0_N = math.sqrt(mu / float(np.linalg.norm(r0))) * np.asarray(
            cfg["initial"]["v_circular_factor"], dtype=float
        )
    gd, ctl, flt, sen, pn = (
        cfg["guidance"],
        cfg["control"],
        cfg["filter"],
        cfg["sensors"],
        cfg["process_noise"],
    )
    faults = cfg["faults"]
    grav = _gravity(cfg, scenario.source)
    out: dict[str, Any] = {
        "seed": int(seed),
        "duration": float(cfg["duration_s"]),
        "truth_dt": float(cfg["truth_dt_s"]),
        "filter_dt": float(cfg["filter_dt_s"]),
        "stop_on_collision": cfg["on_collision"] == "stop",
        "mass": float(cfg["spacecraft"]["mass_kg"]),
        "inertia": np.asarray(cfg["spacecraft"]["inertia_kgm2"], dtype=float),
        "gravity": grav,
        "spin_rate": float(cfg["body"]["spin_rate_rps"]),
        "R0": R0,
        "r0": r0,
        "omega0": np.asarray(cfg["initial"]["omega_rps"], dtype=float),
        "v0": R0.T @ v0_N,  # the table's v0 is inertial; the state keeps v in S
        "nav": nav or flt["nav"],
        "filter": filter or flt["type"],
        "alpha": float(flt["alpha"]),
        "method": flt["method"],
        "substeps": int(flt["substeps"]),
        "gate_probability": float(flt["gate_probability"] or 0.0),
        "reject_stale": bool(flt["reject_stale"]),
        "gate_recovery_after": int(flt["gate_recovery_after"]),
        "P0_sigma": _sigmas(flt, "sigma0_"),
        "Q_sigma": _sigmas(pn),
        "truth_process_noise": bool(pn["truth"]),
        "measurement": sen["model"],
        "R_sigma": _sigmas(sen),
        "bias": np.asarray(sen["bias"], dtype=float),
        "dropout_probability": float(faults["dropout_probability"]),
        "outlier_probability": float(faults["outlier_probability"]),
        "outlier_sigma": float(faults["outlier_sigma"]),
        "stuck_start": float(faults["stuck_start_s"]) if faults["stuck_start_s"] is not None else -1.0,
        "stuck_duration": float(faults["stuck_duration_s"]),
        "burst_start": float(faults["burst_start_s"]) if faults["burst_start_s"] is not None else -1.0,
        "burst_duration": float(faults["burst_duration_s"]),
        "burst_factor": float(faults["burst_factor"]),
        "guidance_mode": gd["mode"],
        "R_ref": _attitude(gd),
        "hover_point": np.asarray(gd["point_m"] if gd["point_m"] is not None else np.zeros(3), dtype=float),
        "hover_frame": gd["frame"],
        "orbit": [
            float(gd["a_m"] or 0.0),
            float(gd["e"]),
            float(gd["i_rad"]),
            float(gd["raan_rad"]),
            float(gd["argp_rad"]),
            float(gd["m0_rad"]),
        ],
        "orbit_samples": int(gd["samples"]),
        "orbit_selection": gd["selection"],
        "gains": [float(ctl[k]) for k in ("k11", "k12", "k21", "k22", "kappa")],
        "morse_a": np.asarray(ctl["a"], dtype=float),
        "control_frame": ctl["frame"],
        "gravity_compensation": bool(ctl["gravity_compensation"]),
        "feedforward": bool(ctl["feedforward"]),
        "max_force": float(ctl["max_force_N"]) if ctl["max_force_N"] is not None else math.inf,
        "max_torque": float(ctl["max_torque_Nm"]) if ctl["max_torque_Nm"] is not None else math.inf,
        "saturation": ctl["saturation"],
    }
    srp = cfg["srp"]
    if srp["model"] != "none":
        out.update(
            srp_model=srp["model"],
            srp_area=float(srp["area_m2"]),
            srp_cr=float(srp["cr"]),
            srp_size=np.asarray(srp["size_m"] if srp["size_m"] is not None else np.ones(3), dtype=float),
            srp_specular=float(srp["specular"]),
            srp_diffuse=float(srp["diffuse"]),
            sun_direction=np.asarray(srp["sun_direction"], dtype=float),
            sun_distance=float(srp["distance_au"]) * 1.495978707e11,
        )
    return out


def postprocess(raw: dict[str, Any], cfg: dict[str, Any]) -> dict[str, np.ndarray]:
    """The closed loop's raw record with the derived arrays run() and campaigns use (body-frame positions,
    measurement parts, configuration scalars)."""
    data: dict[str, Any] = {k: np.asarray(v) for k, v in raw.items()}
    t = data["t"]
    w = cfg["spin_rate"]
    c, s = np.cos(w * t), np.sin(w * t)
    # r_B = R_NB(t)^T r_N, R_NB(t) = exp(w t e_z^)
    for who in ("true", "est", "ref"):
        r = data[f"{who}_r"]
        data[f"{who}_r_body"] = np.stack(
            [c * r[:, 0] + s * r[:, 1], -s * r[:, 0] + c * r[:, 1], r[:, 2]], axis=1
        )
    meas = data["meas"]
    data["meas_theta"], data["meas_r"] = meas[:, 0:3], meas[:, 3:6]
    data["meas_omega"], data["meas_v"] = meas[:, 6:9], meas[:, 9:12]
    data["moment"], data["force"] = data["u"][:, 0:3], data["u"][:, 3:6]  # kept in run.nc (time x axis)
    data["mass"] = np.asarray(cfg["mass"])
    data["semi_axes"] = np.asarray([cfg["gravity"]["a"], cfg["gravity"]["b"], cfg["gravity"]["c"]])
    data["mode"] = np.asarray(cfg["guidance_mode"])
    data["wall_s"] = np.asarray(float(raw["wall_s"]))
    data["termination"] = np.asarray(str(raw["termination"]))
    data["collided"] = np.asarray(bool(raw["collided"]))
    data["stale_rejected"] = np.asarray(int(raw["stale_rejected"]))
    data["gate_recoveries"] = np.asarray(int(raw["gate_recoveries"]))
    return data


def run(
    scenario: Scenario | str,
    seed: int = 0,
    nav: str | None = None,
    progress: bool = False,
    filter: str | None = None,
) -> Result:
    """Run a scenario end to end and return its Result (dataset, summary, raw arrays).

    nav: "ukf" (the filter estimates the state the controller uses) or "truth" (the controller sees the
    true state, to separate control from estimation); None takes the scenario's [filter] nav.
    filter: "ukf" (the paper's UKF on TSE(3)), "ekf" (the Lie-group EKF baseline) or "iekf" (the invariant
    EKF baseline); None takes the scenario's [filter] type.
    """
    if isinstance(scenario, str):
        scenario = Scenario.load(scenario)
    if nav is not None and nav not in ("ukf", "truth"):
        raise ValueError(f"argument 'nav' must be 'ukf' or 'truth', got {nav!r}")
    if isinstance(seed, bool) or not isinstance(seed, int | np.integer) or seed < 0:
        raise ValueError(f"argument 'seed' must be a non-negative integer, got {seed!r}")
    if filter is not None and filter not in FILTERS:
        raise ValueError(f"argument 'filter' must be one of {', '.join(FILTERS)}, got {filter!r}")
    cfg = sim_config(scenario, seed=int(seed), nav=nav, filter=filter)
    loop = getattr(_core.sim, FILTERS[cfg["filter"]])(cfg)
    total = loop.steps_total
    if progress and total > 0:
        from tqdm import tqdm

        chunk = max(1, total // 50)
        with tqdm(total=total, unit="step", desc=scenario.name, leave=False) as bar:
            while not loop.done:
                bar.update(loop.advance(chunk))
    else:
        loop.advance(total)
    raw = loop.results()
    data = postprocess(raw, cfg)
    if cfg["guidance_mode"] == "orbit":
        data["orbit_N"] = np.asarray(loop.reference_orbit())
    summary = summarize(data, scenario.name, int(seed), cfg["nav"])
    summary["filter"] = cfg["filter"]
    return Result(data=data, summary=summary, scenario=scenario)

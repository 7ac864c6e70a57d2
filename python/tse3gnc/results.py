"""Results of a closed-loop run: an xarray Dataset with units, a summary, and files on disk.

The summary keys (scripts rely on them) are listed in ``SUMMARY_KEYS``; convergence times are the first
time after which an error stays below its threshold until the end of the run (``None`` if never).
"""

from __future__ import annotations

import json
import math
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from . import _core
from .lie import rotation_angle

__all__ = ["Result", "SUMMARY_KEYS", "rotation_angle", "settle_time", "summarize", "to_dataset"]

SUMMARY_KEYS = (
    "scenario",
    "seed",
    "nav",
    "pos_err0_m",
    "t_pos_5pct_s",
    "t_pos_1pct_s",
    "t_att_5deg_s",
    "t_att_1deg_s",
    "pos_err_late_rms_m",
    "att_err_late_rms_deg",
    "frac_inside_3sigma",
    "mean_nis",
    "mean_nees",
    "est_rms",
    "peak_force_N",
    "peak_torque_Nm",
    "delta_v_mps",
    "wall_s",
    "termination",
    "collided",
    "t_collision_s",
    "min_surface_level",
    "updates_gated",
    "meas_dropped",
    "meas_repeated",
)

#: The filter_status code of a gated update (tse3gnc._core.sim.Status, conventions.hpp).
_STATUS_GATED = int(_core.sim.Status.gated)

#: Estimation statistics (3-sigma fraction, RMS, NEES) skip the first seconds of the run.
STATS_AFTER_S = 20.0

_COMPONENTS = [f"{g}_{a}" for g in ("theta", "rho", "omega", "v") for a in "xyz"]


def settle_time(t: np.ndarray, err: np.ndarray, threshold: float) -> float | None:
    """First time after which err stays <= threshold until the end; None if the last sample is above."""
    above = np.nonzero(err > threshold)[0]
    if above.size == 0:
        return float(t[0])
    last = above[-1]
    if last == len(t) - 1:
        return None
    return float(t[last + 1])


def _none_if_nan(x: float) -> float | None:
    return None if x is None or not math.isfinite(x) else float(x)


def summarize(data: dict[str, np.ndarray], scenario: str, seed: int, nav: str) -> dict[str, Any]:
    """The run summary (see SUMMARY_KEYS) from the raw arrays of the closed loop."""
    t = data["t"]
    # Distance to the reference point (hover) or to the reference orbit (closest point), from the C++ loop.
    pos_err = (
        data["track_dist"] if "track_dist" in data else np.linalg.norm(data["true_r"] - data["ref_r"], axis=1)
    )
    att_err = np.degrees(rotation_angle(np.einsum("kji,kjl->kil", data["ref_R"], data["true_R"])))
    e0 = float(pos_err[0])
    late = t >= 0.5 * t[-1]
    after = t >= min(STATS_AFTER_S, 0.5 * t[-1])
    # The filter runs in both nav modes (with nav = truth the controller just does not use it). Its
    # consistency (3-sigma fraction, NIS, NEES) is judged in its own coordinates, where its P lives
    # (err_filter); the estimation RMS in the common frame every filter is recorded in (err), so that filters
    # compare like for like. For the UKF and the EKF the two errors are the same vector.
    err, sig = data["err"], data["sigma"]
    err_f = data.get("err_filter", err)
    frac = float((np.abs(err_f[after]) <= 3.0 * sig[after]).mean())
    nis = data["nis"][np.isfinite(data["nis"])]
    nees = data["nees"][after]
    mean_nis = float(nis.mean()) if nis.size else float("nan")
    mean_nees = float(np.nanmean(nees)) if nees.size else float("nan")
    e_after = err[after]
    est_rms = {
        "theta_deg": float(np.degrees(np.sqrt(np.mean(np.sum(e_after[:, 0:3] ** 2, 1))))),
        "r_m": float(np.sqrt(np.mean(np.sum((data["est_r"][after] - data["true_r"][after]) ** 2, 1)))),
        "omega_dps": float(np.degrees(np.sqrt(np.mean(np.sum(e_after[:, 6:9] ** 2, 1))))),
        "v_mps": float(np.sqrt(np.mean(np.sum(e_after[:, 9:12] ** 2, 1)))),
    }
    u = data["u"]
    force = np.linalg.norm(u[:, 3:6], axis=1)
    torque = np.linalg.norm(u[:, 0:3], axis=1)
    dt = np.diff(t)
    mass = float(data["mass"])
    return {
        "scenario": scenario,
        "seed": int(seed),
        "nav": nav,
        "pos_err0_m": e0,
        "t_pos_5pct_s": settle_time(t, pos_err, 0.05 * e0),
        "t_pos_1pct_s": settle_time(t, pos_err, 0.01 * e0),
        "t_att_5deg_s": settle_time(t, att_err, 5.0),
        "t_att_1deg_s": settle_time(t, att_err, 1.0),
        "pos_err_late_rms_m": float(np.sqrt(np.mean(pos_err[late] ** 2))),
        "att_err_late_rms_deg": float(np.sqrt(np.mean(att_err[late] ** 2))),
        "frac_inside_3sigma": _none_if_nan(frac),
        "mean_nis": _none_if_nan(mean_nis),
        "mean_nees": _none_if_nan(mean_nees),
        "est_rms": est_rms,
        "peak_force_N": float(force.max()),
        "peak_torque_Nm": float(torque.max()),
        "delta_v_mps": float(np.sum(force[:-1] * dt) / mass),
        "wall_s": float(data["wall_s"]),
        "termination": str(data.get("termination", "completed")),
        "collided": bool(data.get("collided", False)),
        "t_collision_s": _first_time(t, data.get("surface_level"), 1.0),
        "stale_rejected": int(data.get("stale_rejected", 0)),
        "gate_recoveries": int(data.get("gate_recoveries", 0)),
        "min_surface_level": _none_if_nan(float(np.min(data["surface_level"])))
        if "surface_level" in data
        else None,
        **_fault_flags(data),
    }


def _fault_flags(data: dict[str, np.ndarray]) -> dict[str, int]:
    """Fault indicators (issue 8): gated updates, missing measurements, and measurements bit-identical to the
    previous one (a real sensor's noise never repeats exactly: a stuck sensor, which a NIS gate cannot
    see)."""
    ok = np.asarray(data.get("meas_ok", np.ones(len(data["t"]), bool)), bool)
    status = np.asarray(data.get("filter_status", np.zeros(len(data["t"]))))
    meas = np.asarray(data.get("meas", np.full((len(data["t"]), 1), np.nan)))  # none in an optical run
    same = np.all(meas[1:] == meas[:-1], axis=1) & ok[1:] & ok[:-1]
    return {
        "updates_gated": int(np.count_nonzero(status == _STATUS_GATED)),
        "meas_dropped": int(np.count_nonzero(~ok)),
        "meas_repeated": int(np.count_nonzero(same)),
    }


def _first_time(t: np.ndarray, level: np.ndarray | None, threshold: float) -> float | None:
    """First sample time with level < threshold (the truth inside the body's ellipsoid), None if never."""
    if level is None:
        return None
    idx = np.nonzero(level < threshold)[0]
    return float(t[idx[0]]) if idx.size else None


def to_dataset(data: dict[str, np.ndarray], attrs: dict[str, Any]) -> Any:
    """The raw arrays as an xarray Dataset with dimensions time, axis (x, y, z), row/col and component."""
    import xarray as xr

    vec = ("time", "axis")
    mat = ("time", "row", "col")
    units = {
        "true_r": "m",
        "est_r": "m",
        "ref_r": "m",
        "true_r_body": "m",
        "est_r_body": "m",
        "ref_r_body": "m",
        "true_v": "m/s",
        "est_v": "m/s",
        "ref_v": "m/s",
        "true_omega": "rad/s",
        "est_omega": "rad/s",
        "true_theta": "rad",
        "est_theta": "rad",
        "ref_theta": "rad",
        "true_R": "1",
        "est_R": "1",
        "ref_R": "1",
        "meas": "mixed: rad, m, rad/s, m/s",
        "err": "mixed: rad, m, rad/s, m/s",
        "err_filter": "mixed: rad, m, rad/s, m/s",
        "sigma": "mixed: rad, m, rad/s, m/s",
        "moment": "N m",
        "force": "N",
        "nis": "1",
        "nees": "1",
        "pos_err": "m",
        "att_err": "deg",
        "track_dist": "m",
        "surface_level": "1",
    }
    desc = {
        "true_r": "true position of the centre of mass in N",
        "est_r": "estimated position in N",
        "ref_r": "reference position in N",
        "true_r_body": "true position in the small-body frame B",
        "est_r_body": "estimated position in B",
        "ref_r_body": "reference position in B",
        "true_v": "true velocity in the spacecraft frame S",
        "est_v": "estimated velocity in S",
        "ref_v": "reference inertial velocity in N",
        "true_omega": "true angular velocity in S",
        "est_omega": "estimated angular velocity in S",
        "true_theta": "rotation vector of the true attitude (S to N)",
        "est_theta": "rotation vector of the estimated attitude",
        "ref_theta": "rotation vector of the reference attitude",
        "meas": "measurement z ([Theta; r; omega; v] for pose, [log(g); V] for se3_log)",
        "err": "estimation error in the common TSE(3) frame of every filter: [log(g_hat^-1 g); V - V_hat]",
        "err_filter": "the error in the filter's own coordinates (its lift), which sigma and nees describe",
        "sigma": "filter standard deviations sqrt(diag P), in the filter's own coordinates (err_filter)",
        "moment": "control moment in S (applied from this sample to the next)",
        "force": "control force in S",
        "nis": "normalised innovation squared of the update at this sample (NaN if none)",
        "nees": "normalised estimation error squared after the update",
        "pos_err": "distance between true and reference positions",
        "att_err": "angle between true and reference attitudes",
        "track_dist": "distance from the true position to the reference point (hover) or orbit (orbit)",
        "surface_level": "(x/a)^2 + (y/b)^2 + (z/c)^2 of the true position in B: < 1 inside the body",
    }
    # the variables built first and the Dataset made once: assigning them one by one aligns and merges at
    # each assignment (5x the cost)
    variables: dict[str, Any] = {}
    for name, arr in data.items():
        if not isinstance(arr, np.ndarray) or arr.ndim == 0 or name == "t" or arr.shape[0] != len(data["t"]):
            continue
        if arr.dtype.kind not in "fiub":
            continue
        if arr.ndim == 1:
            dims: tuple[str, ...] = ("time",)
        elif arr.ndim == 3:
            dims = mat
        elif arr.shape[1] == 3:
            dims = vec
        elif arr.shape[1] == 12:
            dims = ("time", "component")
        else:
            continue
        var = {"units": units[name]} if name in units else {}
        if name in desc:
            var["description"] = desc[name]
        variables[name] = xr.Variable(dims, arr, var)
    coords = {"time": ("time", data["t"], {"units": "s"}), "axis": ["x", "y", "z"], "component": _COMPONENTS}
    ds = xr.Dataset(variables, coords=coords)
    for k, v in attrs.items():
        ds.attrs[k] = v if isinstance(v, str | int | float) else json.dumps(v)
    return ds


@dataclass
class Result:
    """A finished run: ``dataset`` (xarray), ``summary`` (dict), ``data`` (the raw numpy arrays)."""

    data: dict[str, np.ndarray]
    summary: dict[str, Any]
    scenario: Any = None
    _dataset: Any = field(default=None, repr=False)
    #: Seconds (wall, CPU of the calling thread; of its process for a figure) of run() and save()'s parts.
    timings: dict[str, tuple[float, float]] = field(default_factory=dict, repr=False)

    @property
    def dataset(self) -> Any:
        if self._dataset is None:
            attrs = {
                "scenario": self.summary["scenario"],
                "seed": self.summary["seed"],
                "nav": self.summary["nav"],
                "semi_axes_m": [float(x) for x in self.data["semi_axes"]],
                "conventions": "SI; R maps S to N; v, omega in S; tangent order [Theta, rho, omega, v]",
                "summary": self.summary,
            }
            self._dataset = to_dataset(self.data, attrs)
        return self._dataset

    def save(self, out: str | Path, figures: bool = True, figure_workers: int | None = None) -> Path:
        """Write run.nc (NetCDF), summary.json and, unless figures=False, the figures (PNG) into out.

        The figures are drawn in up to `figure_workers` forked processes (tse3gnc.plots.draw_all; default
        2 on a machine with 2 or more cores, 0: in this process) while this one writes run.nc. The seconds
        (wall, CPU) of each part are added to ``timings``.
        """
        out = Path(out)
        out.mkdir(parents=True, exist_ok=True)
        drawing = None
        if figures:
            from . import plots  # plots imports nothing from here: the graph stays one-way

            drawing = plots.draw_all(self, out, figure_workers)
        t, c = time.perf_counter(), time.thread_time()
        (out / "summary.json").write_text(json.dumps(self.summary, indent=2) + "\n")
        ds = self.dataset  # the first one imports xarray (which imports dask)
        t1, c1 = time.perf_counter(), time.thread_time()
        ds.to_netcdf(out / "run.nc", engine="h5netcdf")  # h5netcdf is a dependency (pyproject.toml)
        self.timings["dataset (xarray)"] = (t1 - t, c1 - c)
        self.timings["netcdf write"] = (time.perf_counter() - t1, time.thread_time() - c1)
        if drawing is not None:
            t = time.perf_counter()
            for name, (_, wall, cpu) in drawing.wait().items():
                self.timings[f"figure {name}"] = (wall, cpu)
            self.timings["figures, waited"] = (time.perf_counter() - t, 0.0)
        return out

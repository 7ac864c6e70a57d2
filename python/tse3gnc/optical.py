"""Optical navigation (issue 15): a scenario's ``[optical]`` table (tse3gnc.schema_optical) to the C++
``OpticalConfig`` (tse3gnc._core.sim, sim/optical_closed_loop.hpp), and the run's optical statistics.

The shape is the table's mesh, the ``[gravity]`` polyhedron's, or the ``[body]`` ellipsoid; the landmark map
is generated on it (count and seed: the mission's map, the same in every run) or read from a file; the truth's
map carries the map error, drawn per run from the run's seed. The ranges are checked once, in C++ (the
sensors' and the maps' ``validate()``, ``sim::first_invalid``); ``KEYS`` maps each C++ field of their
messages to the TOML key that the ScenarioError names. Shapes and maps are cached per process (they are
immutable from Python).
"""

from __future__ import annotations

import functools
import re
from dataclasses import dataclass
from typing import Any

import numpy as np

from . import _core
from .config import field_file
from .schema import ScenarioError

__all__ = ["KEYS", "Setup", "build", "check", "nav_field", "run_summary", "toml_key"]

_sen = _core.sensors
_SEED_MIX = 0x9E3779B97F4A7C15  # the truth map's error stream differs from the loop's (same run seed)

#: The C++ field of a message (sensors' validate(), sim::first_invalid, the map) -> the [optical] key.
KEYS = {
    "optical.shape": "shape_file",
    "mesh": "shape_file",
    "optical.landmarks": "landmark_count",
    "landmarks": "landmark_count",
    "landmarks.count": "landmark_count",
    "landmarks.map_sigma_m": "map_sigma_m",
    "optical.sunset_end": "sunset_end_s",
    "camera.fx": "camera_fx_px",
    "camera.fy": "camera_fy_px",
    "camera.cx": "camera_cx_px",
    "camera.width": "camera_width_px",
    "camera.height": "camera_height_px",
    "camera.R_SC": "camera_euler_xyz_rad",
    "camera.t_S": "camera_t_m",
    "camera.sigma_px": "camera_sigma_px",
    "camera.max_emission": "camera_max_emission_rad",
    "camera.max_incidence": "camera_max_incidence_rad",
    "camera.occlusion_tol": "camera_occlusion_tol_m",
    "altimeter.boresight_S": "altimeter_boresight",
    "altimeter.t_S": "altimeter_t_m",
    "altimeter.max_range": "altimeter_max_range_m",
    "altimeter.sigma": "altimeter_sigma_m",
    "star_tracker.R_ST": "tracker_euler_xyz_rad",
    "star_tracker.misalignment": "tracker_misalignment_rad",
    "star_tracker.sigma_cross": "tracker_sigma_cross_rad",
    "star_tracker.sigma_boresight": "tracker_sigma_boresight_rad",
    "gyro.arw": "gyro_arw_rad_rts",
    "gyro.rrw": "gyro_rrw_rps_rts",
    "gyro.initial_bias_sigma": "gyro_bias_sigma_rps",
}
_PERIODS = ("gyro", "tracker", "altimeter", "camera")


@dataclass(frozen=True)
class Setup:
    """One optical run's configuration: the closed loop's (ClosedLoopConfig) and the optical part."""

    config: Any
    optical: Any


def toml_key(field: str, o: dict[str, Any] | None = None) -> str:
    """The canonical [optical] key of a C++ field (``camera.fx`` -> ``camera_fx_px``)."""
    f = re.sub(r"\[\d+\]", "", field).rstrip(",")
    if f.startswith("landmarks") and o is not None and o.get("landmark_file"):
        return "landmark_file"
    if f.startswith("truth_landmarks"):
        return "map_sigma_m"
    if f == "optical.*_every" and o is not None:  # the period that gave a negative step count
        return next((f"{s}_period_s" for s in _PERIODS if o[f"{s}_period_s"] < 0), "gyro_period_s")
    while f and f not in KEYS:
        f = f.rpartition(".")[0]
    return KEYS.get(f, field)


def _fail(o: dict[str, Any], field: str, message: str) -> ScenarioError:
    key = toml_key(field, o)
    raw = o.get("_raw", {}).get(key, (key, None))[0]
    return ScenarioError(f"[optical] {raw}: {message}")


def _cpp(o: dict[str, Any], make: Any, *args: Any, **kw: Any) -> Any:
    """make(*args, **kw), a C++ constructor that validates; its ValueError names the TOML key."""
    try:
        return make(*args, **kw)
    except ValueError as exc:
        msg = str(exc)
        raise _fail(o, msg.split(" ", 1)[0].rstrip(":"), msg) from None


def _path(name: str, source: str) -> str:
    return field_file({"file": name}, source)


@functools.lru_cache(maxsize=8)
def _shape(kind: str, *args: Any) -> Any:
    return _sen.Shape.from_file(args[0]) if kind == "file" else _sen.Shape.ellipsoid(*args)


@functools.lru_cache(maxsize=16)
def _generated(shape_key: tuple[Any, ...], count: int, seed: int) -> Any:
    return _sen.LandmarkMap.generate(_shape(*shape_key), count, seed)


@functools.lru_cache(maxsize=8)
def _read_map(path: str) -> Any:
    return _sen.LandmarkMap.read(path)


def _shape_key(t: dict[str, Any], source: str) -> tuple[Any, ...]:
    o, g = t["optical"], t["gravity"]
    if o["shape_file"]:
        return ("file", _path(o["shape_file"], source))
    if g["model"] == "polyhedron":
        return ("file", field_file(g, source))
    a, b, c = (float(x) for x in t["body"]["semi_axes_m"])
    return ("ellipsoid", a, b, c, int(o["shape_level"]))


def _every(o: dict[str, Any], sensor: str, dt: float) -> int:
    period = float(o[f"{sensor}_period_s"])
    n = round(period / dt)
    if abs(n * dt - period) > 1e-9 * max(abs(period), dt):
        raw = o["_raw"].get(f"{sensor}_period_s", (f"{sensor}_period_s",))[0]
        raise ScenarioError(
            f"[optical] {raw}: expected a whole multiple of filter_dt_s ({dt:g}), got {period:g}"
        )
    return int(n)


def _rotation(angles: Any) -> np.ndarray:
    return np.eye(3) if angles is None else np.asarray(_core.control.rotation_from_euler(angles, "xyz"))


def _kw(o: dict[str, Any], pairs: dict[str, str]) -> dict[str, Any]:
    """The C++ keyword arguments of the keys given (a key left out keeps the C++ default)."""
    return {arg: o[key] for arg, key in pairs.items() if o[key] is not None}


def build(t: dict[str, Any], source: str = "<dict>", seed: int = 0) -> Any:
    """The OpticalConfig of a scenario's parsed tables (Scenario.tables) for the run seed, not yet checked
    by sim::first_invalid (the sensors and maps are checked as they are made)."""
    o = t["optical"]
    oc = _core.sim.OpticalConfig()
    key = _shape_key(t, source)
    try:
        oc.shape = _shape(*key)
    except ValueError as exc:
        raise _fail(o, "mesh", f"{exc}") from None
    if (o["landmark_file"] is None) == (o["landmark_count"] is None):
        raise ScenarioError("[optical] landmark_count or landmark_file: give exactly one")
    if o["landmark_file"] is not None:
        try:
            oc.landmarks = _read_map(_path(o["landmark_file"], source))
        except ValueError as exc:
            raise ScenarioError(f"[optical] {o['_raw']['landmark_file'][0]}: {exc}") from None
    else:
        oc.landmarks = _cpp(o, _generated, key, int(o["landmark_count"]), int(o["landmark_seed"]))
    if float(o["map_sigma_m"]) != 0.0:
        oc.truth_landmarks = _cpp(
            o, oc.landmarks.perturbed, float(o["map_sigma_m"]), (int(seed) ^ _SEED_MIX) % 2**64
        )
    w, h = int(o["camera_width_px"]), int(o["camera_height_px"])
    cx = (w - 1) / 2 if o["camera_cx_px"] is None else o["camera_cx_px"]
    cy = (h - 1) / 2 if o["camera_cy_px"] is None else o["camera_cy_px"]
    cam_kw = _kw(o, {"t_S": "camera_t_m", "max_emission": "camera_max_emission_rad"})
    cam_kw |= _kw(o, {"max_incidence": "camera_max_incidence_rad", "occlusion_tol": "camera_occlusion_tol_m"})
    oc.camera = _cpp(
        o, _sen.Camera, o["camera_fx_px"], o["camera_fy_px"], cx, cy, w, h,
        R_SC=_rotation(o["camera_euler_xyz_rad"]), sigma_px=o["camera_sigma_px"], **cam_kw,
    )  # fmt: skip
    alt_kw = _kw(o, {"boresight_S": "altimeter_boresight", "t_S": "altimeter_t_m"})
    alt_kw |= _kw(o, {"max_range": "altimeter_max_range_m"})
    oc.altimeter = _cpp(o, _sen.Altimeter, sigma=o["altimeter_sigma_m"], **alt_kw)
    oc.star_tracker = _cpp(
        o, _sen.StarTracker, R_ST=_rotation(o["tracker_euler_xyz_rad"]),
        sigma_cross=o["tracker_sigma_cross_rad"], sigma_boresight=o["tracker_sigma_boresight_rad"],
        **_kw(o, {"misalignment": "tracker_misalignment_rad"}),
    )  # fmt: skip
    oc.gyro = _cpp(o, _sen.Gyro, o["gyro_arw_rad_rts"], o["gyro_rrw_rps_rts"], o["gyro_bias_sigma_rps"])
    dt = float(t["filter_dt_s"])
    for s in _PERIODS:
        setattr(oc, f"{s}_every", _every(o, s, dt))
    if o["landmark_gate"] is not None:
        oc.landmark_gate = float(o["landmark_gate"])
    if o["sunset_start_s"] is not None:
        oc.sunset_start = float(o["sunset_start_s"])
    if o["sunset_end_s"] is not None:
        oc.sunset_end = float(o["sunset_end_s"])
    return oc


def check(oc: Any, t: dict[str, Any]) -> None:
    """Raise the ScenarioError naming the [optical] key of the first invalid field (the C++ checks)."""
    bad = oc.first_invalid(float(t["body"]["spin_rate_rps"]))
    if bad is not None:
        raise _fail(t["optical"], bad[0], bad[1])


def nav_field(t: dict[str, Any]) -> Any:
    """The navigation filter's own gravity (Degree2 of [body] mu and the filter_c20, c22, r_ref keys), or
    None when they are not given (the filter then uses [gravity], as the truth)."""
    o = t["optical"]
    given = [o[k] is not None for k in ("filter_c20", "filter_c22", "filter_r_ref_m")]
    if not any(given):
        return None
    if not all(given):
        raise ScenarioError("[optical] filter_c20, filter_c22, filter_r_ref_m: give all three or none")
    mu = float(t["body"]["mu"])
    return _core.dynamics.Degree2(
        mu, float(o["filter_c20"]), float(o["filter_c22"]), float(o["filter_r_ref_m"])
    )


def _per_dof(data: dict[str, np.ndarray], sensor: str) -> float | None:
    nis, dof = np.asarray(data[f"nis_{sensor}"]), np.asarray(data[f"dof_{sensor}"])
    ok = np.isfinite(nis) & np.isfinite(dof)
    return float(nis[ok].sum() / dof[ok].sum()) if ok.any() and dof[ok].sum() > 0 else None


def run_summary(data: dict[str, np.ndarray], after: float) -> dict[str, Any]:
    """The optical statistics of a run: NIS per degree of freedom of each sensor over the run, landmarks
    per image, altimeter returns, the gyro bias error and sigma (RMS over t >= after), the 15-dof NEES."""
    t = np.asarray(data["t"])
    late = t >= after
    seen = np.asarray(data["landmarks_seen"])
    images = np.isfinite(seen)
    rng = np.asarray(data["altimeter_range"])

    def rms(x: np.ndarray) -> float:
        return float(np.sqrt(np.nanmean(np.sum(np.asarray(x)[late] ** 2, axis=1))))

    def stat(x: np.ndarray, f: Any) -> float | None:
        return float(f(x)) if x.size else None

    return {
        "nis_per_dof": {s: _per_dof(data, s) for s in _PERIODS},
        "nees_dof": 15,
        "images": int(images.sum()),
        "landmarks_seen_mean": stat(seen[images], np.mean),
        "landmarks_seen_min": stat(seen[images], np.min),
        "landmarks_seen_max": stat(seen[images], np.max),
        "landmarks_used_mean": stat(np.asarray(data["landmarks_used"])[images], np.mean),
        "altimeter_returns": int(np.isfinite(rng).sum()),
        "bias_err_rms_rps": rms(data["bias_err"]),
        "bias_sigma_rms_rps": rms(data["bias_sigma"]),
        "pos_sigma_rms_m": rms(np.asarray(data["sigma"])[:, 3:6]),
        "max_landmarks_per_image": int(data["max_landmarks_per_image"]),
        "mean_nees_15": float(np.nanmean(np.asarray(data["nees"])[late])) if late.any() else None,
    }

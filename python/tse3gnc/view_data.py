"""The data behind the run view and the figures: a run (in memory or a saved run.nc) as the arrays of
``Result.data``, the body's shape and rotation, the filter's 3-sigma position ellipsoid, display decimation.

A saved run folder holds ``run.nc`` (tse3gnc.results.to_dataset) and ``summary.json``; ``load`` turns either
back into a ``Result`` so that ``tse3gnc view`` and ``tse3gnc plot`` re-draw it without re-running. What a
run.nc does not keep is recovered from what it does, or reported missing:

- the body's rotation angle psi(t) (R_NB = exp(psi e_z^), docs/design.md, frames) from the positions kept in
  both N and B (``true_r``, ``true_r_body``): exact, since one was computed from the other;
- the guidance mode: ``hover`` if the reference point is fixed in B or in N, else ``orbit``;
- the control wrench ``u`` = [M; F] from ``moment`` and ``force`` (time, axis) if the file has them (files
  written before they were stored have no control panel; ``missing`` lists what is absent).
"""

from __future__ import annotations

import json
import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

__all__ = [
    "RunData",
    "load",
    "from_arrays",
    "from_result",
    "body_angle",
    "rot_z",
    "body_shape",
    "scenario_mesh_path",
    "sigma_ellipsoid",
    "stride",
    "frame_indices",
    "save_figures",
]


@dataclass
class RunData:
    """A run for display: ``data`` as in ``Result.data`` (numpy arrays, SI), its ``summary``, the folder it
    came from (or None) and the names of the fields the source did not have."""

    data: dict[str, Any]
    summary: dict[str, Any]
    folder: Path | None = None
    missing: tuple[str, ...] = ()

    def result(self) -> Any:
        """A tse3gnc.results.Result of this run (what tse3gnc.plots takes)."""
        from .results import Result

        return Result(data=self.data, summary=self.summary)


def _infer_mode(data: dict[str, Any]) -> str:
    """hover if the reference point is constant in B or in N (to 1e-9 of its size), else orbit."""
    for key in ("ref_r_body", "ref_r"):
        r = np.asarray(data[key], dtype=float)
        scale = max(float(np.max(np.abs(r))), 1.0)
        if float(np.max(np.ptp(r, axis=0))) <= 1e-9 * scale:
            return "hover"
    return "orbit"


def _complete(data: dict[str, Any]) -> tuple[str, ...]:
    """Fill in what a saved run.nc does not keep (see the module doc); return the names still missing."""
    missing = []
    if "u" not in data:
        if "moment" in data and "force" in data:
            data["u"] = np.concatenate([data["moment"], data["force"]], axis=1)
        else:
            missing.append("u")
    if "mode" not in data:
        data["mode"] = np.asarray(_infer_mode(data))
    if "meas" in data and "meas_theta" not in data:
        m = data["meas"]
        data["meas_theta"], data["meas_r"] = m[:, 0:3], m[:, 3:6]
        data["meas_omega"], data["meas_v"] = m[:, 6:9], m[:, 9:12]
    return tuple(missing)


def from_arrays(data: dict[str, Any], summary: dict[str, Any]) -> RunData:
    """A run from the arrays of the closed loop (as in Result.data) and its summary."""
    data = dict(data)
    missing = _complete(data)
    return RunData(data=data, summary=dict(summary), missing=missing)


def from_result(result: Any) -> RunData:
    """A finished in-memory run (tse3gnc.run's Result)."""
    return from_arrays(result.data, result.summary)


def load(path: str | Path) -> RunData:
    """A run folder (holding run.nc) or a run.nc file, as written by Result.save."""
    import xarray as xr

    p = Path(path)
    nc = p / "run.nc" if p.is_dir() else p
    if not nc.is_file():
        raise ValueError(f"run {str(path)!r}: expected a run folder holding run.nc, or a run.nc file")
    with xr.open_dataset(nc) as ds:  # h5netcdf or scipy, whichever wrote it
        ds = ds.load()
    data: dict[str, Any] = {"t": np.asarray(ds["time"].values, dtype=float)}
    for name, var in ds.data_vars.items():
        data[str(name)] = np.asarray(var.values)
    if "meas_ok" in data:
        data["meas_ok"] = data["meas_ok"].astype(bool)
    if "semi_axes_m" not in ds.attrs:
        raise ValueError(f"{nc}: attribute 'semi_axes_m' missing (not a run file of tse3gnc.results)")
    data["semi_axes"] = np.asarray(json.loads(ds.attrs["semi_axes_m"]), dtype=float)
    summary = json.loads(ds.attrs["summary"]) if "summary" in ds.attrs else {}
    summary_file = nc.parent / "summary.json"
    if not summary and summary_file.is_file():
        summary = json.loads(summary_file.read_text())
    for key in ("scenario", "seed", "nav"):
        summary.setdefault(key, ds.attrs.get(key))
    for key in ("mode", "guidance_mode"):
        if key in ds.attrs:
            data["mode"] = np.asarray(str(ds.attrs[key]))
    missing = _complete(data)
    return RunData(data=data, summary=summary, folder=nc.parent, missing=missing)


def body_angle(data: dict[str, Any]) -> np.ndarray:
    """psi(t) with R_NB(t) = exp(psi e_z^): the angle from r_B to r_N in the xy plane, unwrapped."""
    best = None
    for who in ("true", "est", "ref"):
        rn, rb = np.asarray(data[f"{who}_r"], float), np.asarray(data[f"{who}_r_body"], float)
        cross = rb[:, 0] * rn[:, 1] - rb[:, 1] * rn[:, 0]
        dot = rb[:, 0] * rn[:, 0] + rb[:, 1] * rn[:, 1]
        w = np.hypot(cross, dot)
        if best is None or w.min() > best[0].min():
            best = (w, np.arctan2(cross, dot))
    assert best is not None
    if float(best[0].min()) <= 0.0:
        raise ValueError("cannot recover the body's rotation: every position is on the spin axis")
    return np.unwrap(best[1])


def rot_z(psi: np.ndarray) -> np.ndarray:
    """(..., 3, 3) rotations about z by psi."""
    c, s = np.cos(psi), np.sin(psi)
    R = np.zeros(np.shape(psi) + (3, 3))
    R[..., 0, 0], R[..., 0, 1], R[..., 1, 0], R[..., 1, 1], R[..., 2, 2] = c, -s, s, c, 1.0
    return R


def scenario_mesh_path(name: str | None) -> Path | None:
    """The mesh file of a built-in scenario whose gravity is a polyhedron, else None."""
    if not name:
        return None
    from .scenario import Scenario, ScenarioError, scenario_dir

    if not (scenario_dir() / f"{name}.toml").is_file():
        return None
    try:
        sc = Scenario.load(name)
    except ScenarioError:
        return None
    g = sc.config["gravity"]
    if g.get("model") != "polyhedron" or not g.get("file"):
        return None
    p = Path(g["file"])
    return p if p.is_absolute() else Path(sc.source).resolve().parent / p


def body_shape(
    semi_axes: np.ndarray, mesh: str | Path | None = None, level: int = 3
) -> tuple[np.ndarray, np.ndarray, str]:
    """(vertices (V, 3) in B [m], faces (F, 3), label): the mesh file read by the C++ reader, else the
    ellipsoid as an icosphere mesh of `level` (20 * 4^level faces), both through tse3gnc._core."""
    from ._core import dynamics as dyn

    if mesh is not None:
        V, F = dyn.read_mesh(str(mesh))
        return np.asarray(V, float), np.asarray(F), f"mesh {Path(mesh).name} ({len(F)} faces)"
    a, b, c = (float(x) for x in semi_axes)
    V, F = dyn.ellipsoid_mesh(a, b, c, level)
    return np.asarray(V, float), np.asarray(F), f"ellipsoid {a:g} x {b:g} x {c:g} m"


def sigma_ellipsoid(
    center: np.ndarray, R: np.ndarray, sigma_rho: np.ndarray, unit_sphere: np.ndarray, k: float = 3.0
) -> np.ndarray:
    """Points of the k-sigma position ellipsoid: center + R diag(k sigma_rho) s for s on the unit sphere.

    The position error is rho ~ R_hat^T (r - r_hat) to first order (err = log(g_hat^-1 g), docs/design.md),
    so its axes are the estimated spacecraft axes R (S to the display frame) and its semi-axes k sigma_rho.
    The run file keeps sqrt(diag P), not the correlations, so this is the ellipsoid of diag P.
    """
    return center + (unit_sphere * (k * np.asarray(sigma_rho))) @ np.asarray(R).T


def stride(n: int, max_points: int) -> int:
    """The decimation step that keeps at most max_points of n samples (every stride-th one)."""
    if max_points < 2:
        raise ValueError(f"argument 'max_points' must be at least 2, got {max_points}")
    return max(1, math.ceil((n - 1) / (max_points - 1)))


def frame_indices(n: int, max_frames: int) -> np.ndarray:
    """Sample indices of the animation frames: min(n, max_frames) of them, evenly spread from the first to
    the last sample."""
    if max_frames < 2:
        raise ValueError(f"argument 'max_frames' must be at least 2, got {max_frames}")
    return np.unique(np.round(np.linspace(0, n - 1, min(n, max_frames))).astype(int))


def save_figures(run: RunData, out: str | Path) -> list[Path]:
    """The PNG figures of tse3gnc.plots for a run (a saved one too), those its data allow; return them."""
    from . import plots

    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    result = run.result()
    needs = {"control": ("u",)}
    done = []
    for name in ("trajectory", "states", "estimation_errors", "control", "tracking"):
        if any(k in run.missing for k in needs.get(name, ())):
            continue
        path = out / f"{name}.png"
        getattr(plots, name)(result, path)
        done.append(path)
    return done

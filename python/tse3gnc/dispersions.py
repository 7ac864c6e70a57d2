"""Monte Carlo dispersions: one run's draw of the true initial state and true parameters.

The ``[dispersions]`` table of a scenario declares them (scenario.py validates it, in SI):

- initial state, Gaussian with standard deviations ``sigma_theta_rad``, ``sigma_r_m``, ``sigma_omega_rps``,
  ``sigma_v_mps`` per axis, applied in the filter's retraction coordinates (DESIGN.md section 6):
  ``R0 exp(dtheta^)``, ``r0 + dr`` (in N), ``omega0 + domega`` and ``v0 + dv`` (both in S);
- parameters, uniform relative ranges +-x: ``mass_rel``, ``inertia_rel`` (each principal moment on its own),
  ``mu_rel``, ``c20_rel``, ``c22_rel``. They change the TRUE parameters only; the filter and the controller
  keep the nominal ones (the model error a flight system lives with).

The random numbers are always drawn in the same order and number, whatever is enabled, so that turning one
dispersion on does not change the draws of the others.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

__all__ = ["Draw", "draw", "apply", "is_dispersed"]

# Keys of a draw (numpy arrays or floats); "unit" draws before scaling live under these names.
Draw = dict[str, Any]

_STATE = ("sigma_theta_rad", "sigma_r_m", "sigma_omega_rps", "sigma_v_mps")
_PARAMS = ("mass_rel", "inertia_rel", "mu_rel", "c20_rel", "c22_rel")
_MAX_REDRAWS = 100


def _so3_exp(theta: np.ndarray) -> np.ndarray:
    """exp(theta^) by Rodrigues, with the series near zero (theta is a dispersion, usually small)."""
    t = float(np.linalg.norm(theta))
    K = np.array([[0.0, -theta[2], theta[1]], [theta[2], 0.0, -theta[0]], [-theta[1], theta[0], 0.0]])
    if t < 1e-4:
        a, b = 1.0 - t * t / 6.0, 0.5 - t * t / 24.0
    else:
        a, b = math.sin(t) / t, 2.0 * math.sin(0.5 * t) ** 2 / (t * t)
    return np.eye(3) + a * K + b * (K @ K)


def is_dispersed(table: dict[str, Any] | None) -> bool:
    """True if any dispersion of the table is nonzero."""
    if not table:
        return False
    return any(float(table.get(k, 0.0) or 0.0) > 0.0 for k in _STATE + _PARAMS)


def draw(table: dict[str, Any] | None, rng: np.random.Generator) -> Draw:
    """One run's dispersions from a validated ``[dispersions]`` table (None or {} gives a null draw).

    Returns dtheta, dr, domega, dv (3-vectors) and the factors mass, inertia (3 principal factors), mu, c20,
    c22 (1 + u, u uniform in [-x, x]). The stream: 12 normals, then 7 uniforms, then (only if the inertia
    factors violate the triangle inequality) redraws of the 3 inertia uniforms.
    """
    table = table or {}
    z = rng.standard_normal(12)
    u = rng.uniform(-1.0, 1.0, 7)
    s = [float(table.get(k, 0.0) or 0.0) for k in _STATE]
    x = {k: float(table.get(k, 0.0) or 0.0) for k in _PARAMS}
    return {
        "dtheta": s[0] * z[0:3],
        "dr": s[1] * z[3:6],
        "domega": s[2] * z[6:9],
        "dv": s[3] * z[9:12],
        "mass": 1.0 + x["mass_rel"] * u[0],
        "inertia": 1.0 + x["inertia_rel"] * u[1:4],
        "mu": 1.0 + x["mu_rel"] * u[4],
        "c20": 1.0 + x["c20_rel"] * u[5],
        "c22": 1.0 + x["c22_rel"] * u[6],
        "_inertia_rel": x["inertia_rel"],
    }


def _disperse_inertia(J: np.ndarray, f: np.ndarray, rel: float, rng: np.random.Generator) -> np.ndarray:
    """J scaled along its principal axes by f, redrawn (same stream) until it is a physical inertia."""
    w, V = np.linalg.eigh(J)
    for _ in range(_MAX_REDRAWS):
        wd = w * f
        srt = np.sort(wd)
        if srt[0] + srt[1] >= srt[2]:
            return (V * wd) @ V.T
        f = 1.0 + rel * rng.uniform(-1.0, 1.0, 3)
    raise ValueError(
        "[dispersions] inertia_rel: too wide, the dispersed inertia keeps violating J1 + J2 >= J3"
    )


def apply(cfg: dict[str, Any], d: Draw, rng: np.random.Generator | None = None) -> dict[str, Any]:
    """A copy of the closed-loop config (run.sim_config) with the draw applied to the truth only.

    Initial state: cfg R0, r0, omega0, v0 (v0 in S, as the config keeps it). Parameters go to
    cfg["truth"] = {mass, inertia, mu, c20, c22}, the keys the closed loop reads as true-only overrides;
    a key is set only if its dispersion is enabled. rng is needed only for inertia redraws.
    """
    out = dict(cfg)
    out["R0"] = np.asarray(cfg["R0"], dtype=float) @ _so3_exp(np.asarray(d["dtheta"], dtype=float))
    out["r0"] = np.asarray(cfg["r0"], dtype=float) + d["dr"]
    out["omega0"] = np.asarray(cfg["omega0"], dtype=float) + d["domega"]
    out["v0"] = np.asarray(cfg["v0"], dtype=float) + d["dv"]
    truth: dict[str, Any] = dict(cfg.get("truth") or {})
    if d["mass"] != 1.0:
        truth["mass"] = float(cfg["mass"]) * float(d["mass"])
    if np.any(d["inertia"] != 1.0):
        J = np.asarray(cfg["inertia"], dtype=float)
        J = np.diag(J) if J.shape == (3,) else J
        truth["inertia"] = _disperse_inertia(
            J, np.asarray(d["inertia"]), float(d["_inertia_rel"]), rng or np.random.default_rng(0)
        )
    grav = cfg["gravity"]
    if d["mu"] != 1.0:
        truth["mu"] = float(grav["mu"]) * float(d["mu"])
    for k in ("c20", "c22"):
        if d[k] != 1.0:
            if k not in grav:
                raise ValueError(
                    f"[dispersions] {k}_rel: the {grav['model']!r} gravity model has no {k} to disperse "
                    "(only degree2 does)"
                )
            if float(grav[k]) == 0.0:
                continue  # a relative dispersion of zero is zero (and the loop's truth scale would be 0/0)
            truth[k] = float(grav[k]) * float(d[k])
    if truth:
        out["truth"] = truth
    return out

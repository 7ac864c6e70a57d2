"""The closed-loop configuration: a validated scenario's tables (SI) to the C++ ``ClosedLoopConfig``.

The configuration is the C++ struct itself (``tse3gnc._core.sim.ClosedLoopConfig``, sim/config.hpp), bound
field by field; it is range-checked once, in C++ (``first_invalid``), and ``check`` turns the first offending
field into the ScenarioError that names the TOML key. Keys with a ``field`` in the schema are copied as is;
the rest are converted here (attitudes, sigma vectors, gravity field, guidance, SRP).
"""

from __future__ import annotations

import copy
import math
import re
from pathlib import Path
from typing import Any

import numpy as np

from . import _core
from .lie import so3_exp
from .schema import SCHEMA, ScenarioError, where

__all__ = ["NAV", "FILTERS", "build", "check", "nav_name", "with_truth"]

_sim = _core.sim
_AU = 1.495978707e11

#: Accepted spellings of the navigation source ("ukf": the former name of "estimate").
NAV = {"estimate": _sim.Nav.estimate, "ukf": _sim.Nav.estimate, "truth": _sim.Nav.truth}
FILTERS = {"ukf": _sim.FilterType.ukf, "ekf": _sim.FilterType.ekf, "iekf": _sim.FilterType.iekf}


# C++ fields set from more than one key or converted on the way: the TOML key to name for each.
_DERIVED: dict[str, tuple[str, str]] = {
    "body.mass": ("spacecraft", "mass_kg"),
    "body.inertia": ("spacecraft", "inertia_kgm2"),
    "spin_rate": ("body", "spin_rate_rps"),
    "surface_semi_axes": ("body", "semi_axes_m"),
    "field": ("gravity", "model"),
    "truth_field": ("gravity", "model"),
    "x0.R": ("initial", "rotation_vector_rad"),
    "x0.r": ("initial", "r_m"),
    "x0.omega": ("initial", "omega_rps"),
    "x0.v": ("initial", "v_mps"),
    "bias": ("sensors", "bias"),
    "ukf.alpha": ("filter", "alpha"),
    "guidance.point": ("guidance", "point_m"),
    "guidance.attitude": ("guidance", "rotation_vector_rad"),
    "guidance.orbit": ("guidance", "a_m"),
    "gains.a": ("control", "a"),
    "sun_direction_N": ("srp", "sun_direction"),
    "sun_distance": ("srp", "distance_au"),
}
_SIGMA_TABLES = {
    "P0_sigma": ("filter", "sigma0_"),
    "Q_sigma": ("process_noise", "sigma_"),
    "R_sigma": ("sensors", "sigma_"),
}
_DIRECT = {k.field: (t, k.name) for t, keys in SCHEMA.items() for k in keys if k.field}


def toml_key(field: str, index: int = -1) -> tuple[str, str]:
    """(table, canonical key) of the TOML key that sets the C++ configuration field (element index)."""
    if field in _SIGMA_TABLES:
        table, prefix = _SIGMA_TABLES[field]
        return table, prefix + ("theta_rad", "r_m", "omega_rps", "v_mps")[max(index, 0) // 3]
    if field in _DIRECT:
        return _DIRECT[field]
    return _DERIVED.get(field, ("", field))


def nav_name(nav: str) -> str:
    """The canonical name of an accepted nav spelling ("ukf" -> "estimate")."""
    return NAV[nav].name


def attitude(table: dict[str, Any]) -> np.ndarray:
    """R from the table's rotation_vector_rad (R = exp(Theta^), Eq. 5, 8) or euler_xyz_rad, the one Euler
    convention of the package: ``guidance.rotation_from_euler(angles, "xyz")``, scipy's extrinsic x-y-z,
    R = Rz(c) Ry(b) Rx(a)."""
    if table.get("rotation_vector_rad") is not None:
        return so3_exp(table["rotation_vector_rad"])
    return _core.control.rotation_from_euler(table["euler_xyz_rad"], "xyz")


def _sigmas(table: dict[str, Any], prefix: str) -> np.ndarray:
    s = [table[f"{prefix}{q}"] for q in ("theta_rad", "r_m", "omega_rps", "v_mps")]
    return np.repeat(np.asarray(s, dtype=float), 3)


def _set(obj: Any, path: str, value: Any) -> None:
    head, _, rest = path.partition(".")
    if rest:
        sub = getattr(obj, head)
        _set(sub, rest, value)
        setattr(obj, head, sub)
    else:
        setattr(obj, head, value)


def field_file(gravity: dict[str, Any], source: str) -> str:
    """A gravity data file's path: relative to the scenario file's folder (or absolute)."""
    path = Path(gravity["file"])
    if not path.is_absolute() and source != "<dict>":
        path = Path(source).resolve().parent / path
    return str(path)


def gravity_field(t: dict[str, Any], source: str) -> Any:
    """The nominal gravity field of the [body] and [gravity] tables (a tse3gnc.gravity object)."""
    g, body = t["gravity"], t["body"]
    mu = float(body["mu"])
    a, b, c = (float(x) for x in body["semi_axes_m"])
    d = _core.dynamics
    model = g["model"]
    if model == "point_mass":
        return d.PointMass(mu)
    if model == "degree2":
        if g["from_ellipsoid"]:
            return d.Degree2.from_ellipsoid(mu, a, b, c)
        return d.Degree2(mu, float(g["c20"]), float(g["c22"]), float(g["r_ref_m"]))
    if model == "exact_ellipsoid":
        return d.ExactEllipsoid(mu, a, b, c)
    path = field_file(g, source)
    try:
        if model == "polyhedron":
            return d.Polyhedron.from_file(path, mu=mu)
        return d.SphericalHarmonics.from_file(path)  # mu and r_ref from the file
    except (ValueError, OSError) as exc:
        raise ScenarioError(f"[gravity] file: {exc}") from None


def _guidance(t: dict[str, Any], mu: float, spin_rate: float) -> Any:
    gd = t["guidance"]
    R_ref = attitude(gd)
    c = _core.control
    if gd["mode"] == "hover":
        return c.Hover(np.asarray(gd["point_m"], dtype=float), gd["frame"], spin_rate, R_ref)
    el = [float(gd[k]) for k in ("a_m", "e", "i_rad", "raan_rad", "argp_rad", "m0_rad")]
    return c.Orbit(mu, *el, int(gd["samples"]), gd["selection"], R_ref)


def _srp(srp: dict[str, Any]) -> Any:
    d = _core.dynamics
    if srp["model"] == "cannonball":
        return d.SrpCannonball(float(srp["area_m2"]), float(srp["cr"]))
    if srp["model"] in ("plates", "box"):
        return d.SrpPlates.box(
            *(float(x) for x in srp["size_m"]), float(srp["specular"]), float(srp["diffuse"])
        )
    return None


def build(
    t: dict[str, Any],
    source: str = "<dict>",
    seed: int = 0,
    nav: str | None = None,
    filter: str | None = None,
) -> Any:
    """The ClosedLoopConfig of a scenario's parsed tables (Scenario.tables), not yet range-checked."""
    cfg = _sim.ClosedLoopConfig()
    for table, keys in SCHEMA.items():
        values = t if table == "" else t[table]
        for key in keys:
            if key.field is not None:
                _set(cfg, key.field, values[key.name])
    flt, ctl, ini = t["filter"], t["control"], t["initial"]
    cfg.seed = int(seed)
    cfg.stop_on_collision = t["on_collision"] == "stop"
    cfg.nav = NAV[nav or flt["nav"]]
    cfg.filter = FILTERS[filter or flt["type"]]
    cfg.method = getattr(_core.dynamics.Method, flt["method"])
    cfg.measurement = getattr(_sim.Measurement, t["sensors"]["model"])
    cfg.truth_process_noise = bool(t["process_noise"]["truth"])
    cfg.P0_sigma = _sigmas(flt, "sigma0_")
    cfg.Q_sigma = _sigmas(t["process_noise"], "sigma_")
    cfg.R_sigma = _sigmas(t["sensors"], "sigma_")
    if t["sensors"]["bias"] is not None:
        cfg.bias = t["sensors"]["bias"]
    cfg.set_body(float(t["spacecraft"]["mass_kg"]), t["spacecraft"]["inertia_kgm2"])
    cfg.field = cfg.truth_field = gravity_field(t, source)
    cfg.spin_rate = float(t["body"]["spin_rate_rps"])
    cfg.surface_semi_axes = np.asarray(t["body"]["semi_axes_m"], dtype=float)
    x0 = cfg.x0
    x0.R = attitude(ini)
    x0.r = ini["r_m"]
    x0.omega = ini["omega_rps"]
    mu = float(cfg.field.mu)
    v_N = (
        ini["v_mps"]
        if ini["v_mps"] is not None
        else math.sqrt(mu / float(np.linalg.norm(ini["r_m"]))) * ini["v_circular_factor"]
    )
    x0.v = x0.R.T @ np.asarray(v_N, dtype=float)  # the table's v0 is inertial; the state keeps v in S
    cfg.x0 = x0
    cfg.guidance = _guidance(t, mu, cfg.spin_rate)
    gains = cfg.gains
    gains.a1, gains.a2, gains.a3 = (float(x) for x in ctl["a"])
    cfg.gains = gains
    opts = cfg.control
    opts.frame = getattr(_core.control.TranslationFrame, ctl["frame"])
    opts.saturation = getattr(_core.control.Saturation, ctl["saturation"])
    cfg.control = opts
    srp = t["srp"]
    cfg.srp = _srp(srp)
    if srp["sun_direction"] is not None:
        cfg.sun_direction_N = srp["sun_direction"]
    cfg.sun_distance = float(srp["distance_au"]) * _AU
    return cfg


def _toml_words(text: str) -> str:
    """C++ field names in an expected form, spelled as TOML keys (``truth_dt`` -> ``truth_dt_s``)."""
    return re.sub(r"\b(duration|truth_dt|filter_dt)\b", r"\1_s", text)


def check(cfg: Any, t: dict[str, Any]) -> None:
    """Raise the ScenarioError naming the TOML key of the configuration's first out-of-range field."""
    bad = cfg.first_invalid()
    if bad is None:
        return
    field, index, expected = bad
    table, name = toml_key(field, index)
    values = t if table == "" else t.get(table, {})
    raw_name, raw_value = values.get("_raw", {}).get(name, (name, values.get(name)))
    if name in ("rotation_vector_rad", "v_mps") and name not in values.get("_raw", {}):
        alt = {"rotation_vector_rad": "euler_xyz_rad", "v_mps": "v_circular_factor"}[name]
        raw_name, raw_value = values.get("_raw", {}).get(alt, (raw_name, raw_value))
    got = "" if raw_value is None else f", got {_plain(raw_value)}"
    raise ScenarioError(f"{where(table, raw_name)}: expected {_toml_words(expected)}{got}")


def _plain(value: Any) -> str:
    if isinstance(value, np.ndarray):
        return repr(value.tolist())
    return repr(value)


def with_truth(
    cfg: Any,
    *,
    x0: Any = None,
    mass: float | None = None,
    inertia: Any = None,
    mu: float | None = None,
    c20: float | None = None,
    c22: float | None = None,
) -> Any:
    """A copy of cfg whose truth differs from the nominal models (Monte Carlo dispersions): the true initial
    state x0 (a tse3gnc._core.dynamics.State), mass properties and gravity parameters; None keeps a value.
    The filter and the controller keep the nominal ones. c20 and c22 are absolute values (a degree2 field
    only); mu applies to a point-mass, degree2 or exact-ellipsoid field."""
    out = copy.copy(cfg)
    if x0 is not None:
        out.x0 = x0
    if mass is not None or inertia is not None:
        tb = out.truth_body
        out.set_body(
            tb.mass if mass is None else float(mass), tb.inertia if inertia is None else inertia, True
        )
    if mu is None and c20 is None and c22 is None:
        return out
    f, d = out.truth_field, _core.dynamics
    m = float(f.mu if mu is None else mu)
    if isinstance(f, d.Degree2):
        out.truth_field = d.Degree2(m, f.c20 if c20 is None else c20, f.c22 if c22 is None else c22, f.r_ref)
    elif c20 is not None or c22 is not None:
        raise ValueError(f"the {type(f).__name__} gravity field has no c20, c22 to set (only Degree2 does)")
    elif isinstance(f, d.PointMass):
        out.truth_field = d.PointMass(m)
    elif isinstance(f, d.ExactEllipsoid):
        out.truth_field = d.ExactEllipsoid(m, f.a, f.b, f.c)
    else:
        raise ValueError(f"the {type(f).__name__} gravity field takes its mu from its file")
    return out

"""Monte Carlo dispersions: one run's draw, as a table of entries, each with its own random stream.

The ``[dispersions]`` table of a scenario declares them. Two kinds of entry:

- **Any scenario key, by its TOML path** (a quoted key with a dot), with a stated distribution; the drawn
  value replaces the key in the raw scenario, which is then validated again by ``Scenario.from_dict``
  (truth, filter and controller all see it)::

      "spacecraft.mass_kg" = { normal = 2.0 }                  # nominal + 2.0 z
      "gravity.c20" = { uniform = [-0.03, -0.025] }
      "sensors.sigma_r_m" = { choice = [0.5, 1.0, 2.0] }
      "initial.omega_dps" = { truncated_normal = [0.5, -1.0, 1.0] }   # [sigma, lo, hi] about the nominal
      "body.mu" = { normal = [1.0, 0.02], scale = true }      # scale: the draw multiplies the nominal

  ``normal = sigma`` or ``[mean, sigma]``; ``uniform = [lo, hi]``; ``truncated_normal = [sigma, lo, hi]``
  or ``[mean, sigma, lo, hi]``; ``choice = [v1, v2, ...]``. Without a mean the mean is the nominal value
  (1 with ``scale = true``). A vector key draws each component independently. A distribution that can
  produce a value the scenario rejects is an error naming the key, before any run: the ends of its
  support (for a normal, mean +- 8 sigma) are validated like a scenario.
- **The truth-only dispersions** (the fixed keys): the filter and controller keep the nominal values (the
  model error a flight system lives with). Initial-state errors, Gaussian per axis, applied in the
  filter's retraction coordinates (docs/design.md): ``sigma_theta_rad`` (``R0 exp(dtheta^)``),
  ``sigma_r_m``, ``sigma_omega_rps``, ``sigma_v_mps``; parameter factors uniform in 1 +- x: ``mass_rel``,
  ``inertia_rel`` (each principal moment), ``mu_rel``, ``c20_rel``, ``c22_rel``. These are entries of
  the same table (``FIXED``), each drawn from its own stream like the path entries.

Each entry draws from a stream of its own, seeded by the run's dispersion generator and the entry's name,
so turning one entry on does not change the draws of the others, and run i's draw depends only on the
master seed and i.
"""

from __future__ import annotations

import math
import statistics
import zlib
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np

from .lie import so3_exp
from .scenario import Scenario, ScenarioError

__all__ = ["Draw", "Entry", "FIXED", "DispersionError", "entries", "check", "draw", "apply", "apply_paths"]

Draw = dict[str, Any]

#: The truth-only entries: key of [dispersions] -> (name in the draw, variable name in a campaign store).
FIXED = {
    "sigma_theta_rad": ("dtheta", "dtheta_rad"),
    "sigma_r_m": ("dr", "dr_m"),
    "sigma_omega_rps": ("domega", "domega_rps"),
    "sigma_v_mps": ("dv", "dv_mps"),
    "mass_rel": ("mass", "mass_scale"),
    "inertia_rel": ("inertia", "inertia_scale"),
    "mu_rel": ("mu", "mu_scale"),
    "c20_rel": ("c20", "c20_scale"),
    "c22_rel": ("c22", "c22_scale"),
}
_STATE = ("sigma_theta_rad", "sigma_r_m", "sigma_omega_rps", "sigma_v_mps")
_KINDS = ("normal", "uniform", "truncated_normal", "choice")
_NORMAL_CHECK_SIGMAS = 8.0
_MAX_REDRAWS = 100
_N01 = statistics.NormalDist()


class DispersionError(ValueError):
    """A [dispersions] entry is malformed or can produce a value the scenario rejects."""


@dataclass(frozen=True)
class Entry:
    """One path entry: ``path`` = "table.key", distribution ``kind`` with ``params``, ``scale`` flag."""

    path: str
    kind: str
    params: tuple[Any, ...]
    scale: bool
    nominal: Any

    @property
    def variable(self) -> str:
        """Its variable name in a campaign store ("spacecraft.mass_kg" -> "spacecraft_mass_kg")."""
        return self.path.replace(".", "_")


def _err(path: str, msg: str) -> DispersionError:
    return DispersionError(f'[dispersions] "{path}": {msg}')


def _nominal(scenario: Scenario, path: str) -> Any:
    table, _, key = path.partition(".")
    if not key or "." in key:
        raise _err(path, "expected a path 'table.key' (one dot)")
    if table == "dispersions":
        raise _err(path, "the dispersions table cannot disperse itself")
    raw = scenario.raw.get(table)
    if isinstance(raw, Mapping) and key in raw:
        return raw[key]
    cfg = scenario.config.get(table)
    if isinstance(cfg, Mapping) and key in cfg:
        return cfg[key]
    raise _err(path, f"no such key in the scenario (table [{table}] has no {key!r})")


def _numbers(path: str, kind: str, x: Any, sizes: tuple[int, ...]) -> tuple[float, ...]:
    v = [x] if isinstance(x, int | float) and not isinstance(x, bool) else x
    ok = isinstance(v, list | tuple) and len(v) in sizes
    ok = ok and all(isinstance(y, int | float) and not isinstance(y, bool) and math.isfinite(y) for y in v)
    if not ok:
        forms = " or ".join("a number" if n == 1 else f"a list of {n} numbers" for n in sizes)
        raise _err(path, f"{kind}: expected {forms}, got {x!r}")
    return tuple(float(y) for y in v)


def _parse(scenario: Scenario, path: str, spec: Any) -> Entry:
    if not isinstance(spec, Mapping):
        raise _err(path, f"expected a table such as {{ normal = 1.0 }}, got {spec!r}")
    kinds = [k for k in spec if k in _KINDS]
    unknown = sorted(set(spec) - set(_KINDS) - {"scale"})
    if unknown or len(kinds) != 1:
        raise _err(
            path, f"expected exactly one of {', '.join(_KINDS)} (and optionally scale), got {dict(spec)}"
        )
    kind, scale = kinds[0], spec.get("scale", False)
    if not isinstance(scale, bool):
        raise _err(path, f"scale: expected true or false, got {scale!r}")
    nominal = _nominal(scenario, path)
    centre = 1.0 if scale else None
    x = spec[kind]
    if kind == "choice":
        if not isinstance(x, list | tuple) or not x:
            raise _err(path, f"choice: expected a non-empty list, got {x!r}")
        return Entry(path, kind, tuple(x), scale, nominal)
    if kind == "normal":
        p = _numbers(path, kind, x, (1, 2))
        p = (centre, p[0]) if len(p) == 1 else p  # (mean, sigma); mean None: the nominal
        if not p[1] > 0:
            raise _err(path, f"normal: sigma must be > 0, got {p[1]!r}")
    elif kind == "uniform":
        p = _numbers(path, kind, x, (2,))
        if not p[0] < p[1]:
            raise _err(path, f"uniform: expected [lo, hi] with lo < hi, got {x!r}")
    else:
        p = _numbers(path, kind, x, (3, 4))
        p = (centre, *p) if len(p) == 3 else p  # (mean, sigma, lo, hi)
        if not (p[1] > 0 and p[2] < p[3]):
            raise _err(path, f"truncated_normal: expected sigma > 0 and lo < hi, got {x!r}")
    return Entry(path, kind, p, scale, nominal)


def entries(scenario: Scenario) -> list[Entry]:
    """The path entries of the scenario's [dispersions] table, parsed (errors name the key)."""
    paths = (scenario.config.get("dispersions") or {}).get("paths") or {}
    return [_parse(scenario, p, paths[p]) for p in sorted(paths)]


def _finish(e: Entry, x: np.ndarray) -> Any:
    """A drawn (or support-end) array in the nominal's shape, multiplied by it with scale."""
    nom = np.asarray(e.nominal, dtype=float)
    out = nom * x if e.scale else x
    return float(out) if nom.ndim == 0 else out.reshape(nom.shape).tolist()


def _mean(e: Entry) -> np.ndarray:
    return np.asarray(e.nominal if e.params[0] is None else e.params[0], dtype=float)


def _sample(e: Entry, rng: np.random.Generator) -> Any:
    if e.kind == "choice":
        return e.params[int(rng.integers(len(e.params)))]
    shape = np.shape(np.asarray(e.nominal, dtype=float))
    if e.kind == "uniform":
        return _finish(e, rng.uniform(e.params[0], e.params[1], shape))
    m = np.broadcast_to(_mean(e), shape)
    if e.kind == "normal":
        return _finish(e, m + e.params[1] * rng.standard_normal(shape))
    s, lo, hi = e.params[1:]
    u = rng.uniform(0.0, 1.0, shape)  # inverse distribution function of the truncated normal
    x = [
        mi
        + s * _N01.inv_cdf(_N01.cdf((lo - mi) / s) + ui * (_N01.cdf((hi - mi) / s) - _N01.cdf((lo - mi) / s)))
        for mi, ui in zip(np.ravel(m), np.ravel(u), strict=True)
    ]
    return _finish(e, np.clip(np.asarray(x).reshape(shape), lo, hi))


def _support_ends(e: Entry) -> list[Any]:
    if e.kind == "choice":
        return list(e.params)
    if e.kind == "uniform":
        lo, hi = e.params
    elif e.kind == "normal":
        m, s = _mean(e), e.params[1]
        lo, hi = m - _NORMAL_CHECK_SIGMAS * s, m + _NORMAL_CHECK_SIGMAS * s
    else:
        lo, hi = e.params[2], e.params[3]
    shape = np.shape(np.asarray(e.nominal, dtype=float))
    return [_finish(e, np.broadcast_to(np.asarray(v, dtype=float), shape).copy()) for v in (lo, hi)]


def apply_paths(scenario: Scenario, values: Mapping[str, Any]) -> Scenario:
    """The scenario with each path's key replaced by its value, validated again (errors name the path)."""
    if not values:
        return scenario
    tables: dict[str, dict[str, Any]] = {}
    for path, v in values.items():
        table, _, key = path.partition(".")
        tables.setdefault(table, {})[key] = v
    try:
        return scenario.with_overrides(**tables)
    except ScenarioError as exc:
        shown = ", ".join(f'"{p}" = {v!r}' for p, v in values.items())
        raise DispersionError(f"[dispersions] {shown}: the scenario rejects this value: {exc}") from None


def check(scenario: Scenario) -> list[Entry]:
    """Parse the path entries and validate the ends of each one's support; returns the entries."""
    es = entries(scenario)
    for e in es:
        for v in _support_ends(e):
            apply_paths(scenario, {e.path: v})
    return es


def _stream(rng_word: int, name: str) -> np.random.Generator:
    return np.random.default_rng([rng_word, zlib.crc32(name.encode())])


def draw(table: Mapping[str, Any] | None, rng: np.random.Generator, paths: list[Entry] | None = None) -> Draw:
    """One run's dispersions from a validated ``[dispersions]`` table (None or {} gives a null draw).

    Returns dtheta, dr, domega, dv (3-vectors), the factors mass, inertia (3 principal factors), mu, c20,
    c22 (1 + u, u uniform in [-x, x]) and "paths": {path: value} for the path entries. One word of rng
    seeds every entry's own stream (the entry's name mixed in).
    """
    table = table or {}
    word = int(rng.integers(0, 2**63))
    out: Draw = {"paths": {}}
    for key, (name, _) in FIXED.items():
        x = float(table.get(key, 0.0) or 0.0)
        g = _stream(word, key)
        if key in _STATE:
            out[name] = x * g.standard_normal(3)
        else:
            out[name] = 1.0 + x * g.uniform(-1.0, 1.0, 3 if name == "inertia" else None)
        if name == "inertia":
            out["_inertia_rel"], out["_inertia_rng"] = x, g  # redraws continue this stream
    for e in paths or []:
        out["paths"][e.path] = _sample(e, _stream(word, e.path))
    return out


def _disperse_inertia(J: np.ndarray, f: np.ndarray, rel: float, rng: np.random.Generator) -> np.ndarray:
    """J scaled along its principal axes by f, redrawn (same stream) until it is a physical inertia."""
    w, V = np.linalg.eigh(J)
    for _ in range(_MAX_REDRAWS):
        wd = w * f
        srt = np.sort(wd)
        if srt[0] + srt[1] >= srt[2]:
            return (V * wd) @ V.T
        f = 1.0 + rel * rng.uniform(-1.0, 1.0, 3)
    raise DispersionError(
        "[dispersions] inertia_rel: too wide, the dispersed inertia keeps violating J1 + J2 >= J3"
    )


def apply(cfg: dict[str, Any], d: Draw, rng: np.random.Generator | None = None) -> dict[str, Any]:
    """A copy of the closed-loop config (run.sim_config) with the truth-only part of the draw applied.

    Initial state: cfg R0, r0, omega0, v0 (v0 in S, as the config keeps it). Parameters go to
    cfg["truth"] = {mass, inertia, mu, c20, c22}, the keys the closed loop reads as true-only overrides;
    a key is set only if its dispersion is enabled (and, for c20 and c22, the nominal is not zero: a
    relative dispersion of zero is zero). Inertia redraws continue the inertia entry's stream.
    """
    out = dict(cfg)
    out["R0"] = np.asarray(cfg["R0"], dtype=float) @ np.asarray(so3_exp(np.asarray(d["dtheta"], dtype=float)))
    out["r0"] = np.asarray(cfg["r0"], dtype=float) + d["dr"]
    out["omega0"] = np.asarray(cfg["omega0"], dtype=float) + d["domega"]
    out["v0"] = np.asarray(cfg["v0"], dtype=float) + d["dv"]
    truth: dict[str, Any] = dict(cfg.get("truth") or {})
    if d["mass"] != 1.0:
        truth["mass"] = float(cfg["mass"]) * float(d["mass"])
    if np.any(d["inertia"] != 1.0):
        J = np.asarray(cfg["inertia"], dtype=float)
        J = np.diag(J) if J.shape == (3,) else J
        g = d.get("_inertia_rng") or rng or np.random.default_rng(0)
        truth["inertia"] = _disperse_inertia(J, np.asarray(d["inertia"]), float(d["_inertia_rel"]), g)
    grav = cfg["gravity"]
    if d["mu"] != 1.0:
        truth["mu"] = float(grav["mu"]) * float(d["mu"])
    for k in ("c20", "c22"):
        if d[k] != 1.0:
            if k not in grav:
                raise DispersionError(
                    f"[dispersions] {k}_rel: the {grav['model']!r} gravity model has no {k} to disperse "
                    "(only degree2 does)"
                )
            if float(grav[k]) == 0.0:
                continue  # a relative dispersion of zero is zero (and the loop's truth scale would be 0/0)
            truth[k] = float(grav[k]) * float(d[k])
    if truth:
        out["truth"] = truth
    return out

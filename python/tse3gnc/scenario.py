"""Scenario files: TOML, validated on load, converted once to SI (docs/design.md sections 2, 9, 10).

A scenario is a TOML file with the tables ``[body]``, ``[gravity]``, ``[spacecraft]``, ``[initial]``,
``[guidance]``, ``[control]``, ``[sensors]``, ``[process_noise]``, ``[filter]`` and optionally ``[faults]``
and ``[dispersions]``. Keys carry their unit as a suffix (``r_m``, ``omega_dps``); where a key accepts
another unit the alternative suffix is converted at load time (``r_km``, ``spin_period_h``,
``rotation_vector_rad``). Every error names the table, the key and the expected form.
"""

from __future__ import annotations

import copy
import math
import tomllib
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

__all__ = ["Scenario", "ScenarioError", "scenario_dir", "list_scenarios"]

_DEG = math.pi / 180.0


class ScenarioError(ValueError):
    """A scenario file or dictionary is malformed; the message names the key and the expected form."""


# Unit suffixes: canonical suffix -> {alternative suffix: factor to the canonical unit}.
_UNITS: dict[str, dict[str, float]] = {
    "_m": {"_m": 1.0, "_km": 1e3},
    "_mps": {"_mps": 1.0, "_kmps": 1e3},
    "_rad": {"_rad": 1.0, "_deg": _DEG},
    "_rps": {"_rps": 1.0, "_dps": _DEG},
    "_s": {"_s": 1.0, "_min": 60.0, "_h": 3600.0},
}


@dataclass(frozen=True)
class _Key:
    """One key of a table: its canonical name (with unit suffix), kind, shape and checks."""

    name: str
    kind: str  # "float", "int", "bool", "str", "vec"
    shape: tuple[int, ...] = ()
    required: bool = True
    default: Any = None
    choices: tuple[str, ...] = ()
    check: Callable[[Any], bool] | None = None
    expect: str = ""  # human description of the valid range

    def base_and_units(self) -> tuple[str, dict[str, float]]:
        for suffix, alts in _UNITS.items():
            if self.name.endswith(suffix):
                return self.name[: -len(suffix)], alts
        return self.name, {"": 1.0}


def _pos(x: Any) -> bool:
    return bool(np.all(np.asarray(x) > 0))


def _nonneg(x: Any) -> bool:
    return bool(np.all(np.asarray(x) >= 0))


def _prob(x: Any) -> bool:
    return 0.0 <= float(x) < 1.0


# A standard deviation enters the filter squared: 1e-200 squares to 0 (not PD) and 1e200 to inf (issue 8).
_SIGMA_RANGE = "in [1e-150, 1e150]"


def _sigma(x: Any) -> bool:
    return bool(np.all((np.asarray(x) >= 1e-150) & (np.asarray(x) <= 1e150)))


# The UKF's spread: below ~1e-150 alpha^2 underflows and the sigma-point weights are inf (issue 8).
def _alpha(x: Any) -> bool:
    return 1e-6 <= float(x) <= 1.0


#: Longest run in filter steps (the record holds ~100 doubles per step; the step count is a C int).
MAX_FILTER_STEPS = 10_000_000


_SCHEMA: dict[str, list[_Key]] = {
    "": [
        _Key("name", "str"),
        _Key("description", "str", required=False, default=""),
        _Key("duration_s", "float", check=_pos, expect="> 0"),
        _Key("truth_dt_s", "float", check=_pos, expect="> 0"),
        _Key("filter_dt_s", "float", check=_pos, expect="> 0"),
        _Key("on_collision", "str", required=False, default="stop", choices=("stop", "flag")),
    ],
    "body": [
        _Key("name", "str", required=False, default="body"),
        _Key("mu", "float", check=_pos, expect="> 0 (m^3/s^2)"),
        _Key("semi_axes_m", "vec", (3,), check=_pos, expect="3 positive numbers a >= b >= c (metres)"),
        _Key("spin_rate_rps", "float", required=False, default=None, expect="rad/s about z"),
        _Key("spin_period_s", "float", required=False, default=None, check=_pos, expect="> 0"),
    ],
    "gravity": [
        _Key(
            "model",
            "str",
            choices=("point_mass", "degree2", "exact_ellipsoid", "spherical_harmonics", "polyhedron"),
        ),
        _Key("c20", "float", required=False, default=None),
        _Key("c22", "float", required=False, default=None),
        _Key("r_ref_m", "float", required=False, default=None, check=_pos, expect="> 0"),
        _Key("from_ellipsoid", "bool", required=False, default=False),
        _Key("file", "str", required=False, default=None),
    ],
    "spacecraft": [
        _Key("mass_kg", "float", check=_pos, expect="> 0 (kg)"),
        _Key("inertia_kgm2", "vec", (3,), expect="3 principal moments or a 3x3 matrix (kg m^2)"),
    ],
    "initial": [
        _Key("r_m", "vec", (3,)),
        _Key("v_mps", "vec", (3,), required=False, default=None, expect="inertial velocity (m/s)"),
        _Key("v_circular_factor", "vec", (3,), required=False, default=None),
        _Key("rotation_vector_rad", "vec", (3,), required=False, default=None),
        _Key("euler_xyz_rad", "vec", (3,), required=False, default=None),
        _Key("omega_rps", "vec", (3,)),
    ],
    "guidance": [
        _Key("mode", "str", choices=("hover", "orbit")),
        _Key("point_m", "vec", (3,), required=False, default=None),
        _Key("frame", "str", required=False, default="body", choices=("body", "inertial")),
        _Key("a_m", "float", required=False, default=None, check=_pos, expect="> 0"),
        _Key("e", "float", required=False, default=0.0, check=_prob, expect="in [0, 1)"),
        _Key("i_rad", "float", required=False, default=0.0),
        _Key("raan_rad", "float", required=False, default=0.0),
        _Key("argp_rad", "float", required=False, default=0.0),
        _Key("m0_rad", "float", required=False, default=0.0),
        _Key("samples", "int", required=False, default=3600, check=lambda x: x >= 8, expect=">= 8"),
        _Key("selection", "str", required=False, default="sampled", choices=("sampled", "continuous")),
        _Key("rotation_vector_rad", "vec", (3,), required=False, default=None),
        _Key("euler_xyz_rad", "vec", (3,), required=False, default=None),
    ],
    "control": [
        _Key("kappa", "float", check=_pos, expect="> 0"),
        _Key("k11", "float", check=_pos, expect="> 0"),
        _Key("k12", "float", check=_pos, expect="> 0"),
        _Key("k21", "float", check=_pos, expect="> 0"),
        _Key("k22", "float", check=_pos, expect="> 0"),
        _Key("a", "vec", (3,), expect="a1 > a2 > a3 >= 1"),
        _Key("frame", "str", required=False, default="inertial", choices=("inertial", "literal", "body")),
        _Key("gravity_compensation", "bool", required=False, default=False),
        _Key("feedforward", "bool", required=False, default=False),
        _Key("max_force_N", "float", required=False, default=None, check=_pos, expect="> 0 (N)"),
        _Key("max_torque_Nm", "float", required=False, default=None, check=_pos, expect="> 0 (N m)"),
        _Key("saturation", "str", required=False, default="norm", choices=("norm", "per_axis")),
    ],
    "sensors": [
        _Key("model", "str", required=False, default="pose", choices=("pose", "se3_log")),
        _Key("sigma_theta_rad", "float", check=_sigma, expect=_SIGMA_RANGE),
        _Key("sigma_r_m", "float", check=_sigma, expect=_SIGMA_RANGE),
        _Key("sigma_omega_rps", "float", check=_sigma, expect=_SIGMA_RANGE),
        _Key("sigma_v_mps", "float", check=_sigma, expect=_SIGMA_RANGE),
        _Key("bias", "vec", (12,), required=False, default=None, expect="12 numbers [Theta; r; omega; v]"),
    ],
    "process_noise": [
        _Key("sigma_theta_rad", "float", check=_sigma, expect=_SIGMA_RANGE),
        _Key("sigma_r_m", "float", check=_sigma, expect=_SIGMA_RANGE),
        _Key("sigma_omega_rps", "float", check=_sigma, expect=_SIGMA_RANGE),
        _Key("sigma_v_mps", "float", check=_sigma, expect=_SIGMA_RANGE),
        _Key("truth", "bool", required=False, default=False),
    ],
    "filter": [
        _Key("nav", "str", required=False, default="ukf", choices=("ukf", "truth")),
        _Key("type", "str", required=False, default="ukf", choices=("ukf", "ekf", "iekf")),
        _Key("alpha", "float", required=False, default=1e-3, check=_alpha, expect="in [1e-6, 1]"),
        _Key("method", "str", required=False, default="rkmk4", choices=("rkmk4", "lgvi")),
        _Key("substeps", "int", required=False, default=1, check=lambda x: x >= 1, expect=">= 1"),
        _Key("gate_probability", "float", required=False, default=None, expect="in (0, 1)"),
        _Key("reject_stale", "bool", required=False, default=True),
        _Key(
            "gate_recovery_after", "int", required=False, default=300, check=lambda x: x >= 0, expect=">= 0"
        ),
        _Key("sigma0_theta_rad", "float", check=_sigma, expect=_SIGMA_RANGE),
        _Key("sigma0_r_m", "float", check=_sigma, expect=_SIGMA_RANGE),
        _Key("sigma0_omega_rps", "float", check=_sigma, expect=_SIGMA_RANGE),
        _Key("sigma0_v_mps", "float", check=_sigma, expect=_SIGMA_RANGE),
    ],
    "faults": [
        _Key("dropout_probability", "float", required=False, default=0.0, check=_prob, expect="in [0, 1)"),
        _Key("outlier_probability", "float", required=False, default=0.0, check=_prob, expect="in [0, 1)"),
        _Key("outlier_sigma", "float", required=False, default=20.0, check=_sigma, expect=_SIGMA_RANGE),
        _Key("stuck_start_s", "float", required=False, default=None, check=_nonneg, expect=">= 0"),
        _Key("stuck_duration_s", "float", required=False, default=0.0, check=_nonneg, expect=">= 0"),
        _Key("burst_start_s", "float", required=False, default=None, check=_nonneg, expect=">= 0"),
        _Key("burst_duration_s", "float", required=False, default=0.0, check=_nonneg, expect=">= 0"),
        _Key("burst_factor", "float", required=False, default=10.0, check=_sigma, expect=_SIGMA_RANGE),
    ],
    "dispersions": [
        _Key("sigma_theta_rad", "float", required=False, default=0.0, check=_nonneg, expect=">= 0"),
        _Key("sigma_r_m", "float", required=False, default=0.0, check=_nonneg, expect=">= 0"),
        _Key("sigma_omega_rps", "float", required=False, default=0.0, check=_nonneg, expect=">= 0"),
        _Key("sigma_v_mps", "float", required=False, default=0.0, check=_nonneg, expect=">= 0"),
        _Key("mass_rel", "float", required=False, default=0.0, check=_prob, expect="in [0, 1)"),
        _Key("inertia_rel", "float", required=False, default=0.0, check=_prob, expect="in [0, 1)"),
        _Key("c20_rel", "float", required=False, default=0.0, check=_prob, expect="in [0, 1)"),
        _Key("c22_rel", "float", required=False, default=0.0, check=_prob, expect="in [0, 1)"),
        _Key("mu_rel", "float", required=False, default=0.0, check=_prob, expect="in [0, 1)"),
        _Key(
            "retention", "str", required=False, default="decimated", choices=("summary", "decimated", "full")
        ),
    ],
}

_SCHEMA["srp"] = [
    _Key("model", "str", required=False, default="none", choices=("none", "cannonball", "box")),
    _Key("area_m2", "float", required=False, default=1.0, check=_pos, expect="> 0 (m^2)"),
    _Key("cr", "float", required=False, default=1.3, check=lambda x: 0 <= x <= 2, expect="in [0, 2]"),
    _Key(
        "size_m", "vec", (3,), required=False, default=None, check=_pos, expect="box sides lx, ly, lz > 0 (m)"
    ),
    _Key("specular", "float", required=False, default=0.1, check=lambda x: 0 <= x <= 1, expect="in [0, 1]"),
    _Key("diffuse", "float", required=False, default=0.2, check=lambda x: 0 <= x <= 1, expect="in [0, 1]"),
    _Key(
        "sun_direction", "vec", (3,), required=False, default=None, expect="unit vector toward the sun in N"
    ),
    _Key("distance_au", "float", required=False, default=1.0, check=_pos, expect="> 0 (AU)"),
]

_OPTIONAL_TABLES = {"faults", "dispersions", "srp"}


def _fmt_expected(key: _Key) -> str:
    if key.kind == "vec":
        base = f"a list of {key.shape[0]} numbers"
    elif key.kind == "float":
        base = "a number"
    elif key.kind == "int":
        base = "an integer"
    elif key.kind == "bool":
        base = "true or false"
    else:
        base = "a string"
        if key.choices:
            base = "one of " + ", ".join(repr(c) for c in key.choices)
    return base + (f" ({key.expect})" if key.expect else "")


def _where(table: str, name: str) -> str:
    return f"[{table}] {name}" if table else name


def _convert(value: Any, key: _Key, table: str, raw_name: str) -> Any:
    where = _where(table, raw_name)
    expected = _fmt_expected(key)
    if key.kind == "bool":
        if not isinstance(value, bool):
            raise ScenarioError(f"{where}: expected {expected}, got {value!r}")
        return value
    if key.kind == "str":
        if not isinstance(value, str):
            raise ScenarioError(f"{where}: expected {expected}, got {value!r}")
        if key.choices and value not in key.choices:
            raise ScenarioError(f"{where}: expected {expected}, got {value!r}")
        return value
    if key.kind == "int":
        if isinstance(value, bool) or not isinstance(value, int):
            raise ScenarioError(f"{where}: expected {expected}, got {value!r}")
        return value
    if key.kind == "float":
        if isinstance(value, bool) or not isinstance(value, int | float):
            raise ScenarioError(f"{where}: expected {expected}, got {value!r}")
        x = float(value)
        if not math.isfinite(x):
            raise ScenarioError(f"{where}: expected a finite number, got {value!r}")
        return x
    # vec
    if (
        key.name == "inertia_kgm2"
        and isinstance(value, list)
        and len(value) == 3
        and all(isinstance(row, list) for row in value)
    ):
        shape: tuple[int, ...] = (3, 3)
    else:
        shape = key.shape
    try:
        if not isinstance(value, list) or any(isinstance(v, bool | str) for v in np.ravel(value)):
            raise TypeError
        arr = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        raise ScenarioError(f"{where}: expected {expected}, got {value!r}") from None
    if arr.shape != shape:
        raise ScenarioError(f"{where}: expected {expected}, got shape {arr.shape}")
    if not np.all(np.isfinite(arr)):
        raise ScenarioError(f"{where}: expected finite numbers, got {value!r}")
    return arr


def _parse_table(raw: Mapping[str, Any], table: str) -> dict[str, Any]:
    keys = _SCHEMA[table]
    out: dict[str, Any] = {}
    consumed: set[str] = set()
    for key in keys:
        base, alts = key.base_and_units()
        present = [(base + s, f) for s, f in alts.items() if base + s in raw]
        if len(present) > 1:
            names = " and ".join(n for n, _ in present)
            raise ScenarioError(f"{_where(table, base)}: give one of {names}, not both")
        if not present:
            if key.required:
                forms = " or ".join(base + s for s in alts)
                raise ScenarioError(f"{_where(table, forms)}: missing; expected {_fmt_expected(key)}")
            out[key.name] = copy.deepcopy(key.default)
            continue
        raw_name, factor = present[0]
        consumed.add(raw_name)
        value = _convert(raw[raw_name], key, table, raw_name)
        if factor != 1.0:
            value = value * factor
        if key.check is not None and not key.check(value):
            raise ScenarioError(
                f"{_where(table, raw_name)}: expected {_fmt_expected(key)}, got {raw[raw_name]!r}"
            )
        out[key.name] = value
    unknown = sorted(set(raw) - consumed - (set(_SCHEMA) if table == "" else set()))
    if unknown:
        known = ", ".join(k.name for k in keys)
        raise ScenarioError(f"{_where(table, unknown[0])}: unknown key; this table takes {known}")
    return out


def _is_spd(M: np.ndarray) -> bool:
    if not np.allclose(M, M.T, rtol=0, atol=1e-9 * (1 + np.abs(M).max())):
        return False
    try:
        np.linalg.cholesky(M)
    except np.linalg.LinAlgError:
        return False
    return True


def _validate(cfg: dict[str, Any]) -> None:
    """Cross-key checks: the ones a single key cannot make."""
    top = cfg
    ratio = top["filter_dt_s"] / top["truth_dt_s"]
    if abs(ratio - round(ratio)) > 1e-9 * ratio or round(ratio) < 1:
        raise ScenarioError(
            f"filter_dt_s: expected a whole multiple of truth_dt_s ({top['truth_dt_s']} s), "
            f"got {top['filter_dt_s']}"
        )
    if top["duration_s"] < top["filter_dt_s"]:
        raise ScenarioError("duration_s: expected at least one filter step (>= filter_dt_s)")
    if top["duration_s"] / top["filter_dt_s"] > MAX_FILTER_STEPS:
        raise ScenarioError(
            f"duration_s: expected at most {MAX_FILTER_STEPS} filter steps (duration_s / filter_dt_s), "
            f"got {top['duration_s'] / top['filter_dt_s']:.3g}"
        )
    body = cfg["body"]
    a, b, c = body["semi_axes_m"]
    if not (a >= b >= c > 0):
        raise ScenarioError(
            "[body] semi_axes_m: expected a >= b >= c > 0 (x longest, z shortest), "
            f"got {[float(a), float(b), float(c)]}"
        )
    if (body["spin_rate_rps"] is None) == (body["spin_period_s"] is None):
        raise ScenarioError("[body] spin_rate_rps or spin_period_h: give exactly one")
    if body["spin_rate_rps"] is None:
        body["spin_rate_rps"] = 2.0 * math.pi / body["spin_period_s"]
    grav = cfg["gravity"]
    model = grav["model"]
    if model == "degree2":
        if grav["from_ellipsoid"]:
            if any(grav[k] is not None for k in ("c20", "c22", "r_ref_m")):
                raise ScenarioError(
                    "[gravity] from_ellipsoid: give either from_ellipsoid = true or c20, c22, r_ref_m"
                )
        else:
            for k in ("c20", "c22", "r_ref_m"):
                if grav[k] is None:
                    raise ScenarioError(
                        f"[gravity] {k}: missing; the degree2 model needs c20, c22 and r_ref_m"
                    )
    if model in ("spherical_harmonics", "polyhedron") and not grav["file"]:
        raise ScenarioError(f"[gravity] file: missing; the {model} model reads its data from a file")
    sc = cfg["spacecraft"]
    J = sc["inertia_kgm2"]
    J = np.diag(J) if J.shape == (3,) else J
    if not _is_spd(J):
        what = "eigenvalues " + str(np.linalg.eigvalsh(0.5 * (J + J.T)).round(6).tolist())
        if not np.allclose(J, J.T, rtol=0, atol=1e-9 * (1 + np.abs(J).max())):
            what = "a matrix that is not symmetric"
        raise ScenarioError(
            f"[spacecraft] inertia_kgm2: expected a symmetric positive-definite inertia, got {what}"
        )
    ev = np.linalg.eigvalsh(J)
    if ev[0] + ev[1] < ev[2] * (1 - 1e-12):
        raise ScenarioError(
            "[spacecraft] inertia_kgm2: principal moments violate the triangle inequality (J1 + J2 >= J3)"
        )
    sc["inertia_kgm2"] = J
    ini = cfg["initial"]
    if (ini["v_mps"] is None) == (ini["v_circular_factor"] is None):
        raise ScenarioError("[initial] v_mps or v_circular_factor: give exactly one")
    if (ini["rotation_vector_rad"] is None) == (ini["euler_xyz_rad"] is None):
        raise ScenarioError("[initial] rotation_vector_deg or euler_xyz_deg: give exactly one")
    if np.linalg.norm(ini["r_m"]) <= a:
        raise ScenarioError(f"[initial] r_m: expected a position outside the body (|r| > {a} m)")
    gd = cfg["guidance"]
    if (gd["rotation_vector_rad"] is None) == (gd["euler_xyz_rad"] is None):
        raise ScenarioError("[guidance] rotation_vector_deg or euler_xyz_deg: give exactly one")
    if gd["mode"] == "hover":
        if gd["point_m"] is None:
            raise ScenarioError("[guidance] point_m: missing; hover guidance needs the hover point")
        if np.linalg.norm(gd["point_m"]) <= a:
            raise ScenarioError(f"[guidance] point_m: expected a point outside the body (|p| > {a} m)")
    else:
        if gd["a_m"] is None:
            raise ScenarioError("[guidance] a_m: missing; orbit guidance needs the semi-major axis")
        if gd["a_m"] * (1 - gd["e"]) <= a:
            raise ScenarioError("[guidance] a_m: the reference orbit's periapsis must lie outside the body")
    ctl = cfg["control"]
    a1, a2, a3 = ctl["a"]
    if not (a1 > a2 > a3 >= 1):
        raise ScenarioError(
            f"[control] a: expected a1 > a2 > a3 >= 1, got {[float(a1), float(a2), float(a3)]}"
        )
    flt = cfg["filter"]
    gp = flt["gate_probability"]
    if gp is not None and not (0 < gp < 1):
        raise ScenarioError(f"[filter] gate_probability: expected a number in (0, 1), got {gp}")
    srp = cfg["srp"]
    if srp["model"] != "none":
        if srp["sun_direction"] is None or not np.linalg.norm(srp["sun_direction"]) > 0:
            raise ScenarioError(
                "[srp] sun_direction: missing; expected a non-zero vector toward the sun in N"
            )
        if srp["model"] == "box" and srp["size_m"] is None:
            raise ScenarioError("[srp] size_m: missing; the box model needs its sides lx, ly, lz")
        if srp["specular"] + srp["diffuse"] > 1:
            raise ScenarioError("[srp] specular, diffuse: expected specular + diffuse <= 1")
    if cfg["sensors"]["bias"] is None:
        cfg["sensors"]["bias"] = np.zeros(12)


@dataclass
class Scenario:
    """A validated scenario in SI units. ``config`` holds the tables; ``source`` the file it came from."""

    config: dict[str, Any]
    source: str = "<dict>"
    raw: dict[str, Any] = field(default_factory=dict, repr=False)

    @property
    def name(self) -> str:
        return str(self.config["name"])

    @classmethod
    def load(cls, name_or_path: str | Path) -> Scenario:
        """Load a scenario by name (``"bennu"``, ``"pan"``, ``"bennu_realistic"``) or by file path."""
        path = Path(name_or_path)
        if not path.suffix and not path.exists():
            candidate = scenario_dir() / f"{name_or_path}.toml"
            if candidate.exists():
                path = candidate
            else:
                known = ", ".join(list_scenarios())
                raise ScenarioError(
                    f"scenario {str(name_or_path)!r}: no such file or built-in scenario ({known})"
                )
        if not path.exists():
            raise ScenarioError(f"scenario file {str(path)!r}: no such file")
        try:
            raw = tomllib.loads(path.read_text())
        except tomllib.TOMLDecodeError as exc:
            raise ScenarioError(f"{path}: not valid TOML: {exc}") from None
        try:
            return cls.from_dict(raw, source=str(path))
        except ScenarioError as exc:
            raise ScenarioError(f"{path.name}: {exc}") from None

    @classmethod
    def from_dict(cls, raw: Mapping[str, Any], source: str = "<dict>") -> Scenario:
        """Validate a scenario given as nested dictionaries (the TOML structure)."""
        if not isinstance(raw, Mapping):
            raise ScenarioError("scenario: expected a table of tables")
        unknown = sorted(k for k in raw if isinstance(raw[k], Mapping) and k not in _SCHEMA)
        if unknown:
            tables = ", ".join(f"[{t}]" for t in _SCHEMA if t)
            raise ScenarioError(f"[{unknown[0]}]: unknown table; a scenario has {tables}")
        cfg: dict[str, Any] = _parse_table({k: v for k, v in raw.items() if not isinstance(v, Mapping)}, "")
        for table in _SCHEMA:
            if not table:
                continue
            sub = raw.get(table)
            if sub is None:
                if table in _OPTIONAL_TABLES:
                    sub = {}
                else:
                    raise ScenarioError(f"[{table}]: missing table")
            if not isinstance(sub, Mapping):
                raise ScenarioError(f"[{table}]: expected a table, got {sub!r}")
            paths = {k: v for k, v in sub.items() if table == "dispersions" and "." in k}
            cfg[table] = _parse_table({k: v for k, v in sub.items() if k not in paths}, table)
            if table == "dispersions":  # "table.key" entries disperse any key: tse3gnc.dispersions
                cfg[table]["paths"] = copy.deepcopy(paths)
        _validate(cfg)
        return cls(config=cfg, source=source, raw=copy.deepcopy(dict(raw)))

    def with_overrides(self, **tables: Mapping[str, Any]) -> Scenario:
        """A copy with keys replaced, e.g. ``s.with_overrides(filter={"nav": "truth"})`` (raw units)."""
        raw = copy.deepcopy(self.raw)
        for table, values in tables.items():
            if table == "top":
                raw.update(values)
                continue
            raw.setdefault(table, {})
            for k, v in values.items():
                # Replace any alternative-unit spelling of the same key.
                for alt in list(raw[table]):
                    if _same_base(alt, k):
                        del raw[table][alt]
                raw[table][k] = v
        return Scenario.from_dict(raw, source=self.source)


def _same_base(a: str, b: str) -> bool:
    def base(n: str) -> str:
        for alts in _UNITS.values():
            for s in alts:
                if n.endswith(s):
                    return n[: -len(s)]
        return n

    return base(a) == base(b)


def scenario_dir() -> Path:
    """The folder of the built-in scenarios (``scenarios/`` in a checkout, or the installed copy)."""
    here = Path(__file__).resolve().parent
    for candidate in (here / "scenarios", here.parent.parent / "scenarios"):
        if candidate.is_dir():
            return candidate
    return here / "scenarios"


def list_scenarios() -> list[str]:
    return sorted(p.stem for p in scenario_dir().glob("*.toml"))

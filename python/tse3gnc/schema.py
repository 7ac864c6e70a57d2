"""The scenario schema: every TOML table and key, its type, shape, unit and, where the key goes straight into
the closed-loop configuration, the C++ field it sets (``field``).

The ranges of the closed-loop configuration are checked once, in C++ (``sim::first_invalid``,
cpp/include/tse3gnc/sim/config.hpp); this module checks what TOML can get wrong (types, shapes, units,
unknown keys) and the ranges of the parameters the C++ objects check at construction (gravity, orbit, SRP).
tse3gnc.config.toml_key maps a C++ field back to its TOML key. docs/design.md lists the keys and units.
"""

from __future__ import annotations

import copy
import math
from collections.abc import Mapping
from typing import Any

import numpy as np

from .keys import Key
from .schema_optical import OPTICAL

__all__ = ["Key", "OPTIONAL_TABLES", "PATH_TABLES", "SCHEMA", "ScenarioError", "parse_table", "same_base"]

_DEG = math.pi / 180.0


class ScenarioError(ValueError):
    """A scenario file or dictionary is malformed; the message names the key and the expected form."""


# Unit suffixes: canonical suffix -> {alternative suffix: factor to the canonical unit}.
_UNITS: dict[str, dict[str, float]] = {
    # gyro densities: angle random walk rad/s^0.5 (deg/sqrt(h)), rate random walk rad/s^1.5 (deg/h/sqrt(h))
    "_rad_rts": {"_rad_rts": 1.0, "_deg_rth": _DEG / 60.0},
    "_rps_rts": {"_rps_rts": 1.0, "_dph_rth": _DEG / 3600.0 / 60.0},
    "_m": {"_m": 1.0, "_km": 1e3},
    "_mps": {"_mps": 1.0, "_kmps": 1e3},
    "_rad": {"_rad": 1.0, "_deg": _DEG, "_arcsec": _DEG / 3600.0},
    "_rps": {"_rps": 1.0, "_dps": _DEG, "_dph": _DEG / 3600.0},
    "_s": {"_s": 1.0, "_min": 60.0, "_h": 3600.0},
}


def split_units(name: str) -> tuple[str, dict[str, float]]:
    """(base name, {suffix: factor}) of a canonical key name; ({"": 1}) for a key without a unit."""
    for suffix, alts in _UNITS.items():
        if name.endswith(suffix):
            return name[: -len(suffix)], alts
    return name, {"": 1.0}


def _base(name: str) -> str:
    for alts in _UNITS.values():
        for s in alts:
            if name.endswith(s):
                return name[: -len(s)]
    return name


def same_base(a: str, b: str) -> bool:
    """True if a and b are spellings of one key in different units (``r_m``, ``r_km``)."""
    return _base(a) == _base(b)


def _pos(x: Any) -> bool:
    return bool(np.all(np.asarray(x) > 0))


def _prob(x: Any) -> bool:
    return 0.0 <= float(x) < 1.0


def _unit(x: Any) -> bool:
    return 0.0 <= float(x) <= 1.0


def _sigmas(prefix: str) -> list[Key]:
    return [Key(f"{prefix}{q}", "float") for q in ("theta_rad", "r_m", "omega_rps", "v_mps")]


_ATTITUDE = [
    Key("rotation_vector_rad", "vec", (3,), required=False),
    Key("euler_xyz_rad", "vec", (3,), required=False, expect="extrinsic x-y-z angles, R = Rz Ry Rx"),
]

SCHEMA: dict[str, list[Key]] = {
    "": [
        Key("name", "str"),
        Key("description", "str", required=False, default=""),
        Key("duration_s", "float", field="duration"),
        Key("truth_dt_s", "float", field="truth_dt"),
        Key("filter_dt_s", "float", field="filter_dt"),
        Key("on_collision", "str", required=False, default="stop", choices=("stop", "flag")),
    ],
    "body": [
        Key("name", "str", required=False, default="body"),
        Key("mu", "float", check=_pos, expect="> 0 (m^3/s^2)"),
        Key("semi_axes_m", "vec", (3,), check=_pos, expect="3 positive numbers a >= b >= c (metres)"),
        Key("spin_rate_rps", "float", required=False, expect="rad/s about z"),
        Key("spin_period_s", "float", required=False, check=_pos, expect="> 0"),
    ],
    "gravity": [
        Key(
            "model",
            "str",
            choices=("point_mass", "degree2", "exact_ellipsoid", "spherical_harmonics", "polyhedron"),
        ),
        Key("c20", "float", required=False),
        Key("c22", "float", required=False),
        Key("r_ref_m", "float", required=False, check=_pos, expect="> 0"),
        Key("from_ellipsoid", "bool", required=False, default=False),
        Key("file", "str", required=False),
    ],
    "spacecraft": [
        Key("mass_kg", "float"),
        Key("inertia_kgm2", "vec", (3,), expect="3 principal moments or a 3x3 matrix (kg m^2)"),
    ],
    "initial": [
        Key("r_m", "vec", (3,)),
        Key("v_mps", "vec", (3,), required=False, expect="inertial velocity (m/s)"),
        Key("v_circular_factor", "vec", (3,), required=False),
        *_ATTITUDE,
        Key("omega_rps", "vec", (3,)),
    ],
    "guidance": [
        Key("mode", "str", choices=("hover", "orbit")),
        Key("point_m", "vec", (3,), required=False),
        Key("frame", "str", required=False, default="body", choices=("body", "inertial")),
        Key("a_m", "float", required=False, check=_pos, expect="> 0"),
        Key("e", "float", required=False, default=0.0, check=_prob, expect="in [0, 1)"),
        Key("i_rad", "float", required=False, default=0.0),
        Key("raan_rad", "float", required=False, default=0.0),
        Key("argp_rad", "float", required=False, default=0.0),
        Key("m0_rad", "float", required=False, default=0.0),
        Key("samples", "int", required=False, default=3600, check=lambda x: x >= 8, expect=">= 8"),
        Key("selection", "str", required=False, default="sampled", choices=("sampled", "continuous")),
        *_ATTITUDE,
    ],
    "control": [
        *(Key(k, "float", field=f"gains.{k}") for k in ("kappa", "k11", "k12", "k21", "k22")),
        Key("a", "vec", (3,), expect="a1 > a2 > a3 >= 1"),
        Key("frame", "str", required=False, default="inertial", choices=("inertial", "literal", "body")),
        Key(
            "gravity_compensation",
            "bool",
            required=False,
            default=False,
            field="control.gravity_compensation",
        ),
        Key("feedforward", "bool", required=False, default=False, field="control.feedforward"),
        Key("max_force_N", "float", required=False, default=math.inf, field="control.max_force"),
        Key("max_torque_Nm", "float", required=False, default=math.inf, field="control.max_torque"),
        Key("saturation", "str", required=False, default="norm", choices=("norm", "per_axis")),
    ],
    "sensors": [
        Key("model", "str", required=False, default="pose", choices=("pose", "se3_log")),
        *_sigmas("sigma_"),
        Key("bias", "vec", (12,), required=False, expect="12 numbers [Theta; r; omega; v]"),
    ],
    "process_noise": [*_sigmas("sigma_"), Key("truth", "bool", required=False, default=False)],
    "filter": [
        # "ukf" is the former name of "estimate" (navigate on the filter's estimate, whatever the filter).
        Key("nav", "str", required=False, default="estimate", choices=("estimate", "truth", "ukf")),
        Key("type", "str", required=False, default="ukf", choices=("ukf", "ekf", "iekf")),
        Key("alpha", "float", required=False, default=1e-3, field="alpha"),
        Key("method", "str", required=False, default="rkmk4", choices=("rkmk4", "lgvi")),
        Key("substeps", "int", required=False, default=1, field="substeps"),
        Key("gate_probability", "float", required=False, default=0.0, field="gate_probability"),
        Key("reject_stale", "bool", required=False, default=True, field="reject_stale"),
        Key("gate_recovery_after", "int", required=False, default=300, field="gate_recovery_after"),
        *_sigmas("sigma0_"),
    ],
    "faults": [
        *(
            Key(k, "float", required=False, default=d, field=f"faults.{k}")
            for k, d in (("dropout_probability", 0.0), ("outlier_probability", 0.0), ("outlier_sigma", 20.0))
        ),
        Key("stuck_start_s", "float", required=False, default=-1.0, field="faults.stuck_start"),
        Key("stuck_duration_s", "float", required=False, default=0.0, field="faults.stuck_duration"),
        Key("burst_start_s", "float", required=False, default=-1.0, field="faults.burst_start"),
        Key("burst_duration_s", "float", required=False, default=0.0, field="faults.burst_duration"),
        Key("burst_factor", "float", required=False, default=10.0, field="faults.burst_factor"),
    ],
    "dispersions": [
        *(
            Key(k, "float", required=False, default=0.0, check=lambda x: x >= 0, expect=">= 0")
            for k in ("sigma_theta_rad", "sigma_r_m", "sigma_omega_rps", "sigma_v_mps")
        ),
        *(
            Key(f"{k}_rel", "float", required=False, default=0.0, check=_prob, expect="in [0, 1)")
            for k in ("mass", "inertia", "c20", "c22", "mu")
        ),
        # What a campaign store keeps of each run's time series (tse3gnc.campaign).
        Key(
            "retention", "str", required=False, default="decimated", choices=("summary", "decimated", "full")
        ),
    ],
    "srp": [
        # "plates" (flat plates; a box of sides size_m) is the C++ srp::Plates and Python SrpPlates; "box" is
        # its former name.
        Key("model", "str", required=False, default="none", choices=("none", "cannonball", "plates", "box")),
        Key("area_m2", "float", required=False, default=1.0, check=_pos, expect="> 0 (m^2)"),
        Key("cr", "float", required=False, default=1.3, check=lambda x: 0 <= x <= 2, expect="in [0, 2]"),
        Key("size_m", "vec", (3,), required=False, check=_pos, expect="box sides lx, ly, lz > 0 (m)"),
        Key("specular", "float", required=False, default=0.1, check=_unit, expect="in [0, 1]"),
        Key("diffuse", "float", required=False, default=0.2, check=_unit, expect="in [0, 1]"),
        Key("sun_direction", "vec", (3,), required=False, expect="unit vector toward the sun in N"),
        Key("distance_au", "float", required=False, default=1.0),
    ],
    "optical": OPTICAL,  # optical navigation (issue 15): tse3gnc.schema_optical, tse3gnc.optical
}

OPTIONAL_TABLES = {"faults", "dispersions", "srp", "optical"}
#: Tables that also take quoted dotted keys ("table.key" = { normal = ... }: a dispersion of any scenario key,
#: tse3gnc.dispersions), gathered as given under "paths".
PATH_TABLES = {"dispersions"}


def expected_form(key: Key) -> str:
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


def where(table: str, name: str) -> str:
    return f"[{table}] {name}" if table else name


def _convert(value: Any, key: Key, table: str, raw_name: str) -> Any:
    bad = ScenarioError(f"{where(table, raw_name)}: expected {expected_form(key)}, got {value!r}")
    if key.kind == "bool":
        if not isinstance(value, bool):
            raise bad
        return value
    if key.kind == "str":
        if not isinstance(value, str) or (key.choices and value not in key.choices):
            raise bad
        return value
    if key.kind == "int":
        if isinstance(value, bool) or not isinstance(value, int):
            raise bad
        return value
    if key.kind == "float":
        if isinstance(value, bool) or not isinstance(value, int | float):
            raise bad
        if not math.isfinite(float(value)):
            raise ScenarioError(f"{where(table, raw_name)}: expected a finite number, got {value!r}")
        return float(value)
    # vec: a list (of lists for a 3x3 inertia) of real numbers
    shape = key.shape
    if (
        key.name == "inertia_kgm2"
        and isinstance(value, list)
        and value
        and all(isinstance(r, list) for r in value)
    ):
        shape = (3, 3)
    try:
        flat = list(np.ravel(np.asarray(value, dtype=object))) if isinstance(value, list) else None
        if flat is None or any(isinstance(v, bool | str | complex | np.complexfloating) for v in flat):
            raise TypeError
        arr = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        raise bad from None
    if arr.shape != shape:
        raise ScenarioError(f"{where(table, raw_name)}: expected {expected_form(key)}, got shape {arr.shape}")
    if not np.all(np.isfinite(arr)):
        raise ScenarioError(f"{where(table, raw_name)}: expected finite numbers, got {value!r}")
    return arr


def parse_table(raw: Mapping[str, Any], table: str) -> dict[str, Any]:
    """A table's keys in canonical SI names and units, defaults filled in; raw spellings in ``"_raw"``; for
    a table of PATH_TABLES its dotted keys, unparsed, in ``"paths"`` (tse3gnc.dispersions parses them)."""
    keys = SCHEMA[table]
    out: dict[str, Any] = {"_raw": {}}
    if table in PATH_TABLES:
        out["paths"] = {k: copy.deepcopy(v) for k, v in raw.items() if "." in k}
        raw = {k: v for k, v in raw.items() if "." not in k}
    consumed: set[str] = set()
    for key in keys:
        base, alts = split_units(key.name)
        present = [(base + s, f) for s, f in alts.items() if base + s in raw]
        if len(present) > 1:
            names = " and ".join(n for n, _ in present)
            raise ScenarioError(f"{where(table, base)}: give one of {names}, not both")
        if not present:
            if key.required:
                forms = " or ".join(base + s for s in alts)
                raise ScenarioError(f"{where(table, forms)}: missing; expected {expected_form(key)}")
            out[key.name] = copy.deepcopy(key.default)
            continue
        raw_name, factor = present[0]
        consumed.add(raw_name)
        value = _convert(raw[raw_name], key, table, raw_name)
        if factor != 1.0:
            value = value * factor
        if key.check is not None and not key.check(value):
            raise ScenarioError(
                f"{where(table, raw_name)}: expected {expected_form(key)}, got {raw[raw_name]!r}"
            )
        out[key.name] = value
        out["_raw"][key.name] = (raw_name, raw[raw_name])
    unknown = sorted(set(raw) - consumed - (set(SCHEMA) if table == "" else set()))
    if unknown:
        known = ", ".join(k.name for k in keys)
        raise ScenarioError(f"{where(table, unknown[0])}: unknown key; this table takes {known}")
    return out

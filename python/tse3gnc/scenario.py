"""Scenario files: TOML, validated on load, converted once to SI (docs/design.md sections 2, 9, 10).

A scenario is a TOML file with the tables ``[body]``, ``[gravity]``, ``[spacecraft]``, ``[initial]``,
``[guidance]``, ``[control]``, ``[sensors]``, ``[process_noise]``, ``[filter]`` and optionally ``[faults]``,
``[dispersions]`` and ``[srp]`` (the keys: tse3gnc.schema). Keys carry their unit as a suffix (``r_m``,
``omega_dps``); where a key accepts another unit the alternative suffix is converted at load time (``r_km``,
``spin_period_h``, ``rotation_vector_rad``). A loaded Scenario holds one frozen dataclass per table
(``scenario.body.mu``, ``scenario.filter.nav``), in SI. Every error names the table, the key and the
expected form; the closed-loop ranges are checked by the C++ configuration (tse3gnc.config).
"""

from __future__ import annotations

import copy
import dataclasses
import tomllib
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import numpy as np

from . import config as _config
from . import optical as _optical
from .schema import OPTIONAL_TABLES, PATH_TABLES, SCHEMA, ScenarioError, parse_table, same_base

__all__ = ["Scenario", "ScenarioError", "TABLES", "scenario_dir", "list_scenarios"]


def _table_class(table: str) -> type:
    name = "".join(p.capitalize() for p in (table or "top").split("_"))
    fields = [(k.name, Any) for k in SCHEMA[table]] + ([("paths", Any)] if table in PATH_TABLES else [])
    return dataclasses.make_dataclass(name, fields, frozen=True)


#: One frozen dataclass per TOML table (attributes: the canonical key names, in SI).
TABLES: dict[str, type] = {t: _table_class(t) for t in SCHEMA}


def _exactly_one(table: dict[str, Any], a: str, b: str, where: str) -> None:
    if (table[a] is None) == (table[b] is None):
        raise ScenarioError(f"{where}: give exactly one")


def _validate(cfg: dict[str, Any]) -> None:
    """Cross-key checks the single keys cannot make and the C++ configuration does not see."""
    body = cfg["body"]
    a, b, c = body["semi_axes_m"]
    if not (a >= b >= c > 0):  # the small-body frame's convention: x longest, z shortest
        raise ScenarioError(
            "[body] semi_axes_m: expected a >= b >= c > 0 (x longest, z shortest), "
            f"got {[float(a), float(b), float(c)]}"
        )
    _exactly_one(body, "spin_rate_rps", "spin_period_s", "[body] spin_rate_rps or spin_period_h")
    if body["spin_rate_rps"] is None:
        body["spin_rate_rps"] = 2.0 * np.pi / body["spin_period_s"]
    grav = cfg["gravity"]
    if grav["model"] == "degree2":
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
    if grav["model"] in ("spherical_harmonics", "polyhedron") and not grav["file"]:
        raise ScenarioError(f"[gravity] file: missing; the {grav['model']} model reads its data from a file")
    ini, gd = cfg["initial"], cfg["guidance"]
    _exactly_one(ini, "v_mps", "v_circular_factor", "[initial] v_mps or v_circular_factor")
    _exactly_one(
        ini, "rotation_vector_rad", "euler_xyz_rad", "[initial] rotation_vector_deg or euler_xyz_deg"
    )
    _exactly_one(
        gd, "rotation_vector_rad", "euler_xyz_rad", "[guidance] rotation_vector_deg or euler_xyz_deg"
    )
    if gd["mode"] == "hover" and gd["point_m"] is None:
        raise ScenarioError("[guidance] point_m: missing; hover guidance needs the hover point")
    if gd["mode"] == "orbit" and gd["a_m"] is None:
        raise ScenarioError("[guidance] a_m: missing; orbit guidance needs the semi-major axis")
    srp = cfg["srp"]
    if srp["model"] != "none":
        if srp["sun_direction"] is None or not np.linalg.norm(srp["sun_direction"]) > 0:
            raise ScenarioError(
                "[srp] sun_direction: missing; expected a non-zero vector toward the sun in N"
            )
        if srp["model"] in ("plates", "box") and srp["size_m"] is None:
            raise ScenarioError("[srp] size_m: missing; the plates model needs the box sides lx, ly, lz")
        if srp["specular"] + srp["diffuse"] > 1:
            raise ScenarioError("[srp] specular, diffuse: expected specular + diffuse <= 1")


def _frozen(table: str, values: dict[str, Any]) -> Any:
    cls = TABLES[table]
    return cls(**{f.name: values[f.name] for f in dataclasses.fields(cls)})


@dataclasses.dataclass(frozen=True)
class Scenario:
    """A validated scenario in SI units: one dataclass per TOML table; ``source`` the file it came from."""

    top: Any
    body: Any
    gravity: Any
    spacecraft: Any
    initial: Any
    guidance: Any
    control: Any
    sensors: Any
    process_noise: Any
    filter: Any
    faults: Any
    dispersions: Any
    srp: Any
    optical: Any = None  # the [optical] table, None without one (tse3gnc.optical)
    source: str = "<dict>"
    raw: dict[str, Any] = dataclasses.field(default_factory=dict, repr=False, compare=False)
    tables: dict[str, Any] = dataclasses.field(default_factory=dict, repr=False, compare=False)

    @property
    def name(self) -> str:
        return str(self.tables["name"])

    @property
    def config(self) -> dict[str, Any]:
        """The tables as plain nested dictionaries (a copy; top-level keys at the top)."""
        return {
            k: ({n: x for n, x in v.items() if n != "_raw"} if isinstance(v, dict) else v)
            for k, v in copy.deepcopy(self.tables).items()
            if k != "_raw"
        }

    def sim_config(self, seed: int = 0, nav: str | None = None, filter: str | None = None) -> Any:
        """The C++ closed-loop configuration of this scenario (tse3gnc._core.sim.ClosedLoopConfig); with an
        [optical] table a tse3gnc.optical.Setup of it and the OpticalConfig."""
        cfg = _config.build(self.tables, self.source, seed=seed, nav=nav, filter=filter)
        if self.optical is None:
            return cfg
        field = _optical.nav_field(self.tables)
        if field is not None:  # the filter's (and the controller's) own field; the truth keeps [gravity]
            cfg.field = field
        return _optical.Setup(cfg, _optical.build(self.tables, self.source, seed=seed))

    @classmethod
    def load(cls, name_or_path: str | Path) -> Scenario:
        """Load a scenario by name (``"bennu"``, ``"pan"``, ``"bennu_realistic"``) or by file path."""
        path = Path(name_or_path)
        if not path.suffix and not path.exists():
            candidate = scenario_dir() / f"{name_or_path}.toml"
            if not candidate.exists():
                known = ", ".join(list_scenarios())
                raise ScenarioError(
                    f"scenario {str(name_or_path)!r}: no such file or built-in scenario ({known})"
                )
            path = candidate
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
        unknown = sorted(k for k in raw if isinstance(raw[k], Mapping) and k not in SCHEMA)
        if unknown:
            tables = ", ".join(f"[{t}]" for t in SCHEMA if t)
            raise ScenarioError(f"[{unknown[0]}]: unknown table; a scenario has {tables}")
        t: dict[str, Any] = parse_table({k: v for k, v in raw.items() if not isinstance(v, Mapping)}, "")
        for table in SCHEMA:
            if not table:
                continue
            sub = raw.get(table)
            if sub is None and table == "optical":  # no optical navigation: the full-state [sensors]
                t[table] = None
                continue
            if sub is None:
                if table not in OPTIONAL_TABLES:
                    raise ScenarioError(f"[{table}]: missing table")
                sub = {}
            if not isinstance(sub, Mapping):
                raise ScenarioError(f"[{table}]: expected a table, got {sub!r}")
            t[table] = parse_table(sub, table)
        _validate(t)
        inertia = t["spacecraft"]["inertia_kgm2"]
        t["spacecraft"]["inertia_kgm2"] = np.diag(inertia) if inertia.shape == (3,) else inertia
        t["filter"]["nav"] = _config.nav_name(t["filter"]["nav"])
        _config.check(_config.build(t, source), t)  # the closed-loop ranges, checked in C++
        if t["optical"] is not None:  # the optical configuration's, checked in C++ too
            _optical.nav_field(t)
            _optical.check(_optical.build(t, source), t)
        frozen = {name: None if t[name] is None else _frozen(name, t[name]) for name in SCHEMA if name}
        return cls(top=_frozen("", t), **frozen, source=source, raw=copy.deepcopy(dict(raw)), tables=t)

    def with_overrides(self, **tables: Mapping[str, Any]) -> Scenario:
        """A copy with keys replaced, e.g. ``s.with_overrides(filter={"nav": "truth"})``, in raw units. Any
        unit spelling replaces the others (``top={"duration_min": 5}`` replaces ``duration_s``); None removes
        a key."""
        raw = copy.deepcopy(self.raw)
        for table, values in tables.items():
            target = raw if table == "top" else raw.setdefault(table, {})
            for k, v in values.items():
                for alt in [a for a in target if same_base(a, k) and not isinstance(target[a], Mapping)]:
                    del target[alt]
                if v is not None:
                    target[k] = v
        return Scenario.from_dict(raw, source=self.source)


def scenario_dir() -> Path:
    """The folder of the built-in scenarios (``scenarios/`` in a checkout, or the installed copy)."""
    here = Path(__file__).resolve().parent
    for candidate in (here / "scenarios", here.parent.parent / "scenarios"):
        if candidate.is_dir():
            return candidate
    return here / "scenarios"


def list_scenarios() -> list[str]:
    return sorted(p.stem for p in scenario_dir().glob("*.toml"))

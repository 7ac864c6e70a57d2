"""Malformed scenario files (issue 8, item 3): each case is a small edit of scenarios/bennu_clear.toml written
to disk and loaded with Scenario.load, as a user would. Every case must raise one ScenarioError whose message
is a single line that names the offending key (or, for TOML syntax errors, the line), and nothing else.
"""

from __future__ import annotations

import re
from pathlib import Path

import pytest

from tse3gnc.scenario import Scenario, ScenarioError

BASE = (Path(__file__).resolve().parents[2] / "scenarios" / "bennu_clear.toml").read_text()


def edit(text: str, table: str, key: str, value: str | None) -> str:
    """Set (value = TOML text), add, or delete (value None) `key` in `[table]` ("" for the top level)."""
    lines = text.splitlines()
    out: list[str] = []
    current, done = "", False
    start = None  # index in `out` just after the table's header, to append a missing key there
    for line in lines:
        header = re.match(r"^\s*\[([^\]]+)\]", line)
        if header:
            if current == table and not done and value is not None:
                out.insert(start if start is not None else len(out), f"{key} = {value}")
                done = True
            current = header.group(1).strip()
            out.append(line)
            if current == table:
                start = len(out)
            continue
        m = re.match(r"^\s*([A-Za-z0-9_]+)\s*=", line)
        if m and current == table and m.group(1) == key:
            done = True
            if value is not None:
                out.append(f"{key} = {value}")
            continue
        out.append(line)
    if not done and value is not None:
        if table == current:
            out.append(f"{key} = {value}")
        elif table == "":
            out.insert(0, f"{key} = {value}")
        else:
            raise AssertionError(f"no table [{table}] in the base scenario")
    return "\n".join(out) + "\n"


def drop_table(text: str, table: str) -> str:
    out, skip = [], False
    for line in text.splitlines():
        header = re.match(r"^\s*\[([^\]]+)\]", line)
        if header:
            skip = header.group(1).strip() == table
        if not skip:
            out.append(line)
    return "\n".join(out) + "\n"


def E(table: str, key: str, value: str | None) -> str:
    return edit(BASE, table, key, value)


# (id, scenario text, regex the message must match). The regex always contains the key (and its table).
CASES: list[tuple[str, str, str]] = [
    # --- TOML syntax: the message says it is not TOML and gives the line.
    ("syntax-unclosed-list", E("body", "semi_axes_m", "[282.5, 267.5"), r"not valid TOML.*line \d+"),
    ("syntax-unterminated-string", E("", "name", '"bennu'), r"not valid TOML.*line \d+"),
    (
        "syntax-duplicate-key",
        BASE.replace("mass_kg = 60.0", "mass_kg = 60.0\nmass_kg = 61.0"),
        r"not valid TOML.*line \d+",
    ),
    ("syntax-no-value", E("control", "kappa", ""), r"not valid TOML.*line \d+"),
    ("syntax-duplicate-table", BASE + "\n[control]\nkappa = 1.0\n", r"not valid TOML.*line \d+"),
    # --- unknown keys and tables (typos)
    ("unknown-key", E("spacecraft", "mas_kg", "60.0"), r"\[spacecraft\] mas_kg: unknown key"),
    ("unknown-top-key", E("", "durations_s", "10.0"), r"durations_s: unknown key"),
    ("unknown-table", BASE + "\n[sensor]\nsigma_r_m = 1.0\n", r"\[sensor\]: unknown table"),
    ("unknown-fault-key", BASE + "\n[faults]\nstuck_for_s = 20.0\n", r"\[faults\] stuck_for_s: unknown key"),
    ("unit-typo", E("sensors", "sigma_r_mm", "1.0"), r"\[sensors\] sigma_r_mm: unknown key"),
    # --- wrong types
    (
        "type-string-for-number",
        E("spacecraft", "mass_kg", '"60"'),
        r"\[spacecraft\] mass_kg: expected a number",
    ),
    ("type-bool-for-number", E("", "duration_s", "true"), r"duration_s: expected a number"),
    (
        "type-number-for-list",
        E("body", "semi_axes_m", "282.5"),
        r"\[body\] semi_axes_m: expected a list of 3",
    ),
    (
        "type-string-in-list",
        E("initial", "r_m", '[1600.0, "a", -1000.0]'),
        r"\[initial\] r_(m|km): expected a list",
    ),
    ("type-float-for-int", E("filter", "substeps", "1.5"), r"\[filter\] substeps: expected an integer"),
    (
        "type-number-for-bool",
        E("control", "feedforward", "1"),
        r"\[control\] feedforward: expected true or false",
    ),
    ("type-bad-choice", E("sensors", "model", '"gps"'), r"\[sensors\] model: expected one of"),
    ("type-number-for-string", E("filter", "nav", "1"), r"\[filter\] nav: expected one of"),
    ("type-table-for-value", E("spacecraft", "mass_kg", "{ value = 60.0 }"), r"\[spacecraft\] mass_kg"),
    (
        "type-value-for-table",
        edit(drop_table(BASE, "control"), "", "control", "5"),
        r"\[control\]: expected a table",
    ),
    # --- wrong shapes
    (
        "shape-short-vector",
        E("initial", "omega_dps", "[115.0, 60.0]"),
        r"\[initial\] omega_dps: expected a list of 3",
    ),
    ("shape-long-vector", E("control", "a", "[1.3, 1.2, 1.1, 1.0]"), r"\[control\] a: expected a list of 3"),
    (
        "shape-ragged-matrix",
        E("spacecraft", "inertia_kgm2", "[[4.97, 0.0], [0.0, 6.16, 0.0], [0, 0, 8.37]]"),
        r"\[spacecraft\] inertia_kgm2",
    ),
    ("shape-bias", E("sensors", "bias", "[0.0, 0.0, 0.0]"), r"\[sensors\] bias: expected a list of 12"),
    ("shape-nested-list", E("initial", "r_m", "[[1600.0], [-1300.0], [-1000.0]]"), r"\[initial\] r_m"),
    # --- impossible values
    (
        "negative-mass",
        E("spacecraft", "mass_kg", "-60.0"),
        r"\[spacecraft\] mass_kg: expected a number \(> 0",
    ),
    ("zero-mass", E("spacecraft", "mass_kg", "0.0"), r"\[spacecraft\] mass_kg"),
    ("nan-mass", E("spacecraft", "mass_kg", "nan"), r"\[spacecraft\] mass_kg: expected a finite number"),
    ("inf-duration", E("", "duration_s", "inf"), r"duration_s: expected a finite number"),
    ("nan-in-list", E("initial", "r_m", "[1600.0, nan, -1000.0]"), r"\[initial\] r_m: expected finite"),
    ("negative-mu", E("body", "mu", "-5.2"), r"\[body\] mu"),
    (
        "unordered-semi-axes",
        E("body", "semi_axes_m", "[254.0, 267.5, 282.5]"),
        r"\[body\] semi_axes_m: expected a >= b >= c",
    ),
    ("negative-semi-axis", E("body", "semi_axes_m", "[282.5, 267.5, -254.0]"), r"\[body\] semi_axes_m"),
    (
        "J-not-pd",
        E("spacecraft", "inertia_kgm2", "[4.97, -6.16, 8.37]"),
        r"\[spacecraft\] inertia_kgm2.*positive.*-6.16",
    ),
    (
        "J-zero",
        E("spacecraft", "inertia_kgm2", "[0.0, 6.16, 8.37]"),
        r"\[spacecraft\] inertia_kgm2.*positive",
    ),
    (
        "J-asymmetric",
        E("spacecraft", "inertia_kgm2", "[[4.97, 1.0, 0.0], [0.0, 6.16, 0.0], [0.0, 0.0, 8.37]]"),
        r"\[spacecraft\] inertia_kgm2.*not symmetric",
    ),
    (
        "J-indefinite-matrix",
        E("spacecraft", "inertia_kgm2", "[[5.0, 6.0, 0.0], [6.0, 5.0, 0.0], [0.0, 0.0, 8.0]]"),
        r"\[spacecraft\] inertia_kgm2.*positive",
    ),
    (
        "J-triangle",
        E("spacecraft", "inertia_kgm2", "[1.0, 2.0, 8.37]"),
        r"\[spacecraft\] inertia_kgm2.*triangle",
    ),
    (
        "Q-zero-sigma",
        E("process_noise", "sigma_r_m", "0.0"),
        r"\[process_noise\] sigma_r_m: expected a number \(in \[1e-150",
    ),
    ("Q-negative-sigma", E("process_noise", "sigma_omega_dps", "-0.5"), r"\[process_noise\] sigma_omega_dps"),
    ("R-zero-sigma", E("sensors", "sigma_v_mps", "0.0"), r"\[sensors\] sigma_v_mps"),
    ("R-negative-sigma", E("sensors", "sigma_theta_deg", "-28.65"), r"\[sensors\] sigma_theta_deg"),
    ("P0-negative-sigma", E("filter", "sigma0_r_m", "-100.0"), r"\[filter\] sigma0_r_m"),
    ("P0-nan-sigma", E("filter", "sigma0_v_mps", "nan"), r"\[filter\] sigma0_v_mps: expected a finite"),
    (
        "R-sigma-squares-to-inf",
        E("sensors", "sigma_r_m", "1e200"),
        r"\[sensors\] sigma_r_m: expected a number \(in \[1e-150",
    ),
    (
        "P0-sigma-squares-to-zero",
        E("filter", "sigma0_r_m", "1e-200"),
        r"\[filter\] sigma0_r_m: expected a number",
    ),
    (
        "Q-sigma-huge-after-units",
        E("process_noise", "sigma_theta_deg", "1e152"),
        r"\[process_noise\] sigma_theta_deg",
    ),
    (
        "burst-factor-overflow",
        BASE + "\n[faults]\nburst_start_s = 0.0\nburst_duration_s = 5.0\nburst_factor = 1e300\n",
        r"\[faults\] burst_factor",
    ),
    (
        "outlier-sigma-zero",
        BASE + "\n[faults]\noutlier_probability = 0.01\noutlier_sigma = 0.0\n",
        r"\[faults\] outlier_sigma",
    ),
    (
        "alpha-underflows",
        E("filter", "alpha", "1e-300"),
        r"\[filter\] alpha: expected a number \(in \[1e-6, 1\]",
    ),
    ("alpha-negative", E("filter", "alpha", "-1e-3"), r"\[filter\] alpha"),
    ("alpha-above-one", E("filter", "alpha", "2.0"), r"\[filter\] alpha"),
    ("gate-probability-one", E("filter", "gate_probability", "1.0"), r"\[filter\] gate_probability"),
    ("gate-probability-negative", E("filter", "gate_probability", "-0.5"), r"\[filter\] gate_probability"),
    ("dropout-one", BASE + "\n[faults]\ndropout_probability = 1.0\n", r"\[faults\] dropout_probability"),
    (
        "dropout-negative",
        BASE + "\n[faults]\ndropout_probability = -0.1\n",
        r"\[faults\] dropout_probability",
    ),
    (
        "burst-negative-duration",
        BASE + "\n[faults]\nburst_start_s = 10.0\nburst_duration_s = -1.0\n",
        r"\[faults\] burst_duration_s",
    ),
    ("morse-a-order", E("control", "a", "[1.0, 1.1, 1.2]"), r"\[control\] a: expected a1 > a2 > a3 >= 1"),
    ("gain-negative", E("control", "k22", "-0.1"), r"\[control\] k22"),
    ("max-force-zero", E("control", "max_force_N", "0.0"), r"\[control\] max_force_N"),
    (
        "initial-inside-body",
        E("initial", "r_m", "[10.0, 0.0, 0.0]"),
        r"\[initial\] r_m: expected a position outside",
    ),
    (
        "hover-inside-body",
        E("guidance", "point_m", "[0.0, 0.0, 100.0]"),
        r"\[guidance\] point_m: expected a point",
    ),
    ("orbit-eccentricity", E("guidance", "e", "1.0"), r"\[guidance\] e"),
    ("samples-few", E("guidance", "samples", "3"), r"\[guidance\] samples"),
    # --- rates
    (
        "rates-do-not-divide",
        E("", "filter_dt_s", "0.105"),
        r"filter_dt_s: expected a whole multiple of truth_dt_s",
    ),
    (
        "rates-truth-slower",
        E("", "truth_dt_s", "0.2"),
        r"filter_dt_s: expected a whole multiple of truth_dt_s",
    ),
    ("rates-negative", E("", "truth_dt_s", "-0.01"), r"truth_dt_s: expected a number \(> 0"),
    (
        "duration-too-many-steps",
        E("", "duration_s", "1e15"),
        r"duration_s: expected at most \d+ filter steps",
    ),
    ("duration-short", E("", "duration_s", "0.05"), r"duration_s: expected at least one filter step"),
    # --- missing tables and keys
    ("missing-table-sensors", drop_table(BASE, "sensors"), r"\[sensors\]: missing table"),
    ("missing-key-mass", E("spacecraft", "mass_kg", None), r"\[spacecraft\] mass_kg.*missing"),
    ("missing-key-sigma", E("sensors", "sigma_r_m", None), r"\[sensors\] sigma_r_m.*missing"),
    ("missing-key-duration", E("", "duration_s", None), r"duration_s.*missing"),
    ("missing-spin", E("body", "spin_period_h", None), r"\[body\] spin_rate.*give exactly one"),
    ("missing-velocity", E("initial", "v_circular_factor", None), r"\[initial\] v_mps or v_circular_factor"),
    (
        "missing-attitude",
        E("initial", "rotation_vector_deg", None),
        r"\[initial\] rotation_vector_deg or euler",
    ),
    ("missing-hover-point", E("guidance", "point_m", None), r"\[guidance\] point_m: missing"),
    ("missing-degree2-coefficient", E("gravity", "c22", None), r"\[gravity\] c22: missing"),
    # --- both unit spellings (or both alternatives) given
    ("both-units-sigma", E("sensors", "sigma_theta_rad", "0.5"), r"\[sensors\] sigma_theta.*not both"),
    (
        "both-units-position",
        E("initial", "r_km", "[1.6, -1.3, -1.0]"),
        r"\[initial\] r.*r_m and r_km.*not both",
    ),
    (
        "both-spin-forms",
        E("body", "spin_rate_rps", "4e-4"),
        r"\[body\] spin_rate_rps or spin_period_h: give exactly one",
    ),
    (
        "both-velocity-forms",
        E("initial", "v_mps", "[0.0, 0.01, 0.0]"),
        r"\[initial\] v_mps or v_circular_factor",
    ),
    (
        "both-attitude-forms",
        E("guidance", "euler_xyz_deg", "[0.0, 0.0, 0.0]"),
        r"\[guidance\] rotation_vector_deg or euler",
    ),
]


def test_base_scenario_loads(tmp_path: Path) -> None:
    # The edits below must be the only thing wrong with each file.
    p = tmp_path / "base.toml"
    p.write_text(edit(BASE, "spacecraft", "mass_kg", "60.0"))
    assert Scenario.load(p).config["spacecraft"]["mass_kg"] == 60.0


@pytest.mark.parametrize("text, match", [c[1:] for c in CASES], ids=[c[0] for c in CASES])
def test_malformed_scenario_gives_one_clear_message(tmp_path: Path, text: str, match: str) -> None:
    p = tmp_path / "case.toml"
    p.write_text(text)
    with pytest.raises(ScenarioError) as info:
        Scenario.load(p)
    msg = str(info.value)
    assert re.search(match, msg), f"message does not name the key: {msg!r}"
    assert "\n" not in msg, f"message spans lines: {msg!r}"
    assert isinstance(info.value, ValueError)  # ScenarioError is a ValueError for generic callers
    # One message, not a chained traceback of internal errors.
    assert info.value.__cause__ is None and info.value.__suppress_context__ or info.value.__context__ is None
    assert "Traceback" not in msg and "KeyError" not in msg and "numpy" not in msg


def test_malformed_dict_is_reported_without_crashing() -> None:
    # from_dict (the Monte Carlo and override path) with non-table shapes at the top.
    with pytest.raises(ScenarioError, match="expected a table of tables"):
        Scenario.from_dict([1, 2, 3])  # type: ignore[arg-type]
    with pytest.raises(ScenarioError, match=r"\[control\]: expected a table"):
        raw = Scenario.load("bennu_clear").raw
        raw["control"] = 5
        Scenario.from_dict(raw)


def test_missing_file_and_unknown_name() -> None:
    with pytest.raises(ScenarioError, match="no such file"):
        Scenario.load("/nonexistent/dir/x.toml")
    with pytest.raises(ScenarioError, match="no such file or built-in scenario"):
        Scenario.load("no_such_scenario_name")

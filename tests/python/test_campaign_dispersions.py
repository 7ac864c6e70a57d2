"""Dispersions by TOML path: distributions, validation through the scenario schema, streams, the store."""

from __future__ import annotations

import numpy as np
import pytest

import tse3gnc.campaign as mc
from tse3gnc import dispersions
from tse3gnc.dispersions import DispersionError
from tse3gnc.scenario import Scenario


def _with(**paths) -> Scenario:
    table = {k.replace("__", "."): v for k, v in paths.items()}
    return Scenario.load("bennu").with_overrides(top={"duration_s": 2.0}, dispersions=table)


def _draws(s: Scenario, n: int, seed: int = 0) -> list[dict]:
    entries = dispersions.check(s)
    return [
        dispersions.draw(s.config["dispersions"], mc.run_seed(seed, i)[1], entries)["paths"] for i in range(n)
    ]


def test_path_specs_are_parsed_or_rejected_naming_the_key():
    for spec, msg in (
        ({"gauss": 1.0}, "exactly one of"),
        ({"normal": 1.0, "uniform": [0, 1]}, "exactly one of"),
        ({"uniform": [2.0, 1.0]}, "lo < hi"),
        ({"uniform": 3.0}, "a list of 2 numbers"),
        ({"normal": -1.0}, "sigma must be > 0"),
        ({"truncated_normal": [1.0, 2.0, 1.0]}, "lo < hi"),
        ({"choice": []}, "non-empty list"),
        ({"normal": 1.0, "scale": "yes"}, "scale"),
        ("wide", "expected a table"),
    ):
        with pytest.raises(DispersionError, match=rf'"spacecraft.mass_kg": .*{msg}'):
            dispersions.check(_with(spacecraft__mass_kg=spec))
    with pytest.raises(DispersionError, match=r'"spacecraft.mass_g": no such key'):
        dispersions.check(_with(spacecraft__mass_g={"normal": 1.0}))
    with pytest.raises(DispersionError, match=r'"dispersions.mass_rel": the dispersions table'):
        dispersions.check(_with(dispersions__mass_rel={"normal": 0.01}))


def test_a_dispersion_that_can_make_an_impossible_value_is_rejected():
    # The nominal mass is 60 kg: a normal of sigma 10 kg reaches below zero within 8 sigma; the scenario's
    # own check (mass_kg > 0) rejects it, before any run, and the message names the key.
    with pytest.raises(DispersionError, match=r'"spacecraft.mass_kg" = -?20\.0.*mass_kg.*> 0'):
        dispersions.check(_with(spacecraft__mass_kg={"normal": 10.0}))
    with pytest.raises(DispersionError, match=r"spacecraft.mass_kg"):
        dispersions.check(_with(spacecraft__mass_kg={"uniform": [-1.0, 70.0]}))
    with pytest.raises(DispersionError, match=r"filter.method"):
        dispersions.check(_with(filter__method={"choice": ["rkmk4", "euler"]}))
    dispersions.check(_with(spacecraft__mass_kg={"normal": 2.0}))  # 60 - 16 > 0: fine


def test_path_draws_have_the_declared_distribution():
    s = _with(
        spacecraft__mass_kg={"normal": 2.0},
        gravity__c20={"uniform": [-0.03, -0.025]},
        sensors__sigma_r_m={"choice": [0.5, 1.0, 2.0]},
        body__mu={"truncated_normal": [1.0, 0.5, 0.9, 1.3], "scale": True},
        initial__r_m={"normal": 10.0},
    )
    n = 4000
    d = _draws(s, n)
    m = np.array([x["spacecraft.mass_kg"] for x in d])
    assert abs(m.mean() - 60.0) < 4 * 2.0 / np.sqrt(n) and m.std() == pytest.approx(2.0, rel=0.05)
    c = np.array([x["gravity.c20"] for x in d])
    assert c.min() >= -0.03 and c.max() <= -0.025 and c.std() == pytest.approx(0.005 / np.sqrt(12), rel=0.05)
    ch = np.array([x["sensors.sigma_r_m"] for x in d])
    assert set(ch.tolist()) == {0.5, 1.0, 2.0}
    assert all(abs(np.mean(ch == v) - 1 / 3) < 4 * np.sqrt(2 / 9 / n) for v in (0.5, 1.0, 2.0))
    mu0 = s.raw["body"]["mu"]
    f = np.array([x["body.mu"] for x in d]) / mu0
    assert f.min() >= 0.9 and f.max() <= 1.3
    # the truncated normal's mean: m + s (phi(a) - phi(b)) / (Phi(b) - Phi(a)), a, b the standardised ends
    from statistics import NormalDist

    N, a, b = NormalDist(), (0.9 - 1.0) / 0.5, (1.3 - 1.0) / 0.5
    pdf = lambda x: np.exp(-x * x / 2) / np.sqrt(2 * np.pi)  # noqa: E731
    want = 1.0 + 0.5 * (pdf(a) - pdf(b)) / (N.cdf(b) - N.cdf(a))
    assert abs(f.mean() - want) < 4 * f.std() / np.sqrt(n)
    r = np.array([x["initial.r_m"] for x in d])
    assert r.shape == (n, 3) and np.std(r, axis=0) == pytest.approx([10.0] * 3, rel=0.06)


def test_draws_depend_only_on_seed_index_and_entry():
    one = _with(spacecraft__mass_kg={"normal": 2.0})
    two = _with(spacecraft__mass_kg={"normal": 2.0}, gravity__c20={"uniform": [-0.03, -0.025]})
    a, b = _draws(one, 50, seed=3), _draws(two, 50, seed=3)
    assert [x["spacecraft.mass_kg"] for x in a] == [x["spacecraft.mass_kg"] for x in b]  # others unchanged
    assert _draws(one, 50, seed=3) == a and _draws(one, 50, seed=4) != a
    # the truth-only dispersions are entries with streams of their own too
    base = {"sigma_r_m": 50.0, "mass_rel": 0.05}
    rng = lambda: mc.run_seed(3, 7)[1]  # noqa: E731
    x = dispersions.draw(base, rng(), dispersions.check(one))
    y = dispersions.draw(base, rng(), dispersions.check(two))
    assert np.array_equal(x["dr"], y["dr"]) and x["mass"] == y["mass"]


def test_the_drawn_value_reaches_the_closed_loop_and_the_store(tmp_path):
    s = _with(spacecraft__mass_kg={"uniform": [50.0, 70.0]}, filter__method={"choice": ["rkmk4", "lgvi"]})
    s = s.with_overrides(dispersions={"c20_rel": 0.2})
    from tse3gnc.run import sim_config

    entries = dispersions.check(s)
    d = dispersions.draw(s.config["dispersions"], mc.run_seed(5, 2)[1], entries)
    cfg = sim_config(dispersions.apply_paths(s, d["paths"]))
    assert cfg["mass"] == d["paths"]["spacecraft.mass_kg"]  # filter and controller see it (not truth-only)
    assert cfg["method"] == d["paths"]["filter.method"]
    mc.montecarlo(s, runs=12, workers=0, out=tmp_path, seed=5, progress=False, figures=False)
    runs, _ = mc.open_campaign(tmp_path)
    assert runs["spacecraft_mass_kg"].dims == ("run",)
    assert float(runs["spacecraft_mass_kg"].sel(run=2)) == d["paths"]["spacecraft.mass_kg"]
    assert int(runs["filter_method_choice"].sel(run=2)) == ["rkmk4", "lgvi"].index(
        d["paths"]["filter.method"]
    )
    assert float(runs["c20_scale"].sel(run=2)) == d["c20"]
    # the store answers questions about outcome against parameter
    heavy = runs.where(runs.spacecraft_mass_kg > 60.0, drop=True)
    assert 0 < heavy.sizes["run"] < 12 and bool((heavy.spacecraft_mass_kg > 60).all())
    assert np.isfinite(runs["pos_err_late_rms_m"].values).all()


def test_a_drawn_value_the_scenario_rejects_names_the_key():
    s = _with(spacecraft__mass_kg={"normal": 2.0})
    with pytest.raises(DispersionError, match=r'"spacecraft.mass_kg" = -1\.0: the scenario rejects'):
        dispersions.apply_paths(s, {"spacecraft.mass_kg": -1.0})

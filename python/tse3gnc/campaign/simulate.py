"""One dispersed closed-loop run of a campaign, reduced to the arrays the campaign keeps; Dask's task."""

from __future__ import annotations

import json
import time
from collections.abc import Sequence
from typing import Any

import numpy as np

from .. import dispersions
from ..results import rotation_angle, summarize
from ..run import FILTERS, postprocess, sim_config
from ..scenario import Scenario
from .seeds import run_seed

__all__ = ["resolve_nav", "simulate", "run_batch"]


def _closed_loop(cfg: dict[str, Any]) -> dict[str, np.ndarray]:
    """The C++ closed loop for one config, post-processed as run.run does."""
    from .. import _core

    loop = getattr(_core.sim, FILTERS[cfg["filter"]])(cfg)  # the scenario's [filter] type
    loop.advance(loop.steps_total)
    raw = loop.results()
    data = postprocess(raw, cfg)
    term = raw.get("termination", getattr(loop, "termination", None))
    if term is not None:
        data["termination"] = np.asarray(str(getattr(term, "name", term)))
    return data


def resolve_nav(scenario: Scenario, nav: str | None) -> str:
    """The campaign's nav mode: the argument ("ukf" or "truth") or the scenario's [filter] nav."""
    if nav is not None and nav not in ("ukf", "truth"):
        raise ValueError(f"argument 'nav' must be 'ukf' or 'truth', got {nav!r}")
    return nav or str(scenario.config["filter"]["nav"])


def simulate(scenario: Scenario, seed: int, index: int, nav: str | None = None) -> dict[str, np.ndarray]:
    """Run `index` of the campaign with master seed `seed`: its dispersed closed loop, reduced to the arrays
    a campaign keeps. Deterministic in (scenario, seed, index, nav)."""
    t0 = time.perf_counter()
    nav = resolve_nav(scenario, nav)
    sim_seed, rng = run_seed(seed, index)
    cfg = sim_config(scenario, seed=sim_seed, nav=nav)
    d = dispersions.draw(scenario.config.get("dispersions"), rng)
    cfg = dispersions.apply(cfg, d, rng)
    data = _closed_loop(cfg)
    summary = summarize(data, scenario.name, sim_seed, nav)
    summary["run"] = int(index)
    summary["filter"] = cfg["filter"]
    if "termination" in data:
        summary["termination"] = str(data["termination"])
    err = np.asarray(data["err"], dtype=float)
    u = np.asarray(data["u"], dtype=float)
    att = np.degrees(rotation_angle(np.einsum("kji,kjl->kil", data["ref_R"], data["true_R"])))
    out = {
        "index": np.asarray(index, dtype=np.int64),
        "sim_seed": np.asarray(sim_seed, dtype=np.int64),
        "t": np.asarray(data["t"], dtype=float),
        "nees": np.asarray(data["nees"], dtype=float),
        "nis": np.asarray(data["nis"], dtype=float),
        "pos_err": np.linalg.norm(data["true_r"] - data["ref_r"], axis=1),
        "att_err": att,
        "est_pos_err": np.linalg.norm(data["est_r"] - data["true_r"], axis=1),
        "est_att_err": np.degrees(np.linalg.norm(err[:, 0:3], axis=1)),
        "err": err.astype(np.float32),
        "sigma": np.asarray(data["sigma"], dtype=np.float32),
        "force": np.linalg.norm(u[:, 3:6], axis=1),
        "torque": np.linalg.norm(u[:, 0:3], axis=1),
        "nis_dof": np.asarray(len(np.atleast_1d(cfg["R_sigma"])), dtype=np.int64),
    }
    for k in ("dtheta", "dr", "domega", "dv", "inertia", "mass", "mu", "c20", "c22"):
        out[f"disp_{k}"] = np.asarray(d[k], dtype=float)
    summary["worker_s"] = time.perf_counter() - t0  # the whole run in the worker (wall_s: the C++ loop only)
    out["summary"] = np.asarray(json.dumps(summary))
    return out


def run_batch(
    scenario: Scenario, seed: int, indices: Sequence[int], nav: str | None
) -> list[tuple[int, Any]]:
    """A Dask task: several runs; a run that raises comes back as its error text (retrying cannot fix it)."""
    out: list[tuple[int, Any]] = []
    for i in indices:
        try:
            out.append((int(i), simulate(scenario, seed, int(i), nav)))
        except Exception as exc:  # noqa: BLE001 - reported per run, the others go on
            out.append((int(i), f"{type(exc).__name__}: {exc}"))
    return out

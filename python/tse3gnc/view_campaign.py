"""Adapter from today's campaign folder (tse3gnc.montecarlo: manifest.json, runs/run_NNNNNN.npz) to the two
Datasets the campaign report takes (tse3gnc.view_report documents them), and the replay of one run.

This is the only module of the viewer that knows the folder format: when the campaign store (xarray
Datasets along ``run`` and ``time``) replaces it, ``datasets`` becomes a call to the store and ``replay``
to its run function.
"""

from __future__ import annotations

import json
import math
from pathlib import Path
from typing import Any

import numpy as np

from .results import SUMMARY_KEYS
from .view_data import RunData, from_arrays

__all__ = ["datasets", "replay", "is_campaign"]

_SCALARS = [
    k
    for k in SUMMARY_KEYS
    if k not in ("scenario", "seed", "nav", "est_rms", "termination", "collided", "wall_s")
]


def is_campaign(path: str | Path) -> bool:
    return (Path(path) / "manifest.json").is_file()


def _num(x: Any) -> float:
    if x is None or isinstance(x, str):
        return math.nan
    return float(x)


def datasets(folder: str | Path) -> tuple[Any, Any]:
    """(runs, stats) of a campaign folder: per-run scalars and dispersed parameters along ``run``; the
    across-run statistics of tse3gnc.montecarlo.campaign_statistics along ``time``."""
    import xarray as xr

    from .montecarlo import campaign_statistics, finished_runs

    folder = Path(folder)
    if not is_campaign(folder):
        raise ValueError(f"campaign {str(folder)!r}: expected a campaign folder holding manifest.json")
    summary, st = campaign_statistics(folder, figures=False)
    files = sorted(finished_runs(folder).items())
    rows: dict[str, list[Any]] = {k: [] for k in _SCALARS + ["collided", "completed"]}
    disp: dict[str, list[np.ndarray]] = {}
    for _, p in files:
        with np.load(p, allow_pickle=False) as f:
            s = json.loads(str(f["summary"]))
            for k in f.files:
                if k.startswith("disp_"):
                    disp.setdefault(k, []).append(np.asarray(f[k], float))
        for k in _SCALARS:
            rows[k].append(_num(s.get(k)))
        rows["collided"].append(bool(s.get("collided", False)))
        rows["completed"].append(s.get("termination", "completed") == "completed")
    runs = xr.Dataset(coords={"run": [i for i, _ in files], "axis": ["x", "y", "z"]})
    for k, v in rows.items():
        runs[k] = ("run", np.asarray(v))
    for k, v in disp.items():
        a = np.stack(v)
        runs[k] = (("run",) if a.ndim == 1 else ("run", "axis"), a)
    t = np.asarray(st["t"], float)
    stats = xr.Dataset(coords={"time": t, "quantile": [0.05, 0.5, 0.95]})
    for k, v in st.items():
        v = np.asarray(v)
        if k == "t":
            continue
        if v.ndim == 1 and len(v) == len(t):
            stats[k] = ("time", v)
        elif v.shape == (3, len(t)):
            stats[k] = (("quantile", "time"), v)
    for k in ("scenario", "seed", "nav", "runs", "nees_dof", "nis_dof", "band_level"):
        if summary.get(k) is not None:
            stats.attrs[k] = summary[k]
    return runs, stats


def replay(folder: str | Path, index: int) -> RunData:
    """Run `index` of a campaign again, in full (its seed and dispersions from the manifest): for its view."""
    from . import dispersions
    from .montecarlo import _closed_loop, config_hash, finished_runs, run_seed  # the store's, once it exists
    from .results import summarize
    from .run import sim_config
    from .scenario import Scenario

    folder = Path(folder)
    if not is_campaign(folder):
        raise ValueError(f"campaign {str(folder)!r}: expected a campaign folder holding manifest.json")
    m = json.loads((folder / "manifest.json").read_text())
    done = finished_runs(folder)
    if index not in done:
        raise ValueError(
            f"argument 'run': {index} is not a finished run of {folder} (it has {len(done)} runs)"
        )
    with np.load(done[index], allow_pickle=False) as f:
        want = json.loads(str(f["summary"]))
    src = m.get("source")
    scenario = Scenario.load(src if src and src != "<dict>" and Path(src).is_file() else m["scenario"])
    if config_hash(scenario) != m["config_hash"]:
        raise ValueError(
            f"run {index} of {folder} cannot be replayed: scenario {scenario.source} is not the one the "
            "campaign ran (its configuration hash differs; a modified scenario must be given as a file)"
        )
    sim_seed, rng = run_seed(int(m["seed"]), int(index))
    cfg = sim_config(scenario, seed=sim_seed, nav=m["nav"], filter=want.get("filter"))
    cfg = dispersions.apply(cfg, dispersions.draw(scenario.config.get("dispersions"), rng), rng)
    data = _closed_loop(cfg)
    summary = summarize(data, scenario.name, sim_seed, m["nav"])
    summary.update(run=int(index), filter=cfg["filter"])
    got, had = summary.get("mean_nis"), want.get("mean_nis")
    if (got is None) != (had is None) or (got is not None and not math.isclose(got, had, rel_tol=1e-6)):
        raise ValueError(
            f"run {index} of {folder} does not replay (mean NIS {got} here, {had} in its file): the "
            "scenario file or the code changed since the campaign ran"
        )
    return from_arrays(data, summary)

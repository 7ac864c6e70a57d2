"""The viewer's side of a campaign store (tse3gnc.campaign): its two Datasets for the report page, and the
replay of one run in full for its view. The store's layout is tse3gnc.campaign's (see its docstring).
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

from .view_data import RunData, from_arrays

__all__ = ["datasets", "replay", "is_campaign"]


def is_campaign(path: str | Path) -> bool:
    """A campaign folder (holding campaign.zarr), a .zarr store or a URL (checked when opened)."""
    from .campaign.storage import store_url

    s = str(path)
    return ("://" in s and not s.startswith("file://")) or Path(store_url(s).removeprefix("file://")).is_dir()


def datasets(out: str | Path) -> tuple[Any, Any]:
    """(runs, stats) of a campaign: tse3gnc.campaign.open_campaign (a missing store is a ValueError)."""
    from .campaign import open_campaign

    return open_campaign(out)


def _scenario(manifest: dict[str, Any], where: str) -> Any:
    """The campaign's scenario (its file if still there, else the built-in name), as the campaign ran it."""
    from .campaign import config_hash
    from .scenario import Scenario

    src = manifest.get("source")
    base = Scenario.load(src if src and src != "<dict>" and Path(src).is_file() else manifest["scenario"])
    base = base.with_overrides(filter={"type": manifest["filter"]})
    # the campaign's retention argument, if it overrode the scenario's, is part of its configuration hash
    for s in (base, base.with_overrides(dispersions={"retention": manifest["retention"]})):
        if config_hash(s) == manifest["config_hash"]:
            return s
    raise ValueError(
        f"{where} cannot be replayed: scenario {base.source} is not the one the campaign ran (its "
        "configuration hash differs; a modified scenario must be given as a file)"
    )


def replay(out: str | Path, index: int) -> RunData:
    """Run `index` of a campaign again, in full (its seed and dispersions from the store's manifest), for
    its view; it must reproduce the stored summary (its sim_seed and mean NIS)."""
    import numpy as np

    from .campaign import closed_loop, run_config
    from .results import summarize

    runs, _ = datasets(out)
    done = np.asarray(runs["run"].values, int)
    if int(index) not in done:
        raise ValueError(f"argument 'run': {index} is not a finished run of {out} (it has {len(done)} runs)")
    row = runs.sel(run=int(index))
    m = runs.attrs["manifest"]
    scenario = _scenario(m, f"run {index} of {out}")
    cfg, _, sim_seed = run_config(scenario, int(m["seed"]), int(index), m["nav"])
    if sim_seed != int(row["sim_seed"].values):
        raise ValueError(f"run {index} of {out}: seed {sim_seed} here, {int(row['sim_seed'])} in the store")
    data = closed_loop(cfg)
    summary = summarize(data, scenario.name, sim_seed, m["nav"])
    summary.update(run=int(index), filter=cfg["filter"])
    got, had = summary.get("mean_nis"), float(row["mean_nis"].values)
    same = math.isnan(had) if got is None else math.isclose(got, had, rel_tol=1e-6)
    if not same:
        raise ValueError(
            f"run {index} of {out} does not replay (mean NIS {got} here, {had} in the store): the "
            "scenario file or the code changed since the campaign ran"
        )
    return from_arrays(data, summary)

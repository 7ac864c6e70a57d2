"""Reading a campaign store without re-running it: its two Datasets, its summary, its figures."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

from .figures import figures as make_figures
from .statistics import summarize_campaign, time_dataset
from .storage import CampaignError, Store, store_url, write_file

__all__ = ["open_campaign", "report"]


def _root(out: str | Path) -> str:
    s = str(out).rstrip("/")
    return (
        s.rsplit("/", 1)[0] if s.endswith(".zarr") and "/" in s else (s if not s.endswith(".zarr") else ".")
    )


def open_campaign(out: str | Path) -> tuple[Any, Any]:
    """(runs, stats) of a campaign folder, URL or ``.zarr`` store: two xarray Datasets.

    runs: along ``run`` (sorted by run index), one variable per per-run scalar, timing and dispersed value,
    and the kept series (``time``, ``component``) under the retention policies that keep them; lazily loaded
    (dask). stats: along ``time``, the merged statistics of all committed runs. The variable names are
    listed in the package docstring. Only committed runs are included.
    """
    import xarray as xr

    url = store_url(out)
    st = Store(url, mode="r")
    n = st.committed
    if n == 0:
        raise CampaignError(f"{url}: no finished runs")
    runs = xr.open_zarr(url, consolidated=False, chunks=None).isel(run=slice(0, n)).sortby("run")
    runs.attrs = {"manifest": st.manifest, "committed": n}
    m = st.moments()
    g = st.group[st.group.attrs["stats_group"]]
    nis_dof = int(runs["nis_dof"].values[0])
    nees_dof = int(runs["nees_dof"].values[0]) if "nees_dof" in runs else 12  # 15 for optical navigation
    stats = time_dataset(m, g["time"][...], nees_dof=nees_dof, nis_dof=nis_dof)
    return runs, stats


def report(out: str | Path, figures: bool = True) -> dict[str, Any]:
    """The summary of a campaign from its store (written to summary.json beside it), and its figures."""
    runs, stats = open_campaign(out)
    st = Store(store_url(out), mode="r")
    summary = summarize_campaign(runs, stats, st.moments(), runs.attrs["manifest"])
    root = _root(out)
    if figures:
        for name, png in make_figures(summary, runs, stats).items():
            write_file(root, name, png)
    write_file(root, "summary.json", (json.dumps(summary, indent=2) + "\n").encode())
    return summary

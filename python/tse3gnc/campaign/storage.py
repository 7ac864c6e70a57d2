"""The campaign store: one Zarr group per campaign, appended batch by batch, committed atomically.

``<out>/campaign.zarr`` (``out`` a local path or any fsspec URL, e.g. ``s3://bucket/campaign``) holds, in
its root group, one array per per-run variable along ``run`` (the run index ``run`` itself, the scalar
summary, the timings, the dispersed values) and, under the retention policy "decimated" or "full", the
series along (``run``, ``time``) and (``run``, ``time``, ``component``). Two groups ``stats_a`` and
``stats_b`` hold the merged Moments of the committed runs (double-buffered).

A batch is written beyond the committed length and into the inactive stats group; then one write of the
root group's attributes (``committed``: the number of runs along ``run`` that count, ``stats_group``)
commits it. Each object write is atomic (a whole file replaced locally, one PUT on an object store), so an
interrupted campaign leaves the last commit intact; what lies beyond ``committed`` is overwritten on
resume. Runs are stored in the order they finished (``run`` says which); the root attribute ``manifest``
(format, scenario, seed, nav, configuration hash, retention) refuses runs of another campaign.
"""

from __future__ import annotations

import hashlib
import json
import os
import time
from pathlib import Path
from typing import Any

import numpy as np

from ..scenario import Scenario
from .moments import Moments
from .simulate import SERIES, VECTORS, BatchResult, Grid

__all__ = ["CampaignError", "Store", "config_hash", "manifest", "store_url", "write_file"]

FORMAT = 2
STORE = "campaign.zarr"
_ROWS_CHUNK = 4096
_SERIES_CHUNK = 16
_COMPONENTS = [f"{g}_{a}" for g in ("theta", "rho", "omega", "v") for a in "xyz"]
_LABELS = {
    "format": "file format",
    "scenario": "scenario",
    "seed": "master seed",
    "nav": "nav",
    "config_hash": "scenario configuration (hash of the validated tables)",
}


class CampaignError(ValueError):
    """The store does not match this campaign (or is not a campaign store)."""


def _jsonable(x: Any) -> Any:
    if isinstance(x, dict):
        return {str(k): _jsonable(v) for k, v in sorted(x.items())}
    if isinstance(x, list | tuple):
        return [_jsonable(v) for v in x]
    if isinstance(x, np.ndarray):
        return _jsonable(x.tolist())
    if isinstance(x, np.generic):
        return x.item()
    if isinstance(x, float):
        return repr(x)  # exact, and inf/nan safe
    return x


def config_hash(scenario: Scenario) -> str:
    """sha256 of the validated SI config (canonical JSON, floats exact): equal iff the runs would be."""
    text = json.dumps(_jsonable(scenario.config), sort_keys=True, separators=(",", ":"))
    return hashlib.sha256(text.encode()).hexdigest()


def manifest(scenario: Scenario, seed: int, nav: str) -> dict[str, Any]:
    return {
        "format": FORMAT,
        "scenario": scenario.name,
        "source": scenario.source,
        "seed": int(seed),
        "nav": nav,
        "config_hash": config_hash(scenario),
    }


def _is_url(out: str) -> bool:
    return "://" in out and not out.startswith("file://")


def store_url(out: str | Path) -> str:
    """The Zarr store of a campaign folder or URL (a path ending in .zarr is the store itself)."""
    s = str(out).rstrip("/")
    return s if s.endswith(".zarr") else f"{s}/{STORE}"


def write_file(out: str | Path, name: str, data: bytes) -> None:
    """Write a file beside the store: atomically (temporary name, then rename) on a local file system,
    through fsspec (one PUT) for a URL."""
    s = str(out)
    if _is_url(s):
        import fsspec

        with fsspec.open(f"{s.rstrip('/')}/{name}", "wb") as f:
            f.write(data)
        return
    path = Path(s.removeprefix("file://")) / name
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(f"{path.name}.partial-{os.getpid()}")
    tmp.write_bytes(data)
    os.replace(tmp, path)


def _dims(name: str, shape: tuple[int, ...], lead: str) -> tuple[str, ...]:
    if len(shape) == 0:
        return (lead,)
    if name in VECTORS:
        return (lead, "time", "component")
    if name in SERIES:
        return (lead, "time")
    return (lead, f"{name}_axis")


def _widen(part: np.ndarray, shape: tuple[int, ...]) -> np.ndarray:
    """A Moments part as float64 of the field's shape (a (K,) count repeated over components; counts
    are exact in float64 below 2^53 runs)."""
    p = np.asarray(part, dtype=float)
    return np.broadcast_to(p.reshape(p.shape + (1,) * (len(shape) - p.ndim)), shape)


class Store:
    """A campaign store opened for reading (mode "r") or appending (mode "a")."""

    def __init__(self, url: str, mode: str = "r") -> None:
        import zarr

        self.url = url
        try:
            self.group = zarr.open_group(url, mode=mode)
        except FileNotFoundError:
            raise CampaignError(f"{url}: no campaign store there") from None
        self._attrs = dict(self.group.attrs)
        self._arrays: dict[str, Any] = {}  # open array handles (opening one reads its metadata)
        if mode == "r" and "manifest" not in self._attrs:
            raise CampaignError(f"{url}: not a campaign store (no manifest)")

    # ----------------------------------------------------------------------------------------------
    @classmethod
    def open_for(cls, url: str, want: dict[str, Any], grid: Grid) -> Store:
        """Open (or create) the store of this campaign; a store of another campaign is an error."""
        st = cls(url, mode="a")
        want = dict(want, retention=grid.retention, decimate=grid.decimate, samples=grid.K)
        have = st._attrs.get("manifest")
        if have is None:
            if list(st.group.array_keys()):
                raise CampaignError(f"{url}: holds arrays but no manifest; not a campaign store of ours")
            st._commit(
                manifest=dict(want, created=time.strftime("%Y-%m-%dT%H:%M:%S%z")),
                committed=0,
                stats_group=None,
            )
            return st
        labels = dict(_LABELS, retention="retention policy", decimate="decimation", samples="time grid")
        diffs = [
            f"{labels[k]}: {have.get(k)!r} there, {want[k]!r} here" for k in labels if have.get(k) != want[k]
        ]
        if diffs:
            raise CampaignError(
                f"{url} holds another campaign ({'; '.join(diffs)}); its runs cannot be mixed with these. "
                "Use another --out, or delete that store to start over."
            )
        return st

    def _commit(self, **attrs: Any) -> None:
        """One write of the root group's attributes: the commit point of a batch."""
        self._attrs.update(attrs)
        self.group.attrs.update(attrs)

    @property
    def manifest(self) -> dict[str, Any]:
        return dict(self._attrs["manifest"])

    @property
    def committed(self) -> int:
        return int(self._attrs.get("committed", 0))

    def _get(self, name: str) -> Any:
        if name not in self._arrays:
            self._arrays[name] = self.group[name]
        return self._arrays[name]

    def done_runs(self) -> np.ndarray:
        """The indices of the committed runs."""
        n = self.committed
        return np.asarray(self.group["run"][:n], dtype=np.int64) if n else np.zeros(0, dtype=np.int64)

    def moments(self, grid: Grid | None = None) -> Moments | None:
        """The merged statistics of the committed runs (a fresh Moments of the grid if none yet)."""
        name = self._attrs.get("stats_group")
        if name is None:
            return grid.moments() if grid is not None else None
        g = self.group[name]
        out: dict[str, np.ndarray] = {}
        for k in g.array_keys():
            if k != "time":
                a = g[k]
                for p, v in zip(a.attrs["parts"], a[...], strict=True):
                    out[f"{k}/{p}"] = (v if v.ndim == 1 else v[:, 0]).astype(np.int64) if p == "count" else v
        return Moments.from_arrays(out)

    # ----------------------------------------------------------------------------------------------
    def _array(self, name: str, value: np.ndarray, need: int, attrs: dict[str, Any] | None = None) -> Any:
        """The array of a per-run variable, created or grown to hold `need` runs."""
        g = self.group
        if name in self._arrays or name in self._names():
            a = self._get(name)
            if a.shape[0] < need:
                a.resize((max(need, 2 * a.shape[0]), *a.shape[1:]))
            return a
        shape = value.shape[1:]
        floating = np.issubdtype(value.dtype, np.floating)
        chunk = _ROWS_CHUNK if value.ndim == 1 or name not in (*SERIES, *VECTORS) else _SERIES_CHUNK
        self._arrays[name] = g.create_array(
            name,
            shape=(max(need, 1), *shape),
            dtype=value.dtype,
            chunks=(chunk, *shape),
            fill_value=np.nan if floating else (-1 if name == "run" else 0),
            dimension_names=_dims(name, shape, "run"),
            attributes=attrs or {},
        )
        return self._arrays[name]

    def _names(self) -> set[str]:
        if not hasattr(self, "_listed"):
            self._listed = set(self.group.array_keys())
        return self._listed

    def append(self, res: BatchResult, merged: Moments, grid: Grid, capacity: int) -> float:
        """Write a batch's runs and the merged statistics, then commit; returns the seconds it took."""
        t0 = time.perf_counter()
        n0, b = self.committed, len(res.rows)
        if b:
            cols: dict[str, np.ndarray] = {}
            for k in res.rows[0]:
                cols[k] = np.asarray([r[k] for r in res.rows])
            cols["store_s"] = np.zeros(b)
            for k, v in res.series.items():
                if v:
                    cols[k] = np.stack(v)
            need = max(capacity, n0 + b)
            for k, v in cols.items():
                a = self._array(k, v, need, {"components": _COMPONENTS} if k in VECTORS else None)
                a[n0 : n0 + b] = v
            if grid.kept is not None and "time" not in self._names() | set(self._arrays):
                t = grid.time[grid.kept]
                self._arrays["time"] = self.group.create_array(
                    "time", data=t, chunks=t.shape, dimension_names=("time",)
                )
        stats = "stats_b" if self._attrs.get("stats_group") == "stats_a" else "stats_a"
        self._write_stats(stats, merged, grid)
        dt = time.perf_counter() - t0
        if b:
            self._get("store_s")[n0 : n0 + b] = np.full(b, dt / b)  # this batch's storage, per run
        self._commit(committed=n0 + b, stats_group=stats)
        return time.perf_counter() - t0

    def _write_stats(self, name: str, merged: Moments, grid: Grid) -> None:
        """The Moments into group `name`: one array per field, its parts stacked along a leading axis."""
        import zarr

        if name not in self._arrays:
            g = zarr.open_group(self.group.store, path=name, mode="a")
            if "time" not in g:
                g.create_array("time", data=grid.time, chunks=(grid.K,), dimension_names=("time",))
            self._arrays[name] = {k: g[k] for k in g.array_keys()}
            self._arrays[name]["_group"] = g
        arrays = self._arrays[name]
        for field, parts in merged.parts.items():
            v = np.stack([_widen(p, parts["sum_hi"].shape) for p in parts.values()])
            if field not in arrays:
                dims = ("part", "time") if v.ndim == 2 else ("part", "time", "component")
                arrays[field] = arrays["_group"].create_array(
                    field,
                    shape=v.shape,
                    dtype=v.dtype,
                    chunks=v.shape,
                    dimension_names=dims,
                    attributes={"parts": list(parts)},
                    compressors=None,  # rewritten at every commit: compressing it costs more than it saves
                )
            arrays[field][...] = v

    def finish(self) -> None:
        """Trim every per-run array to the committed runs (a plain xarray.open_zarr then sees just them)."""
        n = self.committed
        for k in list(self.group.array_keys()):
            a = self._get(k)
            if k != "time" and a.shape[0] != n and n > 0:
                a.resize((n, *a.shape[1:]))

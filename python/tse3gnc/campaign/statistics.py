"""Statistics of a campaign from its merged Moments (per time step) and its per-run scalars (exact quantiles).

``time_dataset`` turns the Moments into an xarray Dataset along ``time`` (the variables are listed in the
package docstring); ``summarize_campaign`` gives the summary dict (summary.json) from that Dataset and the
per-run Dataset along ``run``.
"""

from __future__ import annotations

import math
import warnings
from collections.abc import Sequence
from typing import Any

import numpy as np

from ..filter import chi2_interval
from ..results import STATS_AFTER_S
from .moments import Moments
from .simulate import EST_RMS, SERIES

__all__ = ["consistency", "consistency_from_sums", "time_dataset", "summarize_campaign", "quantiles"]

#: The two-sided band of the runs' spread drawn around the mean (normal: 95 %).
BAND_Z = 1.959963984540054


def consistency(
    values: np.ndarray, dof: int, level: float = 0.95, mask: np.ndarray | None = None
) -> dict[str, Any]:
    """Across-run consistency of a (runs, K) array of NEES or NIS values (NaN = no value at that sample).

    Returns mean (K,), count (K,), lo and hi (K,) (the chi-square band of the mean for that count, from the
    C++ ``tse3gnc.filter.chi2_interval``), inside (K,) boolean and fraction: the share of the samples with
    data (and in mask, if given) whose mean is inside its band. For consistent errors the fraction is
    `level` on average.
    """
    v = np.asarray(values, dtype=float)
    if v.ndim != 2:
        raise ValueError(f"argument 'values' must be a (runs, K) array, got shape {v.shape}")
    finite = np.isfinite(v)
    return consistency_from_sums(np.where(finite, v, 0.0).sum(axis=0), finite.sum(axis=0), dof, level, mask)


def consistency_from_sums(
    total: np.ndarray, count: np.ndarray, dof: int, level: float = 0.95, mask: np.ndarray | None = None
) -> dict[str, Any]:
    """consistency() from the per-sample sums and counts (the mergeable form)."""
    count = np.asarray(count)
    with np.errstate(invalid="ignore", divide="ignore"):
        mean = np.where(count > 0, np.asarray(total, dtype=float) / np.maximum(count, 1), np.nan)
    lo = np.full(count.shape, np.nan)
    hi = np.full(count.shape, np.nan)
    for n in np.unique(count):
        if n > 0:
            lo[count == n], hi[count == n] = chi2_interval(dof, int(n), level)
    has = count > 0
    inside = has & (mean >= lo) & (mean <= hi)
    use = has if mask is None else has & np.asarray(mask, dtype=bool)
    fraction = float(inside[use].mean()) if use.any() else None
    return {"mean": mean, "count": count, "lo": lo, "hi": hi, "inside": inside, "fraction": fraction}


def time_dataset(m: Moments, time: np.ndarray, nees_dof: int, nis_dof: int, level: float = 0.95) -> Any:
    """The merged statistics along time as an xarray Dataset (variables: see the package docstring)."""
    import xarray as xr

    v: dict[str, Any] = {}
    for s in SERIES:
        mean, std = m.mean(s), m.std(s)
        lo, hi = m.minimum(s), m.maximum(s)
        v[f"{s}_count"] = ("time", m.count(s))
        v[f"{s}_mean"] = ("time", mean)
        v[f"{s}_std"] = ("time", std)
        v[f"{s}_rms"] = ("time", m.rms(s))
        v[f"{s}_min"] = ("time", lo)
        v[f"{s}_max"] = ("time", hi)
        with np.errstate(invalid="ignore"):
            v[f"{s}_lo"] = ("time", np.clip(mean - BAND_Z * std, lo, hi))
            v[f"{s}_hi"] = ("time", np.clip(mean + BAND_Z * std, lo, hi))
    for name, dof in (("nees", nees_dof), ("nis", nis_dof)):
        c = consistency_from_sums(m.total(name), m.count(name), dof, level)
        v[f"{name}_band_lo"] = ("time", c["lo"])
        v[f"{name}_band_hi"] = ("time", c["hi"])
        v[f"{name}_inside"] = ("time", c["inside"])
    v["rms_err"] = (("time", "component"), m.rms("err"))
    v["mean_sigma"] = (("time", "component"), m.rms("sigma"))
    comps = [f"{g}_{a}" for g in ("theta", "rho", "omega", "v") for a in "xyz"]
    ds = xr.Dataset(v, coords={"time": np.asarray(time, dtype=float), "component": comps})
    ds.attrs.update(nees_dof=int(nees_dof), nis_dof=int(nis_dof), band_level=float(level), band_z=BAND_Z)
    return ds


def quantiles(x: Any, qs: Sequence[float] = (0.05, 0.5, 0.95)) -> dict[str, float] | None:
    """Exact quantiles (np.nanquantile, linear) of per-run values; None if none is finite."""
    v = np.asarray(x, dtype=float)
    if not np.isfinite(v).any():
        return None
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)
        return {f"{q:g}": float(np.nanquantile(v, q)) for q in qs}


def _num(x: Any) -> float | None:
    x = float(x)
    return x if math.isfinite(x) else None


def _mean_of(runs: Any, key: str) -> float | None:
    if key not in runs:
        return None
    v = np.asarray(runs[key].values, dtype=float)
    return _num(np.nanmean(v)) if np.isfinite(v).any() else None


def summarize_campaign(runs: Any, st: Any, m: Moments, manifest: dict[str, Any]) -> dict[str, Any]:
    """The campaign summary (summary.json) from the per-run Dataset, the time Dataset and the Moments."""
    n = int(runs.sizes["run"])
    t = st["time"].values
    after = t >= min(STATS_AFTER_S, 0.5 * t[-1])
    completed = np.asarray(runs["completed"].values, dtype=bool)
    conv = np.where(completed, runs["t_pos_5pct_s"].values, np.nan)

    def band_fraction(name: str, mask: np.ndarray | None = None) -> float | None:
        has = st[f"{name}_count"].values > 0
        use = has if mask is None else has & mask
        return float(st[f"{name}_inside"].values[use].mean()) if use.any() else None

    def mean_over(name: str, mask: np.ndarray) -> float | None:
        c = m.count(name)[mask].sum()
        return _num(m.total(name)[mask].sum() / c) if c else None

    nees_dof, nis_dof = int(st.attrs["nees_dof"]), int(st.attrs["nis_dof"])
    use_filter = bool((st["nees_count"].values > 0).any())
    return {
        "scenario": manifest["scenario"],
        "seed": manifest["seed"],
        "nav": manifest["nav"],
        "filter": manifest.get("filter"),
        "retention": manifest.get("retention"),
        "runs": n,
        "config_hash": manifest["config_hash"],
        "converged_fraction": int(np.isfinite(conv).sum()) / n,
        "completed_fraction": float(completed.mean()),
        "collided_fraction": float(np.asarray(runs["collided"].values, dtype=bool).mean()),
        "t_pos_5pct_s": quantiles(conv),
        "t_pos_1pct_s": quantiles(runs["t_pos_1pct_s"].values),
        "t_att_5deg_s": quantiles(runs["t_att_5deg_s"].values),
        "converged_fraction_att_5deg": int(np.isfinite(runs["t_att_5deg_s"].values).sum()) / n,
        "mean_nees": mean_over("nees", after) if use_filter else None,
        "mean_nis": mean_over("nis", np.ones_like(after)) if use_filter else None,
        "nees_dof": nees_dof,
        "nis_dof": nis_dof,
        "band_level": float(st.attrs["band_level"]),
        "nees_band_fraction": band_fraction("nees") if use_filter else None,
        "nees_band_fraction_after_s": band_fraction("nees", after) if use_filter else None,
        "nis_band_fraction": band_fraction("nis") if use_filter else None,
        "nis_band_fraction_after_s": band_fraction("nis", after) if use_filter else None,
        "stats_after_s": float(min(STATS_AFTER_S, 0.5 * t[-1])),
        "nees_band_final": [float(st["nees_band_lo"].values[-1]), float(st["nees_band_hi"].values[-1])]
        if use_filter
        else None,
        "pos_err_late_rms_m": quantiles(runs["pos_err_late_rms_m"].values),
        "att_err_late_rms_deg": quantiles(runs["att_err_late_rms_deg"].values),
        "est_rms": {
            k: float(np.sqrt(np.nanmean(np.asarray(runs[f"est_rms_{k}"].values, dtype=float) ** 2)))
            for k in EST_RMS
        },
        "frac_inside_3sigma": _mean_of(runs, "frac_inside_3sigma"),
        "delta_v_mps": quantiles(runs["delta_v_mps"].values),
        "peak_force_N": quantiles(runs["peak_force_N"].values),
        "peak_torque_Nm": quantiles(runs["peak_torque_Nm"].values),
        "run_wall_s_mean": _mean_of(runs, "loop_s"),
        "run_worker_s_mean": _mean_of(runs, "worker_s"),
        "run_setup_s_mean": _mean_of(runs, "setup_s"),
        "run_post_s_mean": _mean_of(runs, "post_s"),
        "run_store_s_mean": _mean_of(runs, "store_s"),
        "run_loop_cpu_s_mean": _mean_of(runs, "loop_cpu_s"),
        "run_cpu_s_mean": _mean_of(runs, "cpu_s"),
    }

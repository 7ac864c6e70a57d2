"""Statistics across the runs of a campaign: chi-square consistency bands, envelopes, the summary."""

from __future__ import annotations

import json
import math
import warnings
from collections.abc import Iterable, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from ..filter import chi2_interval
from ..results import STATS_AFTER_S
from .figures import figures as _figures
from .storage import MANIFEST, CampaignError, finished_runs, load_run

__all__ = ["consistency", "campaign_statistics"]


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
    count = finite.sum(axis=0)
    total = np.where(finite, v, 0.0).sum(axis=0)
    return consistency_from_sums(total, count, dof, level, mask)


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


def _quantiles(x: Iterable[float | None], qs: Sequence[float] = (0.05, 0.5, 0.95)) -> dict[str, float] | None:
    v = np.asarray([float(y) for y in x if y is not None and math.isfinite(float(y))])
    if v.size == 0:
        return None
    return {f"{q:g}": float(np.quantile(v, q)) for q in qs}


def _none_if_nan(x: float) -> float | None:
    return None if x is None or not math.isfinite(x) else float(x)


def _nanquantile_cols(x: np.ndarray, qs: Sequence[float]) -> np.ndarray:
    """np.nanquantile over the runs (axis 0); NaN where no run has a value (no warning)."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)  # all-NaN columns: NaN is the answer
        return np.nanquantile(np.asarray(x, dtype=float), qs, axis=0)


def campaign_statistics(
    out: str | Path, runs: int | None = None, figures: bool = True, level: float = 0.95
) -> tuple[dict[str, Any], dict[str, np.ndarray]]:
    """Statistics across the finished runs of a campaign folder (index < runs if given).

    Returns (summary, series): the summary.json dict (without wall_s) and the across-run time series
    (t, NEES and NIS mean/band, error envelopes, RMS estimation error and mean filter sigma per component).
    """
    folder = Path(out)
    manifest = json.loads((folder / MANIFEST).read_text())
    files = sorted((i, p) for i, p in finished_runs(folder).items() if runs is None or i < runs)
    if not files:
        raise CampaignError(f"{folder}: no finished runs")
    # Runs that stopped early (e.g. the truth hit the body) are shorter: pad them with NaN to the longest.
    lengths = []
    for _, p in files:
        with np.load(p, allow_pickle=False) as f:
            lengths.append(len(f["t"]))
    longest = int(np.argmax(lengths))
    first = load_run(files[longest][1])
    K = len(first["t"])
    n = len(files)
    t = first["t"]
    keys = ("nees", "nis", "pos_err", "att_err", "est_pos_err", "est_att_err", "force", "torque")
    series = {
        k: np.full((n, K), np.nan, dtype=np.float64 if k in ("nees", "nis") else np.float32) for k in keys
    }
    err2 = np.zeros((K, 12))
    var = np.zeros((K, 12))
    cnt = np.zeros((K, 1))
    summaries = []
    nis_dof = int(first["nis_dof"])
    dof = int(first["err"].shape[1])
    for j, (_, p) in enumerate(files):
        r = first if j == longest else load_run(p)
        k = min(K, len(r["t"]))
        for key in keys:
            series[key][j, :k] = r[key][:k]
        e = r["err"][:k].astype(float)
        s = r["sigma"][:k].astype(float)
        err2[:k] += e * e
        var[:k] += s * s
        cnt[:k] += 1.0
        summaries.append(r["summary"])
    nav = manifest["nav"]
    # With nav = truth the filter still runs on the same measurements: its consistency is still measured.
    use_filter = bool(np.isfinite(series["nees"]).any())
    after = t >= min(STATS_AFTER_S, 0.5 * t[-1])
    nees = consistency(series["nees"], dof, level) if use_filter else None
    nis = consistency(series["nis"], nis_dof, level) if use_filter else None
    # A run converged if its position error came within 5 % of the initial one and stayed there to the end
    # of a completed run (one stopped early, e.g. by a collision, did not).
    completed = [s.get("termination", "completed") == "completed" for s in summaries]
    conv = [s["t_pos_5pct_s"] if ok else None for s, ok in zip(summaries, completed, strict=True)]
    n_conv = sum(c is not None for c in conv)

    def mean_of(key: str) -> float | None:
        v = [s[key] for s in summaries if s.get(key) is not None]
        return float(np.mean(v)) if v else None

    summary: dict[str, Any] = {
        "scenario": manifest["scenario"],
        "seed": manifest["seed"],
        "nav": nav,
        # the runs' filter (one per campaign: it is part of the configuration hash)
        "filter": str(summaries[0].get("filter", "ukf")) if summaries else None,
        "runs": n,
        "config_hash": manifest["config_hash"],
        "converged_fraction": n_conv / n,
        "completed_fraction": sum(completed) / n,
        "collided_fraction": sum(bool(s.get("collided", False)) for s in summaries) / n,
        "t_pos_5pct_s": _quantiles(conv),
        "t_pos_1pct_s": _quantiles(s["t_pos_1pct_s"] for s in summaries),
        "t_att_5deg_s": _quantiles(s["t_att_5deg_s"] for s in summaries),
        "converged_fraction_att_5deg": sum(s["t_att_5deg_s"] is not None for s in summaries) / n,
        "mean_nees": None,
        "mean_nis": None,
        "nees_dof": dof,
        "nis_dof": nis_dof,
        "band_level": level,
        "nees_band_fraction": None,
        "nees_band_fraction_after_s": None,
        "nis_band_fraction": None,
        "nis_band_fraction_after_s": None,
        "stats_after_s": float(min(STATS_AFTER_S, 0.5 * t[-1])),
        "nees_band_final": None,
        "pos_err_late_rms_m": _quantiles(s["pos_err_late_rms_m"] for s in summaries),
        "att_err_late_rms_deg": _quantiles(s["att_err_late_rms_deg"] for s in summaries),
        "est_rms": {
            k: float(np.sqrt(np.mean([s["est_rms"][k] ** 2 for s in summaries])))
            for k in summaries[0]["est_rms"]
        },
        "frac_inside_3sigma": mean_of("frac_inside_3sigma"),
        "delta_v_mps": _quantiles(s["delta_v_mps"] for s in summaries),
        "peak_force_N": _quantiles(s["peak_force_N"] for s in summaries),
        "peak_torque_Nm": _quantiles(s["peak_torque_Nm"] for s in summaries),
        "run_wall_s_mean": mean_of("wall_s"),
        "run_worker_s_mean": mean_of("worker_s"),
    }
    if use_filter and nees is not None and nis is not None:
        with np.errstate(invalid="ignore"):
            summary["mean_nees"] = _none_if_nan(float(np.nanmean(series["nees"][:, after])))
            summary["mean_nis"] = _none_if_nan(float(np.nanmean(series["nis"])))
        summary["nees_band_fraction"] = nees["fraction"]
        summary["nees_band_fraction_after_s"] = consistency(series["nees"], dof, level, mask=after)[
            "fraction"
        ]
        summary["nis_band_fraction"] = nis["fraction"]
        summary["nis_band_fraction_after_s"] = consistency(series["nis"], nis_dof, level, mask=after)[
            "fraction"
        ]
        summary["nees_band_final"] = [float(nees["lo"][-1]), float(nees["hi"][-1])]
    stats: dict[str, np.ndarray] = {"t": t, "rms_err": np.sqrt(err2 / cnt), "mean_sigma": np.sqrt(var / cnt)}
    for key in ("pos_err", "att_err", "est_pos_err", "est_att_err"):
        stats[key] = _nanquantile_cols(series[key], (0.05, 0.5, 0.95))
    for name, c in (("nees", nees), ("nis", nis)):
        if c is not None:
            for part in ("mean", "count", "lo", "hi"):
                stats[f"{name}_{part}"] = c[part]
    if figures:
        _figures(folder, summary, stats, conv)
    return summary, stats

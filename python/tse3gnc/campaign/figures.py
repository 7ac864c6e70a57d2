"""Figures of a campaign from its two Datasets: NEES/NIS against their chi-square bands, error envelopes,
convergence times. Each figure is returned as PNG bytes (the caller writes it beside the store)."""

from __future__ import annotations

import functools
import io
from typing import Any

import numpy as np

from ..forked import Pending

__all__ = ["figures"]


def _png(fig: Any) -> bytes:
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=120)
    return buf.getvalue()


def _fig(rows: int, cols: int, size: tuple[float, float], sharex: bool = False) -> tuple[Any, Any]:
    """A Figure without pyplot (no global state, no GUI backend: cheaper to import and to make)."""
    from matplotlib.figure import Figure

    fig = Figure(figsize=size)
    # fixed margins: a layout engine (tight, constrained) renders the figure once more to measure it, which
    # doubled the cost of the figures
    fig.subplots_adjust(left=0.1, right=0.97, bottom=0.1, top=0.86, hspace=0.3, wspace=0.3)
    return fig, fig.subplots(rows, cols, sharex=sharex)


_MAX_POINTS = 1000


def _thin(y: np.ndarray, kind: str) -> np.ndarray:
    """At most about _MAX_POINTS samples for drawing: windows of w samples give their first sample, or their
    minimum ("min", "lo") or maximum ("max", "hi"), so an envelope stays an envelope."""
    w = -(-len(y) // _MAX_POINTS)
    if w <= 1:
        return y
    pad = np.full(-len(y) % w, np.nan)
    blocks = np.concatenate([y, pad]).reshape(-1, w)
    with np.errstate(invalid="ignore"):
        if kind in ("min", "lo"):
            return np.fmin.reduce(blocks, axis=1)
        if kind in ("max", "hi"):
            return np.fmax.reduce(blocks, axis=1)
    return blocks[:, 0]


def _title(summary: dict[str, Any]) -> str:
    return (
        f"{summary['scenario']}: {summary['runs']} runs (seed {summary['seed']}, nav = {summary['nav']}, "
        f"filter = {summary.get('filter')})"
    )


def _nees(summary: dict[str, Any], st: Any) -> bytes:
    t = st["time"].values
    fig, axes = _fig(2, 1, (8, 6.5), sharex=True)
    for ax, name, dof in ((axes[0], "nees", summary["nees_dof"]), (axes[1], "nis", summary["nis_dof"])):
        mean = st[f"{name}_mean"].values
        m = np.isfinite(mean)
        ax.plot(t[m], mean[m], lw=0.8, color="tab:blue", label=f"mean {name.upper()} over runs")
        ax.fill_between(
            t[m],
            st[f"{name}_band_lo"].values[m],
            st[f"{name}_band_hi"].values[m],
            color="tab:green",
            alpha=0.3,
            label=f"{100 * summary['band_level']:.0f} % chi-square band (dof {dof})",
        )
        ax.axhline(dof, color="k", lw=0.6, ls="--")
        span = mean[m]
        if span.size and np.nanmax(span) > 10 * max(np.nanmin(span), 1e-300):
            ax.set_yscale("log")  # an inconsistent transient spans decades; a consistent mean does not
        frac = summary[f"{name}_band_fraction"] or 0.0
        ax.set_ylabel(name.upper())
        ax.set_title(f"{name.upper()}: {100 * frac:.1f} % of samples inside the band", fontsize=9)
        ax.legend(fontsize=8, loc="upper right")
    axes[1].set_xlabel("t [s]")
    fig.suptitle(_title(summary), fontsize=10)
    return _png(fig)


def _envelopes(summary: dict[str, Any], st: Any) -> bytes:
    t = st["time"].values
    fig, axes = _fig(2, 2, (10, 6.5), sharex=True)
    panels = (
        ("pos_err", "tracking position error [m]"),
        ("att_err", "tracking attitude error [deg]"),
        ("est_pos_err", "estimation position error [m]"),
        ("est_att_err", "estimation attitude error [deg]"),
    )
    for ax, (key, label) in zip(axes.ravel(), panels, strict=True):

        def pos(name: str, key: str = key) -> np.ndarray:
            return _thin(np.maximum(st[f"{key}_{name}"].values, 1e-12), name)  # log axes

        tt = _thin(t, "mean")
        ax.fill_between(tt, pos("min"), pos("max"), color="tab:blue", alpha=0.12, label="min-max")
        ax.fill_between(tt, pos("lo"), pos("hi"), color="tab:blue", alpha=0.3, label="mean +- 1.96 sd")
        ax.plot(tt, pos("mean"), color="tab:blue", lw=1.0, label="mean")
        ax.set_yscale("log")
        ax.set_ylabel(label, fontsize=9)
        ax.legend(fontsize=8)
    for ax in axes[1]:
        ax.set_xlabel("t [s]")
    fig.suptitle(f"{_title(summary)}: error envelopes across runs", fontsize=10)
    return _png(fig)


def _convergence(summary: dict[str, Any], completed: np.ndarray, t5: np.ndarray) -> bytes:
    n = summary["runs"]
    fig, ax = _fig(1, 1, (7, 4))
    c = np.where(completed, t5, np.nan)
    c = c[np.isfinite(c)]
    if c.size:
        ax.hist(c, bins=max(5, min(50, int(np.sqrt(c.size)) * 2)), color="tab:blue", alpha=0.8)
    ax.set_xlabel("time to position error within 5 % of its initial value, staying [s]")
    ax.set_ylabel("runs")
    ax.set_title(f"{_title(summary)}\nconverged {c.size} of {n} ({100 * c.size / n:.1f} %)", fontsize=9)
    return _png(fig)


def figures(summary: dict[str, Any], runs: Any, st: Any, workers: int | None = None) -> dict[str, bytes]:
    """{"nees.png", "envelopes.png", "convergence.png": PNG bytes} (the first only if the filter ran),
    drawn in up to `workers` forked processes (tse3gnc.forked; default 2 on a machine with 2 cores)."""
    tasks = {}
    if summary.get("nees_band_fraction") is not None:
        tasks["nees.png"] = functools.partial(_nees, summary, st)
    tasks["envelopes.png"] = functools.partial(_envelopes, summary, st)
    # the histogram needs one column only: loaded here (a lazily opened store is not read after a fork)
    done = np.asarray(runs["completed"].values), np.asarray(runs["t_pos_5pct_s"].values)
    tasks["convergence.png"] = functools.partial(_convergence, summary, *done)
    return {k: v for k, (v, _, _) in Pending(tasks, workers).wait().items()}

"""Figures of a campaign: NEES/NIS against their chi-square bands, error envelopes, convergence times."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

__all__ = ["figures"]


def figures(folder: Path, summary: dict[str, Any], st: dict[str, np.ndarray], conv: list[Any]) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    t = st["t"]
    n = summary["runs"]
    title = (
        f"{summary['scenario']}: {n} runs (seed {summary['seed']}, nav = {summary['nav']}, "
        f"filter = {summary.get('filter', 'ukf')})"
    )
    if "nees_mean" in st:
        fig, axes = plt.subplots(2, 1, figsize=(8, 6.5), sharex=True)
        for ax, name, dof in ((axes[0], "nees", summary["nees_dof"]), (axes[1], "nis", summary["nis_dof"])):
            m = np.isfinite(st[f"{name}_mean"])
            frac = summary[f"{name}_band_fraction"]
            ax.plot(
                t[m], st[f"{name}_mean"][m], lw=0.8, color="tab:blue", label=f"mean {name.upper()} over runs"
            )
            ax.fill_between(
                t[m],
                st[f"{name}_lo"][m],
                st[f"{name}_hi"][m],
                color="tab:green",
                alpha=0.3,
                label=f"{100 * summary['band_level']:.0f} % chi-square band (dof {dof})",
            )
            ax.axhline(dof, color="k", lw=0.6, ls="--")
            span = st[f"{name}_mean"][m]
            if span.size and np.nanmax(span) > 10 * max(np.nanmin(span), 1e-300):
                ax.set_yscale("log")  # an inconsistent transient spans decades; a consistent mean does not
            ax.set_ylabel(name.upper())
            ax.set_title(f"{name.upper()}: {100 * (frac or 0):.1f} % of samples inside the band", fontsize=9)
            ax.legend(fontsize=8, loc="upper right")
        axes[1].set_xlabel("t [s]")
        fig.suptitle(title, fontsize=10)
        fig.tight_layout()
        fig.savefig(folder / "nees.png", dpi=120)
        plt.close(fig)
    fig, axes = plt.subplots(2, 2, figsize=(10, 6.5), sharex=True)
    panels = (
        ("pos_err", "tracking position error [m]"),
        ("att_err", "tracking attitude error [deg]"),
        ("est_pos_err", "estimation position error [m]"),
        ("est_att_err", "estimation attitude error [deg]"),
    )
    for ax, (key, label) in zip(axes.ravel(), panels, strict=True):
        q = st[key]
        ax.fill_between(
            t, np.maximum(q[0], 1e-12), np.maximum(q[2], 1e-12), color="tab:blue", alpha=0.3, label="5-95 %"
        )
        ax.plot(t, np.maximum(q[1], 1e-12), color="tab:blue", lw=1.0, label="median")
        ax.set_yscale("log")
        ax.set_ylabel(label, fontsize=9)
        ax.legend(fontsize=8)
    for ax in axes[1]:
        ax.set_xlabel("t [s]")
    fig.suptitle(f"{title}: error envelopes across runs", fontsize=10)
    fig.tight_layout()
    fig.savefig(folder / "envelopes.png", dpi=120)
    plt.close(fig)
    fig, ax = plt.subplots(figsize=(7, 4))
    c = np.asarray([x for x in conv if x is not None], dtype=float)
    if c.size:
        ax.hist(c, bins=max(5, min(50, int(np.sqrt(c.size)) * 2)), color="tab:blue", alpha=0.8)
    ax.set_xlabel("time to position error within 5 % of its initial value, staying [s]")
    ax.set_ylabel("runs")
    ax.set_title(f"{title}\nconverged {c.size} of {n} ({100 * c.size / n:.1f} %)", fontsize=9)
    fig.tight_layout()
    fig.savefig(folder / "convergence.png", dpi=120)
    plt.close(fig)

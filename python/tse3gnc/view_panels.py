"""The linked panels under the run view's 3-D scene: estimation errors with +-3 sigma (filter coordinates),
NEES and NIS with their 95 % chi-square bands, and the control force and moment, at display decimation."""

from __future__ import annotations

from typing import Any

import numpy as np

from .view_scene import Context

__all__ = ["panels_of"]

_DEG = 180.0 / np.pi
_AXES = "xyz"
_PANEL_COLORS = ("#d62728", "#2ca02c", "#1f77b4")


def panels_of(ctx: Context, idx: np.ndarray) -> list[dict[str, Any]]:
    """The linked panels: (row, col, title, traces as (name, y, color, dash), y range, log)."""
    from .filter import chi2_quantile

    d = ctx.d
    t = d["t"]
    late = t >= 0.2 * t[-1]
    out: list[dict[str, Any]] = []
    for col, (lo, unit, scale, label) in enumerate(((3, "m", 1.0, "position"), (0, "deg", _DEG, "attitude"))):
        err = np.asarray(d["err"][:, lo : lo + 3]) * scale
        sig = 3.0 * np.asarray(d["sigma"][:, lo : lo + 3]) * scale
        lim = 1.15 * max(float(np.nanmax(sig[late])), float(np.nanpercentile(np.abs(err[late]), 99.5)))
        lines = []
        for j in range(3):
            c = _PANEL_COLORS[j]
            lines.append((f"{label} error {_AXES[j]}", err[idx, j], c, "solid"))
            lines.append((f"+3 sigma {_AXES[j]}", sig[idx, j], c, "dot"))
            lines.append((f"-3 sigma {_AXES[j]}", -sig[idx, j], c, "dot"))
        out.append(
            {
                "row": 2,
                "col": col + 1,
                "title": f"{label} estimation error and +-3 sigma [{unit}] (filter coordinates)",
                "lines": lines,
                "range": [-lim, lim],
                "log": False,
            }
        )
    nis_dof = int(np.asarray(d["meas"]).shape[1]) if "meas" in d else 12
    for col, (key, dof) in enumerate((("nees", 12), ("nis", nis_dof))):
        y = np.asarray(d[key], float)
        lo_b, hi_b = (float(chi2_quantile(p, dof)) for p in (0.025, 0.975))
        yi = y[idx]
        if key == "nis":  # NIS exists only at the updates: show every update, not every s-th sample
            ok = np.isfinite(y)
            yi = np.where(np.isfinite(yi), yi, np.nan)
            if ok.sum() <= 2 * len(idx):
                yi = y
        fin = y[np.isfinite(y) & (y > 0)]
        ymin = min(lo_b, float(np.percentile(fin, 1))) if fin.size else lo_b
        ymax = max(hi_b, float(fin.max())) if fin.size else hi_b
        lines = [
            (key.upper(), yi, "#444444", "solid"),
            (f"95 % chi-square ({dof} dof)", np.full(len(idx), lo_b), "#2ca02c", "dash"),
            ("", np.full(len(idx), hi_b), "#2ca02c", "dash"),
        ]
        out.append(
            {
                "row": 3,
                "col": col + 1,
                "title": f"{key.upper()} (95 % chi-square band, {dof} dof)",
                "lines": lines,
                "range": [np.log10(ymin) - 0.1, np.log10(ymax) + 0.1],
                "log": True,
                "full_x": key == "nis" and len(yi) == len(y),
            }
        )
    if "u" in d:
        u = np.asarray(d["u"], float)
        for col, (lo, label, unit) in enumerate(((3, "force", "N"), (0, "moment", "N m"))):
            w = u[:, lo : lo + 3]
            span = float(np.nanmax(np.abs(w))) or 1.0
            out.append(
                {
                    "row": 4,
                    "col": col + 1,
                    "title": f"control {label} in S [{unit}]",
                    "lines": [
                        (f"{label[0].upper()}_{_AXES[j]}", w[idx, j], _PANEL_COLORS[j], "solid")
                        for j in range(3)
                    ],
                    "range": [-1.08 * span, 1.08 * span],
                    "log": False,
                }
            )
    return out

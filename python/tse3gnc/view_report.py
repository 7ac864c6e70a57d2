"""The campaign report: one self-contained HTML page for a Monte Carlo campaign, built from the two xarray
Datasets of its store (tse3gnc.campaign.open_campaign; their variables: tse3gnc.campaign's docstring).

``runs``, along ``run``: the outcomes (OUTCOMES, those present), and the dispersed parameters: every other
variable along ``run`` alone (or ``run`` and one ``<name>_axis``) that is not bookkeeping
(tse3gnc.campaign.simulate.BOOKKEEPING) and varies across the runs; a vector is plotted as its norm, or per
axis for factors around 1. ``runs.attrs["manifest"]``: scenario, seed, nav, filter.

``stats``, along ``time``: ``nees_mean`` and ``nis_mean`` with their chi-square 95 % band of the mean
(``nees_band_lo``, ``nees_band_hi``, ...); for the errors ``pos_err``, ``att_err``, ``est_pos_err``,
``est_att_err``: ``S_mean`` with ``[S_lo, S_hi]`` (mean -+ 1.96 sd, clipped) and ``[S_min, S_max]`` (the
envelope); attributes ``nees_dof``, ``nis_dof``, ``band_level``.

Each point of a scatter plot has the run index in its hover label; clicking it (or the run's row in the
table) shows the command that draws that run's view, ``tse3gnc view CAMPAIGN --run I``, and opens the view
if the report was made with rendered views (``views``: run index -> relative file name).
"""

from __future__ import annotations

import html
from pathlib import Path
from typing import Any

import numpy as np

from . import view_html

__all__ = ["OUTCOMES", "parameters", "build_figures", "write_report"]

#: Outcomes plotted against the parameters (those present in `runs`), with their labels.
OUTCOMES = {
    "t_pos_5pct_s": "position within 5 % after [s]",
    "pos_err_late_rms_m": "position error, 2nd half RMS [m]",
    "att_err_late_rms_deg": "attitude error, 2nd half RMS [deg]",
    "mean_nees": "mean NEES",
    "delta_v_mps": "delta-v [m/s]",
}

_ENVELOPES = {
    "pos_err": "tracking position error [m]",
    "att_err": "tracking attitude error [deg]",
    "est_pos_err": "estimation position error [m]",
    "est_att_err": "estimation attitude error [deg]",
}
_PARTS = ("mean", "lo", "hi", "min", "max")


def parameters(runs: Any) -> dict[str, np.ndarray]:
    """The dispersed parameters that vary across the runs, as label -> (run,) values."""
    from .campaign.simulate import BOOKKEEPING, OPTICAL_NIS, OPTICAL_SCALARS, SCALARS

    skip = set(BOOKKEEPING) | set(SCALARS) | set(OUTCOMES) | set(OPTICAL_SCALARS) | set(OPTICAL_NIS)
    out: dict[str, np.ndarray] = {}
    for name in sorted(str(v) for v in runs.data_vars):
        dims = runs[name].dims
        along_run = dims == ("run",) or (len(dims) == 2 and dims[0] == "run" and dims[1].endswith("_axis"))
        if name in skip or name.startswith("est_rms_") or not along_run:
            continue
        x = np.asarray(runs[name].values, float)
        if x.ndim == 1:
            cols = {name: x}
        elif np.allclose(np.nanmedian(x), 1.0, atol=0.5):  # factors around 1, one per axis
            cols = {f"{name}[{j}]": x[:, j] for j in range(x.shape[1])}
        else:
            cols = {f"|{name}|": np.linalg.norm(x, axis=1)}
        for label, v in cols.items():
            if np.isfinite(v).any() and float(np.nanmax(v) - np.nanmin(v)) > 0.0:
                out[label] = v
    return out


def _band(fig: Any, t: np.ndarray, lo: np.ndarray, hi: np.ndarray, color: str, name: str, rc: tuple) -> None:
    import plotly.graph_objects as go

    fig.add_trace(go.Scatter(x=t, y=hi, line={"width": 0}, showlegend=False, hoverinfo="skip"), *rc)
    fig.add_trace(
        go.Scatter(x=t, y=lo, fill="tonexty", fillcolor=color, line={"width": 0}, name=name,
                   showlegend=name is not None, hoverinfo="skip"), *rc,
    )  # fmt: skip


def _time_figure(stats: Any) -> Any:
    import plotly.graph_objects as go
    from plotly.subplots import make_subplots

    t = np.asarray(stats["time"].values, float)
    has = [
        n for n in ("nees", "nis") if f"{n}_mean" in stats and np.isfinite(stats[f"{n}_mean"].values).any()
    ]
    env = [k for k in _ENVELOPES if f"{k}_mean" in stats]
    level = 100 * float(stats.attrs.get("band_level", 0.95))
    titles = [f"{n.upper()}: mean over runs, chi-square {level:.0f} % band" for n in has]
    titles += [_ENVELOPES[k] + f": mean, {level:.0f} % band, min-max" for k in env]
    rows = (len(titles) + 1) // 2
    fig = make_subplots(rows=rows, cols=2, subplot_titles=titles, vertical_spacing=0.12 / max(rows, 1) * 2)
    for pos, n in enumerate(has):
        rc = (pos // 2 + 1, pos % 2 + 1)
        dof = stats.attrs.get(f"{n}_dof", "")
        lo, hi, m = (np.asarray(stats[f"{n}_{p}"].values, float) for p in ("band_lo", "band_hi", "mean"))
        _band(fig, t, lo, hi, "rgba(44,160,44,0.3)", f"{n.upper()} band ({dof} dof)", rc)
        fig.add_trace(
            go.Scatter(x=t, y=m, line={"color": "#1f77b4", "width": 1}, name=f"mean {n.upper()}"), *rc
        )
        fig.update_yaxes(type="log", row=rc[0], col=rc[1])
    for pos, k in enumerate(env, start=len(has)):
        rc = (pos // 2 + 1, pos % 2 + 1)
        v = {p: np.maximum(np.asarray(stats[f"{k}_{p}"].values, float), 1e-12) for p in _PARTS}
        first = pos == len(has)
        _band(fig, t, v["min"], v["max"], "rgba(31,119,180,0.12)", "min-max" if first else None, rc)
        _band(fig, t, v["lo"], v["hi"], "rgba(31,119,180,0.35)", "mean -+ 1.96 sd" if first else None, rc)
        fig.add_trace(
            go.Scatter(
                x=t, y=v["mean"], line={"color": "#1f77b4", "width": 1}, name="mean", showlegend=first
            ),
            *rc,
        )
        fig.update_yaxes(type="log", row=rc[0], col=rc[1])
    fig.update_xaxes(title_text="t [s]")
    fig.update_layout(height=300 * rows, margin={"t": 40, "b": 40, "l": 60, "r": 20})
    return fig


def _scatter_figure(runs: Any, params: dict[str, np.ndarray]) -> Any:
    import plotly.graph_objects as go
    from plotly.subplots import make_subplots

    outs = [k for k in OUTCOMES if k in runs]
    idx = np.asarray(runs["run"].values, int)
    rows, cols = max(len(params), 1), max(len(outs), 1)
    fig = make_subplots(rows=rows, cols=cols, horizontal_spacing=0.05, vertical_spacing=0.3 / rows)
    for i, (label, x) in enumerate(params.items()):
        for j, key in enumerate(outs):
            y = np.asarray(runs[key].values, float)
            fig.add_trace(
                go.Scattergl(
                    x=x,
                    y=y,
                    mode="markers",
                    marker={"size": 5, "color": "#1f77b4", "opacity": 0.7},
                    customdata=idx,
                    name="",
                    showlegend=False,
                    hovertemplate=f"run %{{customdata}}<br>{label} = %{{x:.4g}}<br>{key} = %{{y:.4g}}"
                    "<extra></extra>",
                ),
                i + 1,
                j + 1,
            )
            fig.update_xaxes(title_text=label, row=i + 1, col=j + 1)
            if i == 0:
                fig.update_yaxes(title_text=OUTCOMES[key], row=i + 1, col=j + 1, title_font={"size": 10})
    fig.update_layout(height=230 * rows + 60, margin={"t": 30, "b": 40, "l": 60, "r": 20})
    return fig


def build_figures(runs: Any, stats: Any) -> dict[str, Any]:
    """The report's figures: time statistics, convergence histogram, outcome scatter plots."""
    import plotly.graph_objects as go

    conv = np.asarray(runs["t_pos_5pct_s"].values, float) if "t_pos_5pct_s" in runs else np.array([])
    ok = conv[np.isfinite(conv)]
    hist = go.Figure(
        go.Histogram(x=ok, nbinsx=max(5, min(50, 2 * int(np.sqrt(max(ok.size, 1))))), name="runs")
    )
    hist.update_layout(
        height=320,
        xaxis_title="time to position error within 5 % of its initial value, staying [s]",
        yaxis_title="runs",
        title=f"converged {ok.size} of {conv.size} runs",
        margin={"t": 40, "b": 50, "l": 60, "r": 20},
    )
    return {
        "time": _time_figure(stats),
        "convergence": hist,
        "scatter": _scatter_figure(runs, parameters(runs)),
    }


_SCRIPT = """
function showRun(i) {
  const box = document.getElementById('runcmd');
  box.textContent = VIEW_CMD.replace('{run}', i);
  const link = document.getElementById('runlink');
  if (VIEWS[i] !== undefined) { link.href = VIEWS[i]; link.textContent = 'open the view of run ' + i; }
  else { link.removeAttribute('href'); link.textContent = '(view not rendered: run the command)'; }
}
document.getElementById('scatter').on('plotly_click', function (ev) {
  if (ev.points.length) showRun(ev.points[0].customdata);
});
"""


def write_report(
    runs: Any, stats: Any, out: str | Path, campaign: str = "CAMPAIGN", views: dict[int, str] | None = None
) -> Path:
    """Write the report page; `campaign` is the folder named in the view commands."""
    views = views or {}
    figs = build_figures(runs, stats)
    m = runs.attrs.get("manifest", {})
    title = (
        f"{m.get('scenario')}: {runs.sizes['run']} runs (seed {m.get('seed')}, nav {m.get('nav')}, "
        f"filter {m.get('filter')})"
    )
    cmd = f"tse3gnc view {campaign} --run {{run}}"
    rows = []
    idx = np.asarray(runs["run"].values, int)
    outs = [k for k in OUTCOMES if k in runs]
    for n, i in enumerate(idx):
        cells = "".join(f"<td>{view_html.fmt(float(runs[k].values[n]))}</td>" for k in outs)
        link = f"<a href='{html.escape(views[int(i)])}'>view</a>" if int(i) in views else ""
        rows.append(
            f"<tr><td><a href='#runbox' onclick='showRun({int(i)})'>run {int(i)}</a></td>{cells}"
            f"<td><code>{html.escape(cmd.format(run=int(i)))}</code> {link}</td></tr>"
        )
    table = (
        "<table class='sum'><tr><th>run</th>"
        + "".join(f"<th>{html.escape(k)}</th>" for k in outs)
        + "<th>its view</th></tr>"
        + "".join(rows)
        + "</table>"
    )
    body = (
        f"<h1>{html.escape(title)}</h1>"
        "<h2>Consistency and error envelopes over time</h2>" + view_html.figure_div(figs["time"], "time")
        + "<h2>Convergence</h2>" + view_html.figure_div(figs["convergence"], "convergence")
        + "<h2>Outcomes against each dispersed parameter</h2><p class='note'>Hover a point for its run index;"
        " click it for the command that draws its view.</p>"
        + f"<p id='runbox'><code id='runcmd'>{html.escape(cmd.format(run=int(idx[0])))}</code> "
        "<a id='runlink'></a></p>"
        + view_html.figure_div(figs["scatter"], "scatter")
        + "<h2>Runs</h2>" + table
    )  # fmt: skip
    script = (
        view_html.json_script("VIEW_CMD", cmd)
        + view_html.json_script("VIEWS", {str(k): v for k, v in views.items()})
        + _SCRIPT
    )
    return view_html.write_page(Path(out), f"tse3gnc report: {title}", body, script)

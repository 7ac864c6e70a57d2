"""The campaign report: one self-contained HTML page for a Monte Carlo campaign, built from two xarray
Datasets (the campaign store's; tse3gnc.view_campaign makes them from a campaign folder).

``runs``: dimension ``run`` (coordinate: the run index), one row per finished run:

- outcomes, the run summary's scalars (tse3gnc.results.SUMMARY_KEYS; never = NaN): ``t_pos_5pct_s``,
  ``pos_err_late_rms_m``, ``att_err_late_rms_deg``, ``mean_nees``, ``mean_nis``, ``delta_v_mps``, ... (those
  present are plotted, see OUTCOMES);
- dispersed parameters, every variable named ``disp_<name>``: (run,) for a factor (``disp_mass``,
  ``disp_mu``, ...), (run, axis) for a vector draw (``disp_dr``, ``disp_inertia``, ...; plotted as its
  norm, or per axis for factors around 1); those that do not vary are left out.

``stats``: dimension ``time`` (coordinate: t [s]):

- ``nees_mean``, ``nees_lo``, ``nees_hi``, ``nis_mean``, ``nis_lo``, ``nis_hi``: the across-run mean and its
  chi-square acceptance band (optional: absent without a filter);
- ``pos_err``, ``att_err``, ``est_pos_err``, ``est_att_err``: dimensions (quantile, time), quantile
  coordinate (0.05, 0.5, 0.95): the error envelopes;
- attributes ``scenario``, ``seed``, ``nav``, ``runs``, ``nees_dof``, ``nis_dof``, ``band_level``.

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


def parameters(runs: Any) -> dict[str, np.ndarray]:
    """The dispersed parameters that vary across the runs, as label -> (run,) values."""
    out: dict[str, np.ndarray] = {}
    for name in sorted(str(v) for v in runs.data_vars if str(v).startswith("disp_")):
        x = np.asarray(runs[name].values, float)
        base = name[len("disp_") :]
        if x.ndim == 1:
            cols = {base: x}
        elif np.allclose(np.nanmedian(x), 1.0, atol=0.5):  # factors around 1, one per axis
            cols = {f"{base}[{j}]": x[:, j] for j in range(x.shape[1])}
        else:
            cols = {f"|{base}|": np.linalg.norm(x.reshape(len(x), -1), axis=1)}
        for label, v in cols.items():
            if np.isfinite(v).any() and float(np.nanmax(v) - np.nanmin(v)) > 0.0:
                out[label] = v
    return out


def _time_figure(stats: Any) -> Any:
    import plotly.graph_objects as go
    from plotly.subplots import make_subplots

    t = np.asarray(stats["time"].values, float)
    has = [n for n in ("nees", "nis") if f"{n}_mean" in stats]
    env = [k for k in _ENVELOPES if k in stats]
    titles = [
        f"{n.upper()}: mean over runs, {100 * float(stats.attrs.get('band_level', 0.95)):.0f} % band"
        for n in has
    ]
    titles += [_ENVELOPES[k] + ": median, 5-95 %" for k in env]
    rows = (len(titles) + 1) // 2
    fig = make_subplots(rows=rows, cols=2, subplot_titles=titles, vertical_spacing=0.12 / max(rows, 1) * 2)
    pos = 0
    for n in has:
        r, c = pos // 2 + 1, pos % 2 + 1
        dof = stats.attrs.get(f"{n}_dof", "")
        lo, hi, m = (np.asarray(stats[f"{n}_{p}"].values, float) for p in ("lo", "hi", "mean"))
        fig.add_trace(go.Scatter(x=t, y=hi, line={"width": 0}, showlegend=False, hoverinfo="skip"), r, c)
        fig.add_trace(
            go.Scatter(x=t, y=lo, fill="tonexty", fillcolor="rgba(44,160,44,0.3)", line={"width": 0},
                       name=f"{n.upper()} band ({dof} dof)", hoverinfo="skip"), r, c,
        )  # fmt: skip
        fig.add_trace(
            go.Scatter(x=t, y=m, line={"color": "#1f77b4", "width": 1}, name=f"mean {n.upper()}"), r, c
        )
        fig.update_yaxes(type="log", row=r, col=c)
        pos += 1
    for k in env:
        r, c = pos // 2 + 1, pos % 2 + 1
        q = np.maximum(np.asarray(stats[k].values, float), 1e-12)
        fig.add_trace(go.Scatter(x=t, y=q[2], line={"width": 0}, showlegend=False, hoverinfo="skip"), r, c)
        fig.add_trace(
            go.Scatter(x=t, y=q[0], fill="tonexty", fillcolor="rgba(31,119,180,0.3)", line={"width": 0},
                       name="5-95 %", showlegend=pos == len(has), hoverinfo="skip"), r, c,
        )  # fmt: skip
        fig.add_trace(
            go.Scatter(x=t, y=q[1], line={"color": "#1f77b4", "width": 1}, name="median", showlegend=False),
            r,
            c,
        )
        fig.update_yaxes(type="log", row=r, col=c)
        pos += 1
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
    a = stats.attrs
    n_runs = a.get("runs", runs.sizes["run"])
    title = f"{a.get('scenario')}: {n_runs} runs (seed {a.get('seed')}, nav {a.get('nav')})"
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

"""The run view: one self-contained HTML page (Plotly, its JavaScript inline) with the 3-D scene (layers of
tse3gnc.view_scene), a N/B frame toggle, a time slider and play button (Plotly frames), and linked panels
(estimation errors with +-3 sigma, NEES, NIS, control force and moment) with a cursor at the current time.

    write_view(tse3gnc.view_data.load("results/bennu_ukf"), "view.html")

Display decimation (stated in the page): the 3-D paths and panels keep every s-th sample (at most
``max_points``), the animation ``max_frames`` frames evenly spread over the run.
"""

from __future__ import annotations

import html
from pathlib import Path
from typing import Any

import numpy as np

from . import view_html
from .view_data import RunData, frame_indices, stride
from .view_panels import panels_of
from .view_scene import FRAMES, LAYERS, make_context, scene_ranges

__all__ = ["build_figure", "write_view", "DEFAULTS"]

DEFAULTS = {"max_points": 2000, "max_frames": 200}

_FRAME_LABEL = {"N": "inertial frame N (body turns)", "B": "body frame B (body fixed)"}


def build_figure(run: RunData, mesh: Any = None, max_points: int = 2000, max_frames: int = 200) -> Any:
    """The view as a Plotly figure dict (frames as plain dicts: validating 200 frames costs seconds) and a
    dict of what was decimated (see the module doc)."""
    import plotly.graph_objects as go
    from plotly.subplots import make_subplots

    ctx = make_context(run, mesh, max_points)
    d = ctx.d
    t = np.asarray(d["t"], float)
    n = len(t)
    idx = np.arange(0, n, stride(n, max_points))
    if idx[-1] != n - 1:
        idx = np.append(idx, n - 1)
    frames_k = frame_indices(n, max_frames)
    panels = panels_of(ctx, idx)
    rows = 4 if "u" in d else 3
    fig = make_subplots(
        rows=rows,
        cols=2,
        specs=[[{"type": "scene", "colspan": 2}, None]] + [[{}, {}] for _ in range(rows - 1)],
        row_heights=[0.6] + [0.4 / (rows - 1)] * (rows - 1),
        vertical_spacing=0.07,
        horizontal_spacing=0.08,
        subplot_titles=[""] + [p["title"] for p in sorted(panels, key=lambda p: (p["row"], p["col"]))],
    )
    frame_of: list[str | None] = []  # per trace: "N", "B" or None (the panels: always shown)
    dynamic: list[tuple[int, Any, str, int]] = []  # (trace index, layer, frame, its j-th trace)
    k0 = int(frames_k[0])
    for frame in FRAMES:
        for layer in LAYERS:
            if not layer.available(ctx):
                continue
            for tr in layer.static(ctx, frame):
                fig.add_trace(tr, row=1, col=1)
                frame_of.append(frame)
            for j, tr in enumerate(layer.dynamic(ctx, frame, k0)):
                dynamic.append((len(frame_of), layer, frame, j))
                fig.add_trace(tr, row=1, col=1)
                frame_of.append(frame)
    cursors = []
    for p in panels:
        x_full = t if p.get("full_x") else t[idx]
        for name, y, color, dash in p["lines"]:
            x = x_full if len(y) == len(x_full) else t[idx]
            fig.add_trace(
                go.Scattergl(
                    x=x.astype(np.float32),
                    y=np.asarray(y, np.float32),
                    mode="lines",
                    name=name,
                    showlegend=False,
                    line={"color": color, "width": 1.2 if dash == "solid" else 1.0, "dash": dash},
                    hovertemplate=f"{name}: %{{y:.4g}} at t = %{{x:.1f}} s<extra></extra>" if name else None,
                    hoverinfo=None if name else "skip",
                ),
                row=p["row"],
                col=p["col"],
            )
            frame_of.append(None)
        yr = [10 ** p["range"][0], 10 ** p["range"][1]] if p["log"] else p["range"]
        cursors.append((len(frame_of), yr))
        fig.add_trace(
            go.Scatter(
                x=[t[k0], t[k0]],
                y=yr,
                mode="lines",
                line={"color": "#000000", "width": 1},
                showlegend=False,
                hoverinfo="skip",
                name="cursor",
            ),
            row=p["row"],
            col=p["col"],
        )
        frame_of.append(None)
        fig.update_yaxes(type="log" if p["log"] else "linear", range=p["range"], row=p["row"], col=p["col"])
        fig.update_xaxes(range=[t[0], t[-1]], row=p["row"], col=p["col"])
    for r in range(2, rows + 1):
        for c in (1, 2):
            fig.update_xaxes(title_text="t [s]" if r == rows else None, row=r, col=c)

    def coords(k: int) -> list[dict[str, np.ndarray]]:
        """The coordinates of every dynamic trace at sample k (each layer evaluated once)."""
        cache: dict[tuple[int, str], list[Any]] = {}
        out = []
        for _, layer, frame, j in dynamic:
            if (id(layer), frame) not in cache:
                cache[id(layer), frame] = layer.dynamic(ctx, frame, k)
            tr = cache[id(layer), frame][j]
            out.append({a: np.asarray(tr[a], np.float32) for a in "xyz"})
        return out

    per_k = [coords(int(k)) for k in frames_k]
    # Only the coordinates change from frame to frame (the layer contract), and only those that change in
    # some frame are carried (the body's z in N never does).
    varies = [
        [a for a in "xyz" if any(not np.array_equal(c[i][a], per_k[0][i][a]) for c in per_k)]
        for i in range(len(dynamic))
    ]

    def frame_dict(n: int, k: int) -> dict[str, Any]:
        data: list[dict[str, Any]] = []
        for i, (ti, *_) in enumerate(dynamic):
            upd: dict[str, Any] = {"type": fig.data[ti].type}
            upd.update({a: view_html.typed(per_k[n][i][a]) for a in varies[i]})
            data.append(upd)
        for _, yr in cursors:
            data.append({"type": "scatter", "x": [float(t[k])] * 2, "y": yr})
        traces = [ti for ti, *_ in dynamic] + [ti for ti, _ in cursors]
        return {"name": f"{t[k]:.2f}", "data": data, "traces": traces}

    ranges = {f: scene_ranges(ctx, f) for f in FRAMES}
    vis = {f: [fo is None or fo == f for fo in frame_of] for f in FRAMES}
    for i, v in enumerate(vis["N"]):
        fig.data[i].visible = v

    def scene(frame: str) -> dict[str, Any]:
        r = ranges[frame]
        return {f"scene.{a}axis.range": r[a] for a in "xyz"} | {
            f"scene.{a}axis.title.text": f"{a}_{frame} [m]" for a in "xyz"
        }

    steps = [
        {
            "method": "animate",
            "label": f"{t[k]:.0f}",
            "args": [
                [f"{t[k]:.2f}"],
                {
                    "mode": "immediate",
                    "frame": {"duration": 0, "redraw": True},
                    "transition": {"duration": 0},
                },
            ],
        }
        for k in frames_k
    ]
    fig.update_layout(
        height=900 + 200 * (rows - 1),
        margin={"l": 60, "r": 20, "t": 40, "b": 40},
        scene={
            "aspectmode": "cube",
            "camera": {"eye": {"x": 1.35, "y": -1.35, "z": 0.8}},
            "uirevision": "keep",
        },
        legend={
            "x": 0.0,
            "y": 0.97,
            "yanchor": "top",
            "bgcolor": "rgba(255,255,255,0.7)",
            "font": {"size": 11},
        },
        sliders=[
            {
                "active": 0,
                "steps": steps,
                "x": 0.12,
                "len": 0.88,
                "yanchor": "top",
                "currentvalue": {"prefix": "t = ", "suffix": " s"},
                "font": {
                    "color": "rgba(0,0,0,0)"
                },  # 200 tick labels would overlap: the current value shows t
                "tickcolor": "rgba(0,0,0,0)",
                "pad": {"t": 0, "b": 0},
            }
        ],
        updatemenus=[
            {
                "type": "buttons",
                "direction": "left",
                "x": 0.0,
                "yanchor": "top",
                "xanchor": "left",
                "buttons": [
                    {
                        "label": "play",
                        "method": "animate",
                        "args": [
                            None,
                            {
                                "frame": {"duration": 60, "redraw": True},
                                "fromcurrent": True,
                                "transition": {"duration": 0},
                            },
                        ],
                    },
                    {
                        "label": "pause",
                        "method": "animate",
                        "args": [[None], {"mode": "immediate", "frame": {"duration": 0, "redraw": False}}],
                    },
                ],
            },
            {
                "type": "buttons",
                "direction": "left",
                "x": 0.0,
                "xanchor": "left",
                "y": 1.0,
                "yanchor": "top",
                "active": 0,
                "buttons": [
                    {
                        "label": _FRAME_LABEL[f],
                        "method": "update",
                        "args": [{"visible": vis[f]}, scene(f)],
                    }
                    for f in FRAMES
                ],
            },
        ],
    )
    fig.update_layout(scene(FRAMES[0]))
    y0 = fig.layout.scene.domain.y[0]
    fig.update_layout(scene_domain_y=[y0 + 0.05, 1.0])
    fig.layout.sliders[0].y = y0 + 0.045
    fig.layout.updatemenus[0].y = y0 + 0.045
    out = fig.to_dict()
    out["frames"] = [frame_dict(n, int(k)) for n, k in enumerate(frames_k)]
    info = {
        "samples": n,
        "path_stride": int(stride(n, max_points)),
        "path_points": len(ctx.path_idx),
        "panel_stride": int(stride(n, max_points)),
        "frames": len(frames_k),
        "frame_step_s": float(np.median(np.diff(t[frames_k]))) if len(frames_k) > 1 else 0.0,
        "body": ctx.body_label,
        "layers": [layer.name for layer in LAYERS if layer.available(ctx)],
        "trace_frame": frame_of,
    }
    return out, info


def write_view(
    run: RunData,
    out: str | Path,
    mesh: Any = None,
    max_points: int = DEFAULTS["max_points"],
    max_frames: int = DEFAULTS["max_frames"],
) -> Path:
    """Write the view of a run to `out` (one HTML file, no external resources); return the path."""
    fig, info = build_figure(run, mesh, max_points, max_frames)
    s = run.summary
    title = f"{s.get('scenario')} (nav {s.get('nav')}, filter {s.get('filter', 'ukf')}, seed {s.get('seed')})"
    t = run.data["t"]
    every = f"every {info['path_stride']}th sample" if info["path_stride"] > 1 else "every sample"
    note = (
        f"Display decimation: {info['samples']} samples over {t[-1] - t[0]:.0f} s; the 3-D paths and the "
        f"panels keep {every} ({info['path_points']} points, {info['path_stride']}x fewer); the animation "
        f"has {info['frames']} frames, one every {info['frame_step_s']:.2f} s. The 3-sigma ellipsoid is "
        "that of diag P (the run file keeps no correlations). Body: "
        + info["body"]
        + ". Layers: "
        + ", ".join(info["layers"])
        + "."
    )
    if run.missing:
        note += " Not in this run file: " + ", ".join(run.missing) + " (no panel drawn for them)."
    head = view_html.summary_rows(s)
    body = (
        f"<h1>{html.escape(title)}</h1>"
        f"<p class='note' id='decimation'>{html.escape(note)}</p>{head}" + view_html.figure_div(fig, "view")
    )
    out = Path(out)
    view_html.write_page(out, f"tse3gnc view: {title}", body)
    return out

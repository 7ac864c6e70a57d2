"""The 3-D scene of the run view as layers: each draws itself in the inertial frame N and in the body frame
B, with static traces (drawn once) and dynamic ones (redrawn in every animation frame).

A layer is an object with ``name``, ``available(ctx) -> bool``, ``static(ctx, frame) -> list[trace]`` and
``dynamic(ctx, frame, k) -> list[trace]`` (traces as plotly dicts; k a sample index; for every k the same
traces, differing only in their coordinates x, y, z, which are all an animation frame carries).
``LAYERS`` lists them in drawing order. A layer whose data a run lacks (``available`` False) is left out:
an optional layer, such as the camera's field of view and the landmarks seen once runs record them, is one
more class in this list, drawn only for the runs that carry its data.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np

from .view_data import RunData, body_angle, body_shape, rot_z, sigma_ellipsoid, stride

__all__ = ["Context", "LAYERS", "COLORS", "FRAMES", "make_context"]

FRAMES = ("N", "B")

#: Colours of the scene (the browser test looks for them in the screenshot).
COLORS = {
    "body": "#c8a26e",
    "true": "#1f77b4",
    "est": "#ff7f0e",
    "ref": "#222222",
    "sigma": "#9467bd",
    "triad": ("#ff0000", "#00c000", "#0000ff"),
}


@dataclass
class Context:
    """What the layers draw from: the run, the body's rotation, decimation and sizes."""

    run: RunData
    psi: np.ndarray  # body angle at every sample
    path_idx: np.ndarray  # samples kept for the 3-D paths
    vertices: np.ndarray  # body mesh in B
    faces: np.ndarray
    body_label: str
    triad_len: float
    unit_sphere: tuple[np.ndarray, np.ndarray] = field(default=None)  # type: ignore[assignment]

    @property
    def d(self) -> dict[str, Any]:
        return self.run.data

    def pos(self, who: str, frame: str) -> np.ndarray:
        return np.asarray(self.d[f"{who}_r" if frame == "N" else f"{who}_r_body"], float)

    def att(self, who: str, frame: str, k: int) -> np.ndarray:
        """R (S to the frame) of `who` at sample k."""
        R = np.asarray(self.d[f"{who}_R"][k], float)
        return R if frame == "N" else rot_z(self.psi[k]).T @ R


def make_context(run: RunData, mesh: Any = None, max_path_points: int = 2000) -> Context:
    d = run.data
    n = len(d["t"])
    path_idx = np.arange(0, n, stride(n, max_path_points))
    if path_idx[-1] != n - 1:
        path_idx = np.append(path_idx, n - 1)
    V, F, label = body_shape(d["semi_axes"], mesh)
    pts = np.vstack([d["true_r"], d["est_r"], d["ref_r"]])
    extent = max(float(np.max(np.ptp(pts, axis=0))), 2.0 * float(np.max(np.linalg.norm(V, axis=1))))
    from ._core import dynamics as dyn

    S, SF = dyn.ellipsoid_mesh(1.0, 1.0, 1.0, 2)
    return Context(
        run=run,
        psi=body_angle(d),
        path_idx=path_idx,
        vertices=V,
        faces=np.asarray(F),
        body_label=label,
        triad_len=0.08 * extent,
        unit_sphere=(np.asarray(S, float), np.asarray(SF)),
    )


def _f32(x: np.ndarray) -> np.ndarray:
    return np.asarray(x, dtype=np.float32)


# Traces are plain dicts (plotly validates them once, when they enter the figure; frames are not validated).
def _line(p: np.ndarray, name: str, color: str, width: float = 4, dash: str = "solid") -> dict[str, Any]:
    return {
        "type": "scatter3d",
        "x": _f32(p[:, 0]),
        "y": _f32(p[:, 1]),
        "z": _f32(p[:, 2]),
        "mode": "lines",
        "name": name,
        "line": {"color": color, "width": width, "dash": dash},
        "hoverinfo": "name",
    }


def _mesh(
    V: np.ndarray, F: np.ndarray, name: str, color: str, opacity: float = 1.0, **kw: Any
) -> dict[str, Any]:
    return {
        "type": "mesh3d",
        "x": _f32(V[:, 0]),
        "y": _f32(V[:, 1]),
        "z": _f32(V[:, 2]),
        "i": F[:, 0].astype(np.int32),
        "j": F[:, 1].astype(np.int32),
        "k": F[:, 2].astype(np.int32),
        "name": name,
        "color": color,
        "opacity": opacity,
        "hoverinfo": "name",
        "showlegend": True,
        **kw,
    }


class Body:
    """The body's mesh (or ellipsoid): fixed in B, turned by R_NB(t) in N."""

    name = "body"

    def available(self, ctx: Context) -> bool:
        return True

    def static(self, ctx: Context, frame: str) -> list[Any]:
        if frame == "B":
            return [self._trace(ctx, ctx.vertices)]
        return []

    def dynamic(self, ctx: Context, frame: str, k: int) -> list[Any]:
        if frame == "B":
            return []
        return [self._trace(ctx, ctx.vertices @ rot_z(ctx.psi[k]).T)]

    def _trace(self, ctx: Context, V: np.ndarray) -> Any:
        return _mesh(
            V,
            ctx.faces,
            f"body: {ctx.body_label}",
            COLORS["body"],
            flatshading=True,
            lighting={"ambient": 0.85, "diffuse": 0.35, "specular": 0.0, "fresnel": 0.0},
            lightposition={"x": 1e4, "y": -1e4, "z": 2e4},
        )


class Trajectories:
    """True and estimated paths (decimated), drawn once."""

    name = "trajectories"

    def available(self, ctx: Context) -> bool:
        return True

    def static(self, ctx: Context, frame: str) -> list[Any]:
        i = ctx.path_idx
        return [
            _line(ctx.pos("true", frame)[i], "true trajectory", COLORS["true"], 5),
            _line(ctx.pos("est", frame)[i], "estimated trajectory", COLORS["est"], 3),
        ]

    def dynamic(self, ctx: Context, frame: str, k: int) -> list[Any]:
        return []


class Reference:
    """The guidance reference: its path (a hover point fixed in B is a point there, an arc in N; an orbit is a
    path in N) and its point at the current time."""

    name = "reference"

    def available(self, ctx: Context) -> bool:
        return True

    def static(self, ctx: Context, frame: str) -> list[Any]:
        out = []
        if frame == "N" and "orbit_N" in ctx.d:  # the whole desired orbit (in a live run; run.nc has none)
            out.append(_line(np.asarray(ctx.d["orbit_N"]), "desired orbit", "#7f7f7f", 1.5))
        p = ctx.pos("ref", frame)[ctx.path_idx]
        if float(np.max(np.ptp(p, axis=0))) <= 1e-9 * max(1.0, float(np.max(np.abs(p)))):
            return out  # a fixed point: the current-time marker shows it
        mode = str(ctx.d.get("mode", "hover"))
        return out + [_line(p, f"reference path ({mode})", COLORS["ref"], 2, "dash")]

    def dynamic(self, ctx: Context, frame: str, k: int) -> list[Any]:
        p = _f32(ctx.pos("ref", frame)[k])
        mode = str(ctx.d.get("mode", "hover"))
        return [
            {
                "type": "scatter3d",
                "x": p[0:1],
                "y": p[1:2],
                "z": p[2:3],
                "mode": "markers",
                "marker": {"symbol": "x", "size": 5, "color": COLORS["ref"]},
                "name": "hover point" if mode == "hover" else "reference now",
                "hoverinfo": "name",
            }
        ]


class Triad:
    """The spacecraft's body axes (true attitude) at its true position, one trace per axis."""

    name = "triad"

    def available(self, ctx: Context) -> bool:
        return True

    def static(self, ctx: Context, frame: str) -> list[Any]:
        return []

    def dynamic(self, ctx: Context, frame: str, k: int) -> list[Any]:
        r = ctx.pos("true", frame)[k]
        R = ctx.att("true", frame, k)
        out = []
        for j, axis in enumerate("xyz"):
            tip = r + ctx.triad_len * R[:, j]
            out.append(_line(np.stack([r, tip]), f"spacecraft {axis}_S", COLORS["triad"][j], 7))
        return out


class SigmaEllipsoid:
    """The filter's 3-sigma position ellipsoid around the estimate (from diag P, see sigma_ellipsoid)."""

    name = "sigma"

    def available(self, ctx: Context) -> bool:
        return "sigma" in ctx.d and "est_R" in ctx.d

    def static(self, ctx: Context, frame: str) -> list[Any]:
        return []

    def dynamic(self, ctx: Context, frame: str, k: int) -> list[Any]:
        S, F = ctx.unit_sphere
        c = ctx.pos("est", frame)[k]
        P = sigma_ellipsoid(c, ctx.att("est", frame, k), np.asarray(ctx.d["sigma"][k, 3:6]), S)
        return [_mesh(P, F, "3-sigma position (filter)", COLORS["sigma"], 0.35)]


#: Drawing order. An optional layer (e.g. optical navigation) is appended here.
LAYERS: list[Any] = [Body(), Trajectories(), Reference(), SigmaEllipsoid(), Triad()]


def scene_ranges(ctx: Context, frame: str) -> dict[str, list[float]]:
    """A cube holding the body and every path in the frame (aspect ratio 1, fixed while animating)."""
    pts = np.vstack([ctx.pos(w, frame) for w in ("true", "est", "ref")])
    if frame == "N" and "orbit_N" in ctx.d:
        pts = np.vstack([pts, np.asarray(ctx.d["orbit_N"])])
    rb = float(np.max(np.linalg.norm(ctx.vertices, axis=1)))
    lo = np.minimum(pts.min(axis=0), -rb)
    hi = np.maximum(pts.max(axis=0), rb)
    c, h = 0.5 * (lo + hi), 0.55 * float(np.max(hi - lo))
    return {a: [float(c[j] - h), float(c[j] + h)] for j, a in enumerate("xyz")}

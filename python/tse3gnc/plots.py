"""Figures of a run, the ones a reader of the paper expects (Fig. 1-5), plus tracking errors."""

from __future__ import annotations

import functools
import threading
from pathlib import Path
from typing import Any

import numpy as np

from .forked import Pending
from .lie import rotation_angle

__all__ = [
    "FIGURES",
    "draw_all",
    "preload",
    "save_all",
    "trajectory",
    "states",
    "estimation_errors",
    "control",
    "tracking",
    "optical",
]


#: Fixed margins of the two kinds of figure: a layout engine (tight_layout, constrained) renders each figure
#: once more to measure its texts, which cost about a third of the figures' time (docs/benchmarks.md).
_GRID = dict(left=0.075, right=0.985, bottom=0.055, top=0.94, wspace=0.34, hspace=0.12)
_PAIR = dict(left=0.1, right=0.97, bottom=0.09, top=0.93, hspace=0.1)


def _figure(size: tuple[float, float], margins: dict[str, float] | None = None) -> Any:
    """A Figure without pyplot (no global state, no GUI backend; savefig draws it with Agg)."""
    from matplotlib.figure import Figure

    fig = Figure(figsize=size)
    if margins is not None:
        fig.subplots_adjust(**margins)
    return fig


def _ellipsoid(ax: Any, semi_axes: np.ndarray) -> None:
    u, v = np.mgrid[0 : 2 * np.pi : 40j, 0 : np.pi : 20j]
    a, b, c = semi_axes
    ax.plot_surface(
        a * np.cos(u) * np.sin(v),
        b * np.sin(u) * np.sin(v),
        c * np.cos(v),
        color="tan",
        alpha=0.5,
        linewidth=0,
    )


def trajectory(result: Any, path: Path) -> None:
    """Fig. 1/4: the trajectory around the body (its ellipsoid drawn) with the reference."""
    d = result.data
    hover = str(d.get("mode", "hover")) == "hover"
    frame = "B" if hover else "N"
    key = "_r_body" if hover else "_r"
    fig = _figure((7, 6), dict(left=0.0, right=1.0, bottom=0.02, top=0.94))
    ax = fig.add_subplot(projection="3d")
    _ellipsoid(ax, np.asarray(d["semi_axes"]) / 1e3)
    tr, es, rf = d["true" + key] / 1e3, d["est" + key] / 1e3, d["ref" + key] / 1e3
    ax.plot(*tr.T, color="tab:blue", lw=1.2, label="true")
    ax.plot(*es.T, color="k", lw=0.4, alpha=0.5, label="filtered")
    if hover:
        ax.scatter(*rf[-1], color="k", marker="x", s=60, label="hover point")
    else:
        ax.plot(*rf.T, color="k", lw=0.8, ls="--", label="reference")
        if "orbit_N" in d:
            ax.plot(*(d["orbit_N"] / 1e3).T, color="0.4", lw=0.6, label="reference orbit")
    ax.scatter(*tr[0], color="tab:green", s=30, label="start")
    ax.set_xlabel(f"x_{frame} [km]")
    ax.set_ylabel(f"y_{frame} [km]")
    ax.set_zlabel(f"z_{frame} [km]")
    ax.set_box_aspect(np.ptp(np.vstack([tr, rf, np.diag(d["semi_axes"]) / 1e3]), axis=0) + 1e-9)
    ax.set_title(f"{result.summary['scenario']}: trajectory in {frame} (nav = {result.summary['nav']})")
    ax.legend(loc="upper left", fontsize=8)
    _save(fig, path, 120)


def states(result: Any, path: Path) -> None:
    """Fig. 2/4: measured (grey), filtered (black) and true (red) states."""
    d = result.data
    t = d["t"]
    rows = [
        ("Theta [deg]", np.degrees(d["meas_theta"]), np.degrees(d["est_theta"]), np.degrees(d["true_theta"])),
        ("r [km]", d["meas_r"] / 1e3, d["est_r"] / 1e3, d["true_r"] / 1e3),
        (
            "omega [deg/s]",
            np.degrees(d["meas_omega"]),
            np.degrees(d["est_omega"]),
            np.degrees(d["true_omega"]),
        ),
        ("v [m/s]", d["meas_v"], d["est_v"], d["true_v"]),
    ]
    fig = _figure((12, 10), _GRID)
    axes = fig.subplots(4, 3, sharex=True)
    ok = d["meas_ok"].astype(bool)
    for i, (label, m, e, x) in enumerate(rows):
        for j in range(3):
            ax = axes[i, j]
            ax.plot(t[ok], m[ok, j], color="0.7", lw=0.5, label="measured")
            ax.plot(t, e[:, j], color="k", lw=0.8, label="filtered")
            ax.plot(t, x[:, j], color="tab:red", lw=0.8, label="true")
            ax.set_ylabel(f"{label} {'xyz'[j]}")
            lo, hi = np.percentile(np.concatenate([e[:, j], x[:, j]]), [0, 100])
            pad = 0.25 * (hi - lo) + 1e-9
            ax.set_ylim(lo - pad, hi + pad)
    axes[0, 0].legend(fontsize=7)
    for ax in axes[-1]:
        ax.set_xlabel("t [s]")
    fig.suptitle(f"{result.summary['scenario']}: measured, filtered and true states")
    _save(fig, path, 110)


def estimation_errors(result: Any, path: Path) -> None:
    """Fig. 3/5: estimation errors inside +-3 sigma, in the filter's coordinates (where its P lives)."""
    d = result.data
    t, err, sig = d["t"], d.get("err_filter", d["err"]), d["sigma"]
    scale = np.array([np.degrees(1)] * 3 + [1.0] * 3 + [np.degrees(1)] * 3 + [1.0] * 3)
    names = ["Theta [deg]", "rho [m]", "omega [deg/s]", "v [m/s]"]
    fig = _figure((12, 10), _GRID)
    axes = fig.subplots(4, 3, sharex=True)
    for k in range(12):
        ax = axes[k // 3, k % 3]
        ax.fill_between(
            t, -3 * sig[:, k] * scale[k], 3 * sig[:, k] * scale[k], color="tab:blue", alpha=0.2, lw=0
        )
        ax.plot(t, err[:, k] * scale[k], color="k", lw=0.6)
        ax.set_ylabel(f"{names[k // 3]} {'xyz'[k % 3]}")
        lim = 3.5 * np.nanmax(sig[len(t) // 5 :, k] * scale[k]) if len(t) > 5 else None
        if lim and np.isfinite(lim) and lim > 0:
            ax.set_ylim(-lim, lim)
    for ax in axes[-1]:
        ax.set_xlabel("t [s]")
    s = result.summary
    fig.suptitle(
        f"{s['scenario']}: estimation error and +-3 sigma (inside: {s['frac_inside_3sigma']:.3f}, "
        f"mean NIS {s['mean_nis']:.2f})"
        if s["frac_inside_3sigma"] is not None
        else f"{s['scenario']}: estimation error"
    )
    _save(fig, path, 110)


def control(result: Any, path: Path) -> None:
    """Fig. 3/5 (bottom): control force and moment in the spacecraft frame."""
    d = result.data
    t, u = d["t"], d["u"]
    fig = _figure((9, 6), _PAIR)
    a1, a2 = fig.subplots(2, 1, sharex=True)
    for j in range(3):
        a1.plot(t, u[:, 3 + j], lw=0.8, label=f"F_{'xyz'[j]}")
        a2.plot(t, u[:, j], lw=0.8, label=f"M_{'xyz'[j]}")
    a1.set_ylabel("force [N]")
    a2.set_ylabel("moment [N m]")
    a2.set_xlabel("t [s]")
    a1.legend(fontsize=8)
    a2.legend(fontsize=8)
    s = result.summary
    a1.set_title(f"{s['scenario']}: control (peak {s['peak_force_N']:.4g} N, {s['peak_torque_Nm']:.4g} N m)")
    _save(fig, path, 110)


def tracking(result: Any, path: Path) -> None:
    """Tracking errors: distance to the reference and attitude error, log scale."""
    d = result.data
    t = d["t"]
    pos = d["track_dist"] if "track_dist" in d else np.linalg.norm(d["true_r"] - d["ref_r"], axis=1)
    att = np.degrees(rotation_angle(np.einsum("kji,kjl->kil", d["ref_R"], d["true_R"])))
    fig = _figure((9, 6), _PAIR)
    a1, a2 = fig.subplots(2, 1, sharex=True)
    a1.semilogy(t, np.maximum(pos, 1e-6), color="k", lw=0.8)
    a1.axhline(0.05 * pos[0], color="tab:orange", ls="--", lw=0.8, label="5 %")
    a1.axhline(0.01 * pos[0], color="tab:red", ls="--", lw=0.8, label="1 %")
    a1.set_ylabel("distance to reference [m]")
    a1.legend(fontsize=8)
    a2.semilogy(t, np.maximum(att, 1e-8), color="k", lw=0.8)
    a2.axhline(5, color="tab:orange", ls="--", lw=0.8, label="5 deg")
    a2.axhline(1, color="tab:red", ls="--", lw=0.8, label="1 deg")
    a2.set_ylabel("attitude error [deg]")
    a2.set_xlabel("t [s]")
    a2.legend(fontsize=8)
    a1.set_title(f"{result.summary['scenario']}: tracking errors (true state vs reference)")
    _save(fig, path, 110)


def optical(result: Any, path: Path) -> None:
    """Optical navigation: landmarks seen and used per image, the altimeter's returns (a cross where it had
    none), and the gyro bias error with +-3 sigma, against time."""
    d = result.data
    t = d["t"]
    fig = _figure((9, 8), dict(left=0.1, right=0.97, bottom=0.07, top=0.95, hspace=0.1))
    a1, a2, a3 = fig.subplots(3, 1, sharex=True)
    img = np.isfinite(d["landmarks_seen"])
    a1.plot(
        t[img], d["landmarks_seen"][img], ".", ms=3, color="tab:blue", label="seen (visible in the image)"
    )
    a1.plot(t[img], d["landmarks_used"][img], ".", ms=2, color="k", label="used in the update")
    a1.axhline(int(d["max_landmarks_per_image"]), color="0.5", ls="--", lw=0.8, label="maximum per update")
    a1.set_ylabel("landmarks per image")
    a1.legend(fontsize=8)
    rng = d["altimeter_range"]
    ret = np.isfinite(rng)
    a2.plot(t[ret], rng[ret], ".", ms=3, color="tab:green", label="return")
    none = img & ~ret  # the altimeter samples with the camera here (same period in the built-in scenarios)
    if none.any():
        a2.plot(t[none], np.full(none.sum(), np.nanmin(rng) if ret.any() else 0.0), "x", color="tab:red",
                ms=4, label="no return (at an image epoch)")  # fmt: skip
    a2.set_ylabel("altimeter range [m]")
    a2.legend(fontsize=8)
    scale = np.degrees(1.0) * 3600.0  # deg/h
    for j in range(3):
        a3.plot(t, d["bias_err"][:, j] * scale, lw=0.8, label=f"b_{'xyz'[j]} error")
    a3.fill_between(t, -3 * d["bias_sigma"].max(axis=1) * scale, 3 * d["bias_sigma"].max(axis=1) * scale,
                    color="tab:blue", alpha=0.15, lw=0, label="+-3 sigma (largest axis)")  # fmt: skip
    a3.set_ylabel("gyro bias error [deg/h]")
    a3.set_xlabel("t [s]")
    a3.legend(fontsize=8)
    a1.set_title(f"{result.summary['scenario']}: optical navigation (filter {result.summary.get('filter')})")
    _save(fig, path, 110)


def _names(result: Any) -> tuple[str, ...]:
    """The figures of a result: an optical run has no full-state measurement (optical, not states)."""
    opt = "landmarks_seen" in result.data
    return tuple("optical" if (n == "states" and opt) else n for n in FIGURES)


def _save(fig: Any, path: Path, dpi: int) -> None:
    # zlib level 1: the noisy figures compress 4-13 % less, in half the time of the default level 6
    fig.savefig(path, dpi=dpi, pil_kwargs={"compress_level": 1})


#: The figures, the most expensive first (the order the figure processes take them; docs/benchmarks.md).
FIGURES = ("states", "estimation_errors", "tracking", "control", "trajectory")


_PRELOAD: list[threading.Thread] = []


def _import_matplotlib() -> None:
    import matplotlib.backends.backend_agg  # noqa: F401
    import matplotlib.figure  # noqa: F401
    import mpl_toolkits.mplot3d  # noqa: F401


def preload() -> None:
    """Import matplotlib (Figure, Agg, 3-D axes) in a background thread: tse3gnc run starts it before the
    closed loop, which releases the GIL, so that the figure processes fork with it imported (once, not
    once per process); draw_all waits for it (a fork in the middle of an import would break the child)."""
    if not _PRELOAD:
        _PRELOAD.append(threading.Thread(target=_import_matplotlib, daemon=True))
        _PRELOAD[0].start()


def draw_all(result: Any, out: str | Path, workers: int | None = None) -> Pending:
    """Start drawing every figure of `result` into out/<name>.png in `workers` forked processes (default:
    up to 2, none on one core; tse3gnc.forked) while the caller goes on (Result.save writes run.nc
    meanwhile); its wait() finishes and returns {name: (None, wall s, CPU s)}. The figures are the same
    whichever process draws them."""
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    for thread in _PRELOAD:
        thread.join()
    fns = {name: globals()[name] for name in _names(result)}
    return Pending({n: functools.partial(f, result, out / f"{n}.png") for n, f in fns.items()}, workers)


def save_all(result: Any, out: Path, workers: int | None = None) -> list[Path]:
    """Draw every figure of `result` into out (PNG) and return their paths (see draw_all)."""
    draw_all(result, out, workers).wait()
    return [Path(out) / f"{name}.png" for name in _names(result)]

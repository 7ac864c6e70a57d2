"""Figures of a run, the ones a reader of the paper expects (Fig. 1-5), plus tracking errors."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

from .lie import rotation_angle

__all__ = ["save_all", "trajectory", "states", "estimation_errors", "control", "tracking", "optical"]


def _plt() -> Any:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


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
    plt = _plt()
    d = result.data
    hover = str(d.get("mode", "hover")) == "hover"
    frame = "B" if hover else "N"
    key = "_r_body" if hover else "_r"
    fig = plt.figure(figsize=(7, 6))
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
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def states(result: Any, path: Path) -> None:
    """Fig. 2/4: measured (grey), filtered (black) and true (red) states."""
    plt = _plt()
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
    fig, axes = plt.subplots(4, 3, figsize=(12, 10), sharex=True)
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
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def estimation_errors(result: Any, path: Path) -> None:
    """Fig. 3/5: estimation errors inside +-3 sigma, in the filter's coordinates (where its P lives)."""
    plt = _plt()
    d = result.data
    t, err, sig = d["t"], d.get("err_filter", d["err"]), d["sigma"]
    scale = np.array([np.degrees(1)] * 3 + [1.0] * 3 + [np.degrees(1)] * 3 + [1.0] * 3)
    names = ["Theta [deg]", "rho [m]", "omega [deg/s]", "v [m/s]"]
    fig, axes = plt.subplots(4, 3, figsize=(12, 10), sharex=True)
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
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def control(result: Any, path: Path) -> None:
    """Fig. 3/5 (bottom): control force and moment in the spacecraft frame."""
    plt = _plt()
    d = result.data
    t, u = d["t"], d["u"]
    fig, (a1, a2) = plt.subplots(2, 1, figsize=(9, 6), sharex=True)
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
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def tracking(result: Any, path: Path) -> None:
    """Tracking errors: distance to the reference and attitude error, log scale."""
    plt = _plt()
    d = result.data
    t = d["t"]
    pos = d["track_dist"] if "track_dist" in d else np.linalg.norm(d["true_r"] - d["ref_r"], axis=1)
    att = np.degrees(rotation_angle(np.einsum("kji,kjl->kil", d["ref_R"], d["true_R"])))
    fig, (a1, a2) = plt.subplots(2, 1, figsize=(9, 6), sharex=True)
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
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def optical(result: Any, path: Path) -> None:
    """Optical navigation: landmarks seen and used per image, the altimeter's returns (a cross where it had
    none), and the gyro bias error with +-3 sigma, against time."""
    plt = _plt()
    d = result.data
    t = d["t"]
    fig, (a1, a2, a3) = plt.subplots(3, 1, figsize=(9, 8), sharex=True)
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
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def save_all(result: Any, out: Path) -> list[Path]:
    paths = []
    opt = "landmarks_seen" in result.data  # an optical run has no full-state measurement to draw
    for name, fn in (
        ("trajectory.png", trajectory),
        *((("optical.png", optical),) if opt else (("states.png", states),)),
        ("estimation_errors.png", estimation_errors),
        ("control.png", control),
        ("tracking.png", tracking),
    ):
        p = Path(out) / name
        fn(result, p)
        paths.append(p)
    return paths

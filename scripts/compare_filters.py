"""Monte Carlo comparison of the UKF, the Lie-group EKF and the invariant EKF on one TSE(3) model, the
evidence for docs/filter_comparison.md (filters: docs/design.md section 6).

Bennu-like case: the paper's Table 2 tumbling start (2.8 rad/s at ~2.3 km), Bennu's degree-2 field spinning
with the body, 10 Hz pose measurements. Truth: tse3gnc.dynamics.propagate (RKMK4, 4 substeps per 0.1 s)
followed by process noise g exp(eta_g^), V + eta_V with eta ~ N(0, Q), the filters' own noise model, so
that NEES consistency is meaningful; the initial truth is drawn from N(x_hat0, P0). Both filters see the
same truth and measurements in every run; the invariant EKF gets the same P0 in its own coordinates
(T P0 T^T, filter/iekf.hpp) and its NEES is taken in them. Cases:
  - gentle: Q [1e-3 rad, 0.1 m, 1e-3 rad/s, 1e-2 m/s] per step, R [0.02 rad, 5 m, 0.01 rad/s, 0.05 m/s],
    P0 [0.05 rad, 20 m, 0.02 rad/s, 0.1 m/s] (as in the C++ consistency tests);
  - large: R = P0 = Table 2's sensor sigmas for attitude, position and rate [28.65 deg, 100 m, 11.5 deg/s]
    with 1 m/s for velocity, Q as gentle. Table 2's 200 m/s and bennu.toml's process noise (10 m/s per
    0.1 s step) cannot be put in the truth: such a velocity walk takes it into the body or away within
    seconds (its scenario keeps the truth noise-free).
  - large_1Hz: as large, with a measurement every 10th step (1 Hz), so errors grow between updates.
  - fast_1Hz: as large_1Hz with the spacecraft moving at 3 m/s (a flyby) instead of ~5 cm/s: there the
    EKF's body-velocity error and the invariant error nu = dv - v^ Theta differ by ~|v| |Theta|.
  - fast_1Hz_inertial: as fast_1Hz with the initial error drawn in the invariant coordinates (the
    velocity uncertainty independent of the attitude in the inertial frame, as from ground tracking)
    instead of the EKF's (independent in the body frame); the UKF and EKF then get T^-1 P0 T^-T.
  - fast_1Hz_no_vel: as fast_1Hz with no usable velocity sensor (sigma 100 m/s): the velocity is then
    inferred from the position track, in the inertial frame, where the invariant error lives;
    fast_1Hz_no_vel_inertial: the same with the initial error drawn in the invariant coordinates.
With large errors the choice matters at second order (Theta x dv with 28 deg and 1 m/s is ~0.5 m/s), and
each filter is favoured when the initial error is Gaussian in its own coordinates.
Reported per filter: time-averaged run-averaged NEES (12 dof) with its 95 % interval, the fraction of steps
whose run-averaged NEES lies inside it, the RMS errors (attitude, position, rate, velocity) over the second
half of the run, and the Python-side wall time per predict + update.

    PYTHONPATH=python .venv/bin/python scripts/compare_filters.py [--runs 100] [--duration 60]

writes docs/filter_comparison.md (table) and docs/filter_comparison.png (NEES and errors against time).
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path

import numpy as np
from scipy.linalg import expm
from scipy.spatial.transform import Rotation

from tse3gnc import dynamics, filter, gravity, lie

MU = 5.2
SPIN = 2 * np.pi / (4.296 * 3600)
DT = 0.1
# The UKF's default spread alpha = 1e-3 puts its sigma points at alpha sqrt(12) ~ 3.5e-3 sigma: a
# central-difference linearization, which the EKF's analytic Jacobians reproduce. alpha = 1 spreads them to
# sqrt(12) sigma and sees the nonlinearity at that scale.
FILTERS = {
    "UKF (alpha 1e-3)": lambda m, *a: filter.Ukf(m, *a, options=filter.UkfOptions(alpha=1e-3)),
    "UKF (alpha 1)": lambda m, *a: filter.Ukf(m, *a, options=filter.UkfOptions(alpha=1.0)),
    "EKF": filter.Ekf,
    "IEKF": filter.Iekf,
}


def variances(s_th: float, s_r: float, s_w: float, s_v: float) -> np.ndarray:
    return np.repeat(np.array([s_th, s_r, s_w, s_v]) ** 2, 3)


Q_GENTLE = variances(1e-3, 0.1, 1e-3, 1e-2)


def large(sigma_v_sensor: float = 1.0, **extra: object) -> dict[str, object]:
    """Table 2's sensor sigmas for attitude, position and rate, 1 m/s initial velocity sigma; Q gentle."""
    return dict(
        Q=Q_GENTLE,
        R=variances(np.radians(28.65), 100.0, np.radians(11.5), sigma_v_sensor),
        P0=variances(np.radians(28.65), 100.0, np.radians(11.5), 1.0),
        **extra,
    )


CASES = {
    "gentle": dict(Q=Q_GENTLE, R=variances(0.02, 5.0, 0.01, 0.05), P0=variances(0.05, 20.0, 0.02, 0.1)),
    "large": large(),
    "large_1Hz": large(every=10),
    "fast_1Hz": large(every=10, speed=3.0),
    "fast_1Hz_inertial": large(every=10, speed=3.0, draw="invariant"),
    "fast_1Hz_no_vel": large(100.0, every=10, speed=3.0),
    "fast_1Hz_no_vel_inertial": large(100.0, every=10, speed=3.0, draw="invariant"),
}


def x0(speed: float | None = None) -> tuple[np.ndarray, ...]:
    """Table 2's start; speed (m/s) rescales the velocity (None: the circular speed's scale, ~5 cm/s)."""
    R = Rotation.from_rotvec(np.radians([-30.0, -25.0, 18.0])).as_matrix()
    r = np.array([1600.0, -1300.0, -1000.0])
    d = np.array([0.3, 1.0, 0.1])
    v = R.T @ (np.sqrt(MU / np.linalg.norm(r)) * d if speed is None else speed * d / np.linalg.norm(d))
    return (R, r, np.radians([115.0, 60.0, 96.0]), v)


def retract(x: tuple[np.ndarray, ...], xi: np.ndarray) -> tuple[np.ndarray, ...]:
    R, r, w, v = x
    T = lie.se3_exp(xi[:6])
    return (R @ T[:3, :3], r + R @ T[:3, 3], w + xi[6:9], v + xi[9:])


def lift(xh: tuple[np.ndarray, ...], x: tuple[np.ndarray, ...]) -> np.ndarray:
    T = np.eye(4)
    T[:3, :3], T[:3, 3] = xh[0].T @ x[0], xh[0].T @ (x[1] - xh[1])
    return np.concatenate([lie.se3_log(T), x[2] - xh[2], x[3] - xh[3]])


def se23_retract(x: tuple[np.ndarray, ...], xi: np.ndarray) -> tuple[np.ndarray, ...]:
    """X exp(xi^) on the extended pose X = (R, r, R v) (filter/iekf.hpp), by the 5 x 5 matrix exponential."""
    A = np.zeros((5, 5))
    A[:3, :3] = lie.hat(xi[:3])
    A[:3, 3], A[:3, 4] = xi[3:6], xi[9:12]
    X = np.eye(5)
    X[:3, :3], X[:3, 3], X[:3, 4] = x[0], x[1], x[0] @ x[3]
    Y = X @ expm(A)
    return (Y[:3, :3], Y[:3, 3], x[2] + xi[6:9], Y[:3, :3].T @ Y[:3, 4])


def ekf_to_invariant(v: np.ndarray) -> np.ndarray:
    """T(x_hat): the invariant error is T times the EKF error to first order (filter/iekf.hpp)."""
    T = np.eye(12)
    T[9:12, 0:3] = -lie.hat(v)
    return T


def run_case(
    case: dict[str, np.ndarray], runs: int, steps: int, seed: int
) -> dict[str, dict[str, np.ndarray]]:
    body = dynamics.RigidBody(60.0, np.array([4.97, 6.16, 8.37]))
    field = gravity.Degree2(MU, -0.0279809, 0.0051688, 282.5)
    Lq, Lr, Lp = (np.sqrt(np.asarray(case[k])) for k in ("Q", "R", "P0"))
    every = int(case.get("every", 1))  # type: ignore[call-overload]
    rng = np.random.default_rng(seed)
    out = {
        n: dict(nees=np.zeros((runs, steps)), err=np.zeros((runs, steps, 4)), cost=[], bad=0) for n in FILTERS
    }
    xh0 = x0(case.get("speed"))  # type: ignore[arg-type]
    invariant_draw = case.get("draw") == "invariant"
    T0 = ekf_to_invariant(xh0[3])
    if invariant_draw:  # P0 is diagonal in the invariant coordinates; the others get T^-1 P0 T^-T
        Ti = np.linalg.inv(T0)
        P0 = {n: case["P0"] if n == "IEKF" else Ti @ np.diag(case["P0"]) @ Ti.T for n in FILTERS}
    else:
        P0 = {n: T0 @ np.diag(case["P0"]) @ T0.T if n == "IEKF" else case["P0"] for n in FILTERS}
    for k in range(runs):
        d0 = Lp * rng.normal(size=12)
        xt = se23_retract(xh0, d0) if invariant_draw else retract(xh0, d0)
        model = filter.Tse3Model(body, field, SPIN)
        fs = {n: cls(model, xh0, P0[n], case["Q"], case["R"]) for n, cls in FILTERS.items()}
        for i in range(steps):
            tr = dynamics.propagate(body, field, SPIN, *xt, DT, 1, method="rkmk4", substeps=4, t0=i * DT)
            xt = retract((tr.R[-1], tr.r[-1], tr.omega[-1], tr.v[-1]), Lq * rng.normal(size=12))
            z = filter.measure(xt, "pose", noise=Lr * rng.normal(size=12))
            for n, f in fs.items():
                t0 = time.perf_counter()
                s1 = f.predict(np.zeros(6), DT)
                s2 = f.update(z).status if (i + 1) % every == 0 else "ok"
                out[n]["cost"].append(time.perf_counter() - t0)
                out[n]["bad"] += (s1 != "ok") + (s2 != "ok")
                out[n]["nees"][k, i] = f.nees(xt)
                e = lift(f.state, xt)
                out[n]["err"][k, i] = [np.linalg.norm(e[a : a + 3]) for a in (0, 3, 6, 9)]
    return out


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--runs", type=int, default=100)
    ap.add_argument("--duration", type=float, default=60.0)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--out", type=Path, default=Path("docs"))
    a = ap.parse_args()
    steps = int(round(a.duration / DT))
    lo, hi = filter.chi2_interval(12, a.runs)
    t = DT * np.arange(1, steps + 1)
    results = {}
    for name, case in CASES.items():
        t0 = time.perf_counter()
        results[name] = run_case(case, a.runs, steps, a.seed)
        print(f"{name}: {time.perf_counter() - t0:.1f} s")

    rows = [
        "| case | filter | time-avg NEES | steps inside 95 % | RMS att. (deg) | RMS pos. (m)"
        " | RMS rate (deg/s) | RMS vel. (m/s) | Python us/step (pred.+upd.) | non-ok |",
        "|---|---|---|---|---|---|---|---|---|---|",
    ]
    half = steps // 2
    for name, res in results.items():
        for n, r in res.items():
            avg = r["nees"].mean(axis=0)
            inside = np.mean((avg >= lo) & (avg <= hi))
            rms = np.sqrt((r["err"][:, half:] ** 2).mean(axis=(0, 1)))
            rms[[0, 2]] = np.degrees(rms[[0, 2]])
            us = 1e6 * np.median(r["cost"])
            rows.append(
                f"| {name} | {n} | {avg.mean():.2f} | {100 * inside:.0f} % | {rms[0]:.3g} | {rms[1]:.3g} | "
                f"{rms[2]:.3g} | {rms[3]:.3g} | {us:.0f} | {r['bad']} |"
            )
    table = "\n".join(rows)
    print(table)
    a.out.mkdir(parents=True, exist_ok=True)
    md = a.out / "filter_comparison.md"
    # The hand-written findings (from "## Findings" on) survive a rerun; the measured part is regenerated.
    findings = ""
    if md.exists() and "\n## Findings" in md.read_text():
        findings = "\n## Findings" + md.read_text().split("\n## Findings", 1)[1]
    md.write_text(
        "# UKF, Lie-group EKF and invariant EKF on the TSE(3) model\n\n"
        f"`scripts/compare_filters.py --runs {a.runs} --duration {a.duration:g}` (seed {a.seed}): Bennu"
        " degree-2, Table 2 tumbling start (fast_*: moving at 3 m/s), 10 Hz steps, pose measurements at"
        " 10 Hz (1 Hz: the _1Hz cases), truth process noise = Q. NEES 12 dof,"
        f" run-averaged; 95 % interval for the average of {a.runs} runs [{lo:.2f}, {hi:.2f}]. RMS errors over"
        " the second half of the run, in common coordinates (the EKF's: attitude, position, rate, body"
        " velocity); each filter's NEES in its own. Cost: median Python wall time per step (predict, plus"
        " update when there is a measurement; binding overhead included; C++ cost: cpp/bench/bench_ekf.cpp)."
        " The cases are described in the script's docstring.\n\n" + table + "\n" + findings
    )

    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(len(CASES), 3, figsize=(14, 3.6 * len(CASES)), squeeze=False)
    for row, (name, res) in enumerate(results.items()):
        for n, r in res.items():
            ax[row, 0].semilogy(t, r["nees"].mean(axis=0), label=n)
            ax[row, 1].semilogy(t, np.degrees(np.sqrt((r["err"][:, :, 0] ** 2).mean(axis=0))), label=n)
            ax[row, 2].semilogy(t, np.sqrt((r["err"][:, :, 1] ** 2).mean(axis=0)), label=n)
        ax[row, 0].axhspan(lo, hi, color="0.85", label="95 % interval")
        ax[row, 0].set_ylabel(f"{name}: run-averaged NEES")
        ax[row, 1].set_ylabel("RMS attitude error (deg)")
        ax[row, 2].set_ylabel("RMS position error (m)")
        for c in range(3):
            ax[row, c].set_xlabel("t (s)")
            ax[row, c].legend()
            ax[row, c].grid(True, which="both", alpha=0.3)
    fig.suptitle(f"UKF, EKF and IEKF on TSE(3), Bennu tumble, {a.runs} runs, truth noise = Q")
    fig.tight_layout(rect=(0, 0, 1, 0.985))  # room for the title
    fig.savefig(a.out / "filter_comparison.png", dpi=100)
    print(f"wrote {a.out / 'filter_comparison.md'} and {a.out / 'filter_comparison.png'}")


if __name__ == "__main__":
    main()

"""The README's "Optical navigation from the scenario" figures (issue 15), from bennu_optical.toml through the
Python path (tse3gnc.run: the whole loop in C++ per run). Run under nice; prints one line per case.

    python scripts/optical_results.py mc [runs] [duration]       # errors, NEES band, NIS per sensor
    python scripts/optical_results.py sweep [runs] [duration] [rows]  # pixel noise, landmarks, altitude
    python scripts/optical_results.py compare [runs] [duration]  # optical vs full state (paper, realistic)
    python scripts/optical_results.py sunset [runs]              # the Sun behind the body, 90 to 150 s

Seeds: run i has seed 1000 + i. Statistics: second half of each run (RMS over runs and samples, per axis),
NEES and NIS over the samples after 20 s; the chi-square 95 % band of the across-run mean from
tse3gnc.filter.chi2_interval.
"""

from __future__ import annotations

import copy
import resource
import sys
import time

import numpy as np

from tse3gnc import Scenario, run
from tse3gnc._core import sensors
from tse3gnc.filter import chi2_interval
from tse3gnc.optical import nav_field
from tse3gnc.run import closed_loop

SENSORS = ("gyro", "tracker", "altimeter", "camera")
OPTICAL = Scenario.load("bennu_optical")


def cpu() -> float:
    r = resource.getrusage(resource.RUSAGE_SELF)
    return r.ru_utime + r.ru_stime


def full_state(s: Scenario, seed: int) -> dict:
    """The full-state run of the same file (no [optical]) with the optical run's filter field (degree 2)."""
    cfg = s.sim_config(seed=seed)
    cfg.field = nav_field(OPTICAL.tables)
    return closed_loop(cfg)


def stats(s: Scenario, runs: int, nav: str | None = None) -> dict:
    acc: dict = {k: [] for k in ("r", "v", "th", "b", "hover", "nees", "sr")}
    nis = {k: [0.0, 0.0] for k in SENSORS}
    nees_runs, seen = [], []
    for i in range(runs):
        d = run(s, seed=1000 + i, nav=nav).data if s.optical is not None else full_state(s, 1000 + i)
        t = d["t"]
        late, after = t >= 0.5 * t[-1], t >= 20.0
        acc["r"].append(np.sum((d["est_r"] - d["true_r"])[late] ** 2, 1))
        vN = np.einsum("kij,kj->ki", d["true_R"], d["true_v"]) - np.einsum(
            "kij,kj->ki", d["est_R"], d["est_v"]
        )
        acc["v"].append(np.sum(vN[late] ** 2, 1))
        acc["th"].append(np.sum(d["err"][late, 0:3] ** 2, 1))
        acc["sr"].append(np.sum(d["sigma"][late, 3:6] ** 2, 1))
        acc["hover"].append(d["track_dist"][late] ** 2)
        if "bias_err" in d:
            acc["b"].append(np.sum(d["bias_err"][late] ** 2, 1))
            seen.append(np.nanmean(d["landmarks_seen"]))
            for k in SENSORS:
                ok = np.isfinite(d[f"nis_{k}"]) & after
                nis[k][0] += d[f"nis_{k}"][ok].sum()
                nis[k][1] += d[f"dof_{k}"][ok].sum()
        nees_runs.append(d["nees"][after])
    out = {
        k: float(np.sqrt(np.mean(np.concatenate(v)) / (1 if k == "hover" else 3)))
        for k, v in acc.items()
        if v
    }
    nees = np.vstack(nees_runs)  # (runs, K)
    dof = 15 if "bias_err" in d else 12
    mean_t = nees.mean(axis=0)
    lo, hi = chi2_interval(dof, runs, 0.95)
    out["nees_mean"] = float(nees.mean())
    out["nees_inside"] = float(np.mean((mean_t >= lo) & (mean_t <= hi)))
    out["nees_band"] = (float(lo), float(hi))
    out["nis_per_dof"] = {k: v[0] / v[1] for k, v in nis.items() if v[1] > 0}
    out["nis_dof_total"] = {k: v[1] for k, v in nis.items() if v[1] > 0}
    out["seen"] = float(np.mean(seen)) if seen else None
    return out


def line(label: str, st: dict, c0: float, runs: int) -> None:
    nis = ", ".join(f"{k} {v:.3f}" for k, v in st.get("nis_per_dof", {}).items())
    print(
        f"{label}: runs {runs}, position RMS {st['r']:.4g} m (sigma {st['sr']:.4g}), "
        f"velocity {st['v']:.3g} m/s, attitude {st['th']:.3g} rad, "
        f"bias {st.get('b', float('nan')):.3g} rad/s, hover {st['hover']:.4g} m, "
        f"NEES {st['nees_mean']:.2f} (band {st['nees_band'][0]:.2f}-{st['nees_band'][1]:.2f}, "
        f"{100 * st['nees_inside']:.0f} % of epochs inside), NIS/dof {nis}, landmarks seen {st['seen']}, "
        f"CPU {cpu() - c0:.1f} s",
        flush=True,
    )


def at_altitude(s: Scenario, h: float) -> Scenario:
    """bennu_optical moved to altitude h along its ray (the start and the hover point, at rest in B)."""
    r0 = np.asarray(s.initial.r_m)
    u = r0 / np.linalg.norm(r0)
    shape = sensors.Shape.from_file(s.source.rsplit("/", 1)[0] + "/data/bennu_v20_spc_5000f.obj")
    t, _ = shape.first_hit(u * 1e4, -u, 0.0, 1e5)
    r = u * (1e4 - float(t) + h)
    v = np.cross([0.0, 0.0, s.body.spin_rate_rps], r)
    return s.with_overrides(
        initial={"r_m": r.tolist(), "v_mps": v.tolist()}, guidance={"point_m": r.tolist()}
    )


def main() -> None:
    what = sys.argv[1]
    runs = int(sys.argv[2]) if len(sys.argv) > 2 else 100
    dur = float(sys.argv[3]) if len(sys.argv) > 3 else 120.0
    base = Scenario.load("bennu_optical").with_overrides(top={"duration_s": dur})
    c0 = cpu()
    t0 = time.time()
    if what == "mc":
        line(f"MC bennu_optical {dur:.0f} s", stats(base, runs), c0, runs)
    elif what == "sweep":
        cases = [(f"{p} px", base.with_overrides(optical={"camera_sigma_px": p})) for p in (0.25, 0.5, 1.0, 2.0)]
        cases += [
            (f"{n} landmarks", base.with_overrides(optical={"landmark_count": n})) for n in (50, 150, 1500)
        ]
        cases += [(f"{h:.0f} m", at_altitude(base, h)) for h in (250.0, 500.0, 2000.0)]
        only = sys.argv[4:]  # optional: the labels of the rows to run ("1 px", "250 m")
        for label, s in cases:
            if only and label not in only:
                continue
            c1 = cpu()
            line(f"SWEEP {label}", stats(s, runs), c1, runs)
    elif what == "compare":
        raw = copy.deepcopy(base.raw)
        del raw["optical"]
        full = Scenario.from_dict(raw, source=base.source)  # the same file, full-state sensor
        paper = full.with_overrides(
            sensors={
                "sigma_theta_deg": 28.65,
                "sigma_r_m": 100.0,
                "sigma_omega_dps": 11.5,
                "sigma_v_mps": 200.0,
            }
        )
        for label, s in (
            ("optical (EKF)", base),
            ("full state, bennu_realistic sigmas (UKF)", full.with_overrides(filter={"type": "ukf"})),
            ("full state, paper sigmas (UKF)", paper.with_overrides(filter={"type": "ukf"})),
        ):
            c1 = cpu()
            line(f"COMPARE {label}", stats(s, runs), c1, runs)
    elif what == "sunset":
        s = base.with_overrides(
            top={"duration_s": 240.0}, optical={"sunset_start_s": 90.0, "sunset_end_s": 150.0}
        )
        sig, nees, seen = [], [], []
        for i in range(runs):
            d = run(s, seed=1000 + i).data
            sig.append(np.sqrt(np.sum(d["sigma"][:, 3:6] ** 2, 1) / 3))
            nees.append(d["nees"])
            seen.append(d["landmarks_seen"])
        t = d["t"]
        sig, nees, seen = np.vstack(sig), np.vstack(nees), np.vstack(seen)
        lo, hi = chi2_interval(15, runs, 0.95)
        dark, after = (t >= 90) & (t < 150), t >= 150
        m = nees.mean(axis=0)
        at = {x: float(sig[:, np.searchsorted(t, x)].mean()) for x in (89.9, 149.9, 160.0, 239.9)}
        sig_at = ", ".join(f"{k:g} s {v:.4g} m" for k, v in at.items())

        def inside(mask: np.ndarray) -> float:
            return 100 * float(np.mean((m[mask] >= lo) & (m[mask] <= hi)))

        print(
            f"SUNSET runs {runs}: position sigma (per axis) {sig_at}; NEES dark {nees[:, dark].mean():.2f}, "
            f"after {nees[:, after].mean():.2f}, run {nees[:, t >= 20].mean():.2f} (band {lo:.2f}-{hi:.2f}; "
            f"epochs inside: dark {inside(dark):.0f} %, after {inside(after):.0f} %); images with a lit "
            f"landmark in the dark: {int(np.nansum(seen[:, dark] > 0))}; CPU {cpu() - c0:.1f} s",
            flush=True,
        )
    print(f"wall {time.time() - t0:.0f} s", flush=True)


if __name__ == "__main__":
    main()

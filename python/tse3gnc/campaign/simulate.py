"""One dispersed closed-loop run of a campaign, and a batch of runs reduced on the worker (Dask's task).

A run gives three things: its scalar row (the summary of tse3gnc.results.summarize flattened to numbers,
the timings and the dispersed values), its series on the campaign's time grid, and, through a batch, its
share of the mergeable statistics (moments.Moments). What a batch sends back to the client is the scalar
rows, the series the retention policy keeps, and one Moments for all its runs.
"""

from __future__ import annotations

import math
import time
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from .. import dispersions
from ..config import nav_name
from ..optical import Setup, run_summary
from ..results import STATS_AFTER_S, rotation_angle, summarize
from ..run import closed_loop, sim_config
from ..scenario import Scenario
from ..schema import SCHEMA
from .moments import Moments
from .seeds import run_seed

__all__ = [
    "SERIES", "VECTORS", "SCALARS", "BOOKKEEPING", "Grid", "resolve_nav", "run_config", "closed_loop",
    "simulate", "run_batch", "BatchResult",
]  # fmt: skip

#: Per-time-step series of a run: (K,) each, and (K, 12) for the estimation error and the filter sigma.
SERIES = ("pos_err", "att_err", "est_pos_err", "est_att_err", "nees", "nis", "force", "torque")
VECTORS = ("err", "sigma")
#: Scalar summary keys kept per run (None becomes NaN), est_rms flattened to est_rms_<component>.
SCALARS = (
    "pos_err0_m", "t_pos_5pct_s", "t_pos_1pct_s", "t_att_5deg_s", "t_att_1deg_s", "pos_err_late_rms_m",
    "att_err_late_rms_deg", "frac_inside_3sigma", "mean_nis", "mean_nees", "peak_force_N", "peak_torque_Nm",
    "delta_v_mps", "t_collision_s", "min_surface_level", "updates_gated", "meas_dropped", "meas_repeated",
    "stale_rejected", "gate_recoveries",
)  # fmt: skip
EST_RMS = ("theta_deg", "r_m", "omega_dps", "v_mps")
#: The optical runs' per-run scalars (tse3gnc.optical.run_summary), besides nis_per_dof_<sensor>.
OPTICAL_SCALARS = ("landmarks_seen_mean", "landmarks_used_mean", "altimeter_returns", "bias_err_rms_rps")
OPTICAL_NIS = tuple(f"nis_per_dof_{s}" for s in ("gyro", "tracker", "altimeter", "camera"))
#: What the store keeps of each run's series: the choices of the schema's [dispersions] retention key.
RETENTION = next(k.choices for k in SCHEMA["dispersions"] if k.name == "retention")
#: The other per-run variables that are neither outcomes nor dispersed values (store_s: added by the store).
BOOKKEEPING = (
    "run", "sim_seed", "completed", "collided", "nis_dof", "nees_dof", "samples", "setup_s", "loop_s",
    "post_s", "worker_s", "store_s", "loop_cpu_s", "cpu_s",
)  # fmt: skip


@dataclass(frozen=True)
class Grid:
    """The campaign's time grid (from the nominal scenario) and what the store keeps of it."""

    K: int
    dt: float
    retention: str
    decimate: int = 10

    @classmethod
    def of(cls, scenario: Scenario, retention: str | None = None, decimate: int = 10) -> Grid:
        top = scenario.top
        k = int(round(top.duration_s / top.filter_dt_s)) + 1
        ret = retention or str(scenario.dispersions.retention)  # the schema's default: "decimated"
        if ret not in RETENTION:
            raise ValueError(f"argument 'retention' must be one of {', '.join(RETENTION)}, got {ret!r}")
        return cls(K=k, dt=float(top.filter_dt_s), retention=ret, decimate=int(decimate))

    @property
    def time(self) -> np.ndarray:
        return np.arange(self.K) * self.dt

    @property
    def kept(self) -> slice | None:
        """The samples the store keeps per run (None: none)."""
        return {"summary": None, "decimated": slice(None, None, self.decimate), "full": slice(None)}[
            self.retention
        ]

    def moments(self) -> Moments:
        fields = {k: (self.K,) for k in SERIES} | {k: (self.K, 12) for k in VECTORS}
        return Moments(fields, extrema=SERIES)


def resolve_nav(scenario: Scenario, nav: str | None) -> str:
    """The campaign's nav mode, canonical ("estimate" or "truth"): the argument ("ukf" is accepted, the
    former name of "estimate") or the scenario's [filter] nav."""
    if nav is not None and nav not in ("estimate", "ukf", "truth"):
        raise ValueError(f"argument 'nav' must be 'estimate' (or 'ukf') or 'truth', got {nav!r}")
    return nav_name(nav or scenario.filter.nav)


def _num(x: Any) -> float:
    return math.nan if x is None else float(x)


def run_config(
    scenario: Scenario,
    seed: int,
    index: int,
    nav: str | None = None,
    paths: list[dispersions.Entry] | None = None,
) -> tuple[Any, dispersions.Draw, int]:
    """(closed-loop config, dispersion draw, simulation seed) of run `index` with master seed `seed`."""
    if paths is None:
        paths = dispersions.entries(scenario)
    sim_seed, rng = run_seed(seed, index)
    d = dispersions.draw(scenario.config["dispersions"], rng, paths)
    dispersed = dispersions.apply_paths(scenario, d["paths"])
    built = sim_config(dispersed, seed=sim_seed, nav=resolve_nav(scenario, nav))
    if isinstance(built, Setup):  # optical navigation: the truth-only draws apply to its closed loop
        return Setup(dispersions.apply(built.config, d), built.optical), d, sim_seed
    return dispersions.apply(built, d), d, sim_seed


def simulate(
    scenario: Scenario,
    seed: int,
    index: int,
    nav: str | None = None,
    paths: list[dispersions.Entry] | None = None,
) -> tuple[dict[str, Any], dict[str, np.ndarray]]:
    """Run `index` of the campaign with master seed `seed`: (scalar row, series). Deterministic in
    (scenario, seed, index, nav). paths: the scenario's path dispersions (default: parsed from it; a
    campaign passes the list dispersions.check gave once)."""
    t0, c0 = time.perf_counter(), time.thread_time()
    if paths is None:
        paths = dispersions.entries(scenario)
    nav = resolve_nav(scenario, nav)
    cfg, d, sim_seed = run_config(scenario, seed, index, nav, paths)
    t1, c1 = time.perf_counter(), time.thread_time()
    data = closed_loop(cfg)
    c2 = time.thread_time()
    s = summarize(data, scenario.name, sim_seed, nav)
    err = np.asarray(data["err"], dtype=float)
    u = np.asarray(data["u"], dtype=float)
    series = {
        "pos_err": np.linalg.norm(data["true_r"] - data["ref_r"], axis=1),
        "att_err": np.degrees(rotation_angle(np.einsum("kji,kjl->kil", data["ref_R"], data["true_R"]))),
        "est_pos_err": np.linalg.norm(data["est_r"] - data["true_r"], axis=1),
        "est_att_err": np.degrees(np.linalg.norm(err[:, 0:3], axis=1)),
        "nees": np.asarray(data["nees"], dtype=float),
        "nis": np.asarray(data["nis"], dtype=float),
        "force": np.linalg.norm(u[:, 3:6], axis=1),
        "torque": np.linalg.norm(u[:, 0:3], axis=1),
        "err": err,
        "sigma": np.asarray(data["sigma"], dtype=float),
    }
    row: dict[str, Any] = {"run": int(index), "sim_seed": int(sim_seed)}
    row.update({k: _num(s.get(k)) for k in SCALARS})
    row.update({f"est_rms_{k}": float(s["est_rms"][k]) for k in EST_RMS})
    row["completed"] = str(s["termination"]) == "completed"
    row["collided"] = bool(s["collided"])
    if isinstance(cfg, Setup):  # "nis" is the gyro's; each sensor's NIS per dof is a per-run scalar
        row["nis_dof"], row["nees_dof"] = 3, 15
        opt = run_summary(data, min(STATS_AFTER_S, 0.5 * float(data["t"][-1])))
        row.update({f"nis_per_dof_{k}": _num(v) for k, v in opt["nis_per_dof"].items()})
        row.update({k: _num(opt[k]) for k in OPTICAL_SCALARS})
    else:
        row["nis_dof"], row["nees_dof"] = len(np.atleast_1d(cfg.R_sigma)), 12
    row["samples"] = len(data["t"])
    for name, var in dispersions.FIXED.values():
        row[var] = np.asarray(d[name], dtype=float)
    for e in paths:
        v = d["paths"][e.path]
        numeric = e.kind != "choice" or all(isinstance(c, int | float) for c in e.params)
        row[e.variable if numeric else f"{e.variable}_choice"] = (
            np.asarray(v, dtype=float) if numeric else e.params.index(v)
        )
    row["loop_s"] = float(data["wall_s"])  # the C++ loop alone
    row["setup_s"] = t1 - t0  # seeding, dispersion draw, configuration
    # Python: the loop's construction and record (results(), postprocess), the summary and the series
    row["post_s"] = time.perf_counter() - t1 - row["loop_s"]
    row["worker_s"] = time.perf_counter() - t0
    # CPU seconds of this thread (the C++ loop runs in it, without the GIL): unlike the wall times above,
    # they do not grow when other processes share the cores
    row["loop_cpu_s"] = c2 - c1
    row["cpu_s"] = time.thread_time() - c0
    return row, series


@dataclass
class BatchResult:
    """What a task sends back: rows (one per finished run), kept series, their Moments, failed runs."""

    rows: list[dict[str, Any]] = field(default_factory=list)
    series: dict[str, list[np.ndarray]] = field(default_factory=dict)
    moments: dict[str, np.ndarray] | None = None
    failed: dict[int, str] = field(default_factory=dict)

    @classmethod
    def concat(cls, parts: list[BatchResult]) -> BatchResult:
        """The batches as one (their Moments are not combined: the caller merges those)."""
        out = cls(series={k: [] for k in parts[0].series})
        for p in parts:
            out.rows += p.rows
            out.failed.update(p.failed)
            for k, v in p.series.items():
                out.series[k] += v
        return out


def run_batch(
    scenario: Scenario,
    seed: int,
    indices: Sequence[int],
    nav: str | None,
    grid: Grid,
    paths: list[dispersions.Entry] | None = None,
) -> BatchResult:
    """A Dask task: several runs reduced on the worker; a run that raises comes back as its error text
    (retrying cannot fix it)."""
    out = BatchResult(series={k: [] for k in (*SERIES, *VECTORS)})
    mom = grid.moments()
    kept = grid.kept
    for i in indices:
        try:
            row, series = simulate(scenario, seed, int(i), nav, paths)
        except Exception as exc:  # noqa: BLE001 - reported per run, the others go on
            out.failed[int(i)] = f"{type(exc).__name__}: {exc}"
            continue
        t0, c0 = time.perf_counter(), time.thread_time()
        if len(series["nees"]) > grid.K:
            raise ValueError(f"run {i}: {len(series['nees'])} samples, more than the grid's {grid.K}")
        for k, v in series.items():
            mom.add(k, v)
            if kept is not None:
                full = np.full((grid.K, *v.shape[1:]), np.nan, dtype=np.float32)
                full[: len(v)] = v
                out.series[k].append(full[kept])
        dt = time.perf_counter() - t0
        row["post_s"] += dt
        row["worker_s"] += dt
        row["cpu_s"] += time.thread_time() - c0
        out.rows.append(row)
    out.moments = mom.to_arrays()
    return out

"""Monte Carlo campaigns on Dask distributed: dispersed closed-loop runs, resumable, with consistency stats.

A campaign is a folder::

    manifest.json          scenario, master seed, nav, hash of the scenario config (makes runs comparable)
    runs/run_000123.npz    one file per finished run (time series for the statistics + its JSON summary)
    summary.json           statistics across the finished runs (see ``montecarlo``)
    nees.png, envelopes.png, convergence.png

Run i draws everything from ``numpy.random.SeedSequence(seed).spawn(runs)[i]`` (the child with spawn key
(i,)): its first 64-bit word seeds the C++ closed loop (sensor and process noise), its second the dispersion
draw. Run i's result therefore does not depend on the number of workers, on the order of completion, or on
``runs`` itself (a campaign can be extended later with a larger ``runs``).

Each finished run is written by the client at once (a temporary name, then ``os.replace``), so a campaign
killed at any point keeps every finished run; rerunning the same command skips them. The manifest guards
against mixing campaigns: a folder made with another scenario, seed, nav or scenario content is an error.
"""

from __future__ import annotations

import contextlib
import hashlib
import json
import math
import os
import re
import statistics
import sys
import time
import types
from collections.abc import Callable, Iterable, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from . import dispersions
from .results import STATS_AFTER_S, rotation_angle, summarize
from .scenario import Scenario

__all__ = [
    "montecarlo",
    "CampaignError",
    "run_seed",
    "simulate",
    "chi2_quantile",
    "chi2_mean_band",
    "consistency",
    "campaign_statistics",
    "finished_runs",
    "load_run",
    "config_hash",
]

FORMAT = 1
MANIFEST = "manifest.json"
RUNS_DIR = "runs"
_RUN_RE = re.compile(r"^run_(\d+)\.npz$")
_PARTIAL = ".partial"
_MAX_BATCH = 8  # runs per Dask task: amortises task overhead while keeping the tail (and a lost batch) short


class CampaignError(ValueError):
    """The campaign folder does not match this campaign (or is not a campaign folder)."""


# --------------------------------------------------------------------------------------------------
# Chi-square quantiles without scipy (the package does not depend on it)


def _gamma_p_q(a: float, x: float) -> tuple[float, float]:
    """Regularized incomplete gamma functions (P(a, x), Q(a, x)): series below a + 1, Lentz's continued
    fraction above (Numerical Recipes 6.2), the prefactor in log space so that a can be large."""
    if x <= 0.0:
        return 0.0, 1.0
    log_pre = -x + a * math.log(x) - math.lgamma(a)
    if x < a + 1.0:
        term = 1.0 / a
        s = term
        n = 0
        while True:
            n += 1
            term *= x / (a + n)
            s += term
            if term < s * 1e-17 or n > 100000:
                break
        p = s * math.exp(log_pre)
        return p, 1.0 - p
    tiny = 1e-300
    b = x + 1.0 - a
    c = 1.0 / tiny
    d = 1.0 / b
    h = d
    for i in range(1, 100000):
        an = -i * (i - a)
        b += 2.0
        d = an * d + b
        d = tiny if abs(d) < tiny else d
        c = b + an / c
        c = tiny if abs(c) < tiny else c
        d = 1.0 / d
        delta = d * c
        h *= delta
        if abs(delta - 1.0) < 1e-17:
            break
    q = h * math.exp(log_pre)
    return 1.0 - q, q


def chi2_quantile(p: float, dof: float) -> float:
    """The p-quantile of the chi-square distribution with dof degrees of freedom (scipy's chi2.ppf).

    Wilson-Hilferty start, then Newton on the regularized gamma function (on Q for the upper half, so the
    upper tail keeps its relative accuracy); about 1e-12 relative.
    """
    if not (0.0 < p < 1.0):
        raise ValueError(f"argument 'p' must be in (0, 1), got {p!r}")
    if not (dof > 0):
        raise ValueError(f"argument 'dof' must be > 0, got {dof!r}")
    k = float(dof)
    a = 0.5 * k
    z = statistics.NormalDist().inv_cdf(p)
    h = 2.0 / (9.0 * k)
    x = k * max(1.0 - h + z * math.sqrt(h), 0.05) ** 3
    log_norm = -a * math.log(2.0) - math.lgamma(a)
    upper = p > 0.5
    for _ in range(200):
        P, Q = _gamma_p_q(a, 0.5 * x)
        pdf = math.exp(log_norm + (a - 1.0) * math.log(x) - 0.5 * x)
        if pdf <= 0.0 or not math.isfinite(pdf):
            break
        # Newton on Q(x) = 1 - p (dQ/dx = -pdf) or on P(x) = p (dP/dx = pdf); halve steps that leave x > 0.
        dx = (Q - (1.0 - p)) / pdf if upper else (p - P) / pdf
        x_new = x + dx
        while x_new <= 0.0:
            dx *= 0.5
            x_new = x + dx
        x = x_new
        if abs(dx) <= 1e-14 * x:
            break
    return x


def chi2_mean_band(dof: int, runs: int, level: float = 0.95) -> tuple[float, float]:
    """The two-sided `level` band of the mean of `runs` independent chi-square(dof) values:
    chi2.ppf([(1-level)/2, (1+level)/2], dof * runs) / runs."""
    lo = chi2_quantile(0.5 * (1.0 - level), dof * runs) / runs
    hi = chi2_quantile(0.5 * (1.0 + level), dof * runs) / runs
    return lo, hi


def consistency(
    values: np.ndarray, dof: int, level: float = 0.95, mask: np.ndarray | None = None
) -> dict[str, Any]:
    """Across-run consistency of a (runs, K) array of NEES or NIS values (NaN = no value at that sample).

    Returns mean (K,), count (K,), lo and hi (K,) (the chi-square band of the mean for that count), inside
    (K,) boolean and fraction: the share of the samples with data (and in mask, if given) whose mean is
    inside its band. For consistent errors the fraction is `level` on average.
    """
    v = np.asarray(values, dtype=float)
    if v.ndim != 2:
        raise ValueError(f"argument 'values' must be a (runs, K) array, got shape {v.shape}")
    finite = np.isfinite(v)
    count = finite.sum(axis=0)
    with np.errstate(invalid="ignore", divide="ignore"):
        mean = np.where(count > 0, np.where(finite, v, 0.0).sum(axis=0) / np.maximum(count, 1), np.nan)
    lo = np.full(v.shape[1], np.nan)
    hi = np.full(v.shape[1], np.nan)
    for n in np.unique(count):
        if n > 0:
            lo[count == n], hi[count == n] = chi2_mean_band(dof, int(n), level)
    has = count > 0
    inside = has & (mean >= lo) & (mean <= hi)
    use = has if mask is None else has & np.asarray(mask, dtype=bool)
    fraction = float(inside[use].mean()) if use.any() else None
    return {"mean": mean, "count": count, "lo": lo, "hi": hi, "inside": inside, "fraction": fraction}


# --------------------------------------------------------------------------------------------------
# One run


def run_seed(seed: int, index: int) -> tuple[int, np.random.Generator]:
    """(simulation seed, dispersion generator) of run `index`: from SeedSequence(seed).spawn(n)[index]."""
    child = np.random.SeedSequence(int(seed), spawn_key=(int(index),))
    words = child.generate_state(2, dtype=np.uint64)
    sim_seed = int(words[0]) & (2**63 - 1)  # fits a signed 64-bit integer wherever it is passed
    return sim_seed, np.random.default_rng(int(words[1]))


def _closed_loop(cfg: dict[str, Any]) -> dict[str, np.ndarray]:
    """The C++ closed loop for one config, post-processed as run.run does."""
    from . import _core
    from .run import FILTERS, _postprocess

    loop = getattr(_core.sim, FILTERS[cfg["filter"]])(cfg)  # the scenario's [filter] type
    loop.advance(loop.steps_total)
    raw = loop.results()
    data = _postprocess(raw, cfg)
    term = raw.get("termination", getattr(loop, "termination", None))
    if term is not None:
        data["termination"] = np.asarray(str(getattr(term, "name", term)))
    return data


def _nav(scenario: Scenario, nav: str | None) -> str:
    if nav is not None and nav not in ("ukf", "truth"):
        raise ValueError(f"argument 'nav' must be 'ukf' or 'truth', got {nav!r}")
    return nav or str(scenario.config["filter"]["nav"])


def simulate(scenario: Scenario, seed: int, index: int, nav: str | None = None) -> dict[str, np.ndarray]:
    """Run `index` of the campaign with master seed `seed`: its dispersed closed loop, reduced to the arrays
    a campaign keeps (see the module doc). Deterministic in (scenario, seed, index, nav)."""
    from .run import sim_config

    t0 = time.perf_counter()
    nav = _nav(scenario, nav)
    sim_seed, rng = run_seed(seed, index)
    cfg = sim_config(scenario, seed=sim_seed, nav=nav)
    d = dispersions.draw(scenario.config.get("dispersions"), rng)
    cfg = dispersions.apply(cfg, d, rng)
    data = _closed_loop(cfg)
    summary = summarize(data, scenario.name, sim_seed, nav)
    summary["run"] = int(index)
    summary["filter"] = cfg["filter"]
    if "termination" in data:
        summary["termination"] = str(data["termination"])
    err = np.asarray(data["err"], dtype=float)
    u = np.asarray(data["u"], dtype=float)
    att = np.degrees(rotation_angle(np.einsum("kji,kjl->kil", data["ref_R"], data["true_R"])))
    out = {
        "index": np.asarray(index, dtype=np.int64),
        "sim_seed": np.asarray(sim_seed, dtype=np.int64),
        "t": np.asarray(data["t"], dtype=float),
        "nees": np.asarray(data["nees"], dtype=float),
        "nis": np.asarray(data["nis"], dtype=float),
        "pos_err": np.linalg.norm(data["true_r"] - data["ref_r"], axis=1),
        "att_err": att,
        "est_pos_err": np.linalg.norm(data["est_r"] - data["true_r"], axis=1),
        "est_att_err": np.degrees(np.linalg.norm(err[:, 0:3], axis=1)),
        "err": err.astype(np.float32),
        "sigma": np.asarray(data["sigma"], dtype=np.float32),
        "force": np.linalg.norm(u[:, 3:6], axis=1),
        "torque": np.linalg.norm(u[:, 0:3], axis=1),
        "nis_dof": np.asarray(len(np.atleast_1d(cfg["R_sigma"])), dtype=np.int64),
    }
    for k in ("dtheta", "dr", "domega", "dv", "inertia", "mass", "mu", "c20", "c22"):
        out[f"disp_{k}"] = np.asarray(d[k], dtype=float)
    summary["worker_s"] = time.perf_counter() - t0  # the whole run in the worker (wall_s: the C++ loop only)
    out["summary"] = np.asarray(json.dumps(summary))
    return out


def _run_batch(
    scenario: Scenario, seed: int, indices: Sequence[int], nav: str | None
) -> list[tuple[int, Any]]:
    """A Dask task: several runs; a run that raises comes back as its error text (retrying cannot fix it)."""
    out: list[tuple[int, Any]] = []
    for i in indices:
        try:
            out.append((int(i), simulate(scenario, seed, int(i), nav)))
        except Exception as exc:  # noqa: BLE001 - reported per run, the others go on
            out.append((int(i), f"{type(exc).__name__}: {exc}"))
    return out


# --------------------------------------------------------------------------------------------------
# Storage


def _jsonable(x: Any) -> Any:
    if isinstance(x, dict):
        return {str(k): _jsonable(v) for k, v in sorted(x.items())}
    if isinstance(x, list | tuple):
        return [_jsonable(v) for v in x]
    if isinstance(x, np.ndarray):
        return _jsonable(x.tolist())
    if isinstance(x, np.generic):
        return x.item()
    if isinstance(x, float):
        return repr(x)  # exact, and inf/nan safe
    return x


def config_hash(scenario: Scenario) -> str:
    """sha256 of the validated SI config (canonical JSON, floats exact): equal iff the runs would be."""
    text = json.dumps(_jsonable(scenario.config), sort_keys=True, separators=(",", ":"))
    return hashlib.sha256(text.encode()).hexdigest()


def _atomic_write_bytes(path: Path, write: Callable[[Any], None]) -> None:
    tmp = path.with_name(path.name + f"{_PARTIAL}-{os.getpid()}")
    with open(tmp, "wb") as f:
        write(f)
    os.replace(tmp, path)


def _write_json(path: Path, obj: Any) -> None:
    _atomic_write_bytes(path, lambda f: f.write((json.dumps(obj, indent=2) + "\n").encode()))


def _write_run(folder: Path, index: int, arrays: dict[str, np.ndarray]) -> Path:
    path = folder / RUNS_DIR / f"run_{index:06d}.npz"
    _atomic_write_bytes(path, lambda f: np.savez(f, **arrays))  # type: ignore[arg-type]
    return path


def finished_runs(out: str | Path) -> dict[int, Path]:
    """Index -> file of every finished run in a campaign folder (partial files are not runs)."""
    d = Path(out) / RUNS_DIR
    found: dict[int, Path] = {}
    if d.is_dir():
        for p in d.iterdir():
            m = _RUN_RE.match(p.name)
            if m:
                found[int(m.group(1))] = p
    return found


def load_run(path: str | Path) -> dict[str, Any]:
    """A run file as a dict of arrays, with 'summary' parsed from JSON."""
    with np.load(path, allow_pickle=False) as f:
        out: dict[str, Any] = {k: f[k] for k in f.files}
    out["summary"] = json.loads(str(out["summary"]))
    return out


def _manifest(scenario: Scenario, seed: int, nav: str) -> dict[str, Any]:
    return {
        "format": FORMAT,
        "scenario": scenario.name,
        "source": scenario.source,
        "seed": int(seed),
        "nav": nav,
        "config_hash": config_hash(scenario),
    }


def _check_or_create_manifest(folder: Path, want: dict[str, Any]) -> None:
    path = folder / MANIFEST
    if not path.exists():
        if finished_runs(folder):
            raise CampaignError(f"{folder}: holds run files but no {MANIFEST}; not a campaign folder of ours")
        folder.joinpath(RUNS_DIR).mkdir(parents=True, exist_ok=True)
        _write_json(path, dict(want, created=time.strftime("%Y-%m-%dT%H:%M:%S%z")))
        return
    try:
        have = json.loads(path.read_text())
    except (OSError, json.JSONDecodeError) as exc:
        raise CampaignError(f"{path}: unreadable campaign manifest ({exc})") from None
    labels = {
        "format": "file format",
        "scenario": "scenario",
        "seed": "master seed",
        "nav": "nav",
        "config_hash": "scenario configuration (hash of the validated tables)",
    }
    diffs = [
        f"{labels[k]}: {have.get(k)!r} there, {want[k]!r} here" for k in labels if have.get(k) != want[k]
    ]
    if diffs:
        raise CampaignError(
            f"{folder} holds another campaign ({'; '.join(diffs)}); its runs cannot be mixed with these. "
            "Use another --out folder, or delete this one to start over."
        )
    folder.joinpath(RUNS_DIR).mkdir(parents=True, exist_ok=True)


def _remove_partials(folder: Path) -> None:
    for p in (folder / RUNS_DIR).glob(f"*{_PARTIAL}-*"):
        with contextlib.suppress(OSError):
            p.unlink()


# --------------------------------------------------------------------------------------------------
# Statistics and figures


def _quantiles(x: Iterable[float | None], qs: Sequence[float] = (0.05, 0.5, 0.95)) -> dict[str, float] | None:
    v = np.asarray([float(y) for y in x if y is not None and math.isfinite(float(y))])
    if v.size == 0:
        return None
    return {f"{q:g}": float(np.quantile(v, q)) for q in qs}


def _none_if_nan(x: float) -> float | None:
    return None if x is None or not math.isfinite(x) else float(x)


def _nanquantile_cols(x: np.ndarray, qs: Sequence[float]) -> np.ndarray:
    """np.nanquantile(x, qs, axis=0) (linear interpolation), vectorised: numpy's loops over the columns."""
    v = np.sort(np.asarray(x, dtype=float), axis=0)  # NaN sort last
    n = np.isfinite(v).sum(axis=0)
    out = np.full((len(qs), v.shape[1]), np.nan)
    has = n > 0
    cols = np.nonzero(has)[0]
    for j, q in enumerate(qs):
        pos = q * (n[has] - 1)
        lo = np.floor(pos).astype(int)
        hi = np.minimum(lo + 1, n[has] - 1)
        w = pos - lo
        out[j, has] = (1 - w) * v[lo, cols] + w * v[hi, cols]
    return out


def campaign_statistics(
    out: str | Path, runs: int | None = None, figures: bool = True, level: float = 0.95
) -> tuple[dict[str, Any], dict[str, np.ndarray]]:
    """Statistics across the finished runs of a campaign folder (index < runs if given).

    Returns (summary, series): the summary.json dict (without wall_s) and the across-run time series
    (t, NEES and NIS mean/band, error envelopes, RMS estimation error and mean filter sigma per component).
    """
    folder = Path(out)
    manifest = json.loads((folder / MANIFEST).read_text())
    files = sorted((i, p) for i, p in finished_runs(folder).items() if runs is None or i < runs)
    if not files:
        raise CampaignError(f"{folder}: no finished runs")
    # Runs that stopped early (e.g. the truth hit the body) are shorter: pad them with NaN to the longest.
    lengths = []
    for _, p in files:
        with np.load(p, allow_pickle=False) as f:
            lengths.append(len(f["t"]))
    longest = int(np.argmax(lengths))
    first = load_run(files[longest][1])
    K = len(first["t"])
    n = len(files)
    t = first["t"]
    keys = ("nees", "nis", "pos_err", "att_err", "est_pos_err", "est_att_err", "force", "torque")
    series = {
        k: np.full((n, K), np.nan, dtype=np.float64 if k in ("nees", "nis") else np.float32) for k in keys
    }
    err2 = np.zeros((K, 12))
    var = np.zeros((K, 12))
    cnt = np.zeros((K, 1))
    summaries = []
    nis_dof = int(first["nis_dof"])
    dof = int(first["err"].shape[1])
    for j, (_, p) in enumerate(files):
        r = first if j == longest else load_run(p)
        k = min(K, len(r["t"]))
        for key in keys:
            series[key][j, :k] = r[key][:k]
        e = r["err"][:k].astype(float)
        s = r["sigma"][:k].astype(float)
        err2[:k] += e * e
        var[:k] += s * s
        cnt[:k] += 1.0
        summaries.append(r["summary"])
    nav = manifest["nav"]
    # With nav = truth the filter still runs on the same measurements: its consistency is still measured.
    use_filter = bool(np.isfinite(series["nees"]).any())
    after = t >= min(STATS_AFTER_S, 0.5 * t[-1])
    nees = consistency(series["nees"], dof, level) if use_filter else None
    nis = consistency(series["nis"], nis_dof, level) if use_filter else None
    # A run converged if its position error came within 5 % of the initial one and stayed there to the end
    # of a completed run (one stopped early, e.g. by a collision, did not).
    completed = [s.get("termination", "completed") == "completed" for s in summaries]
    conv = [s["t_pos_5pct_s"] if ok else None for s, ok in zip(summaries, completed, strict=True)]
    n_conv = sum(c is not None for c in conv)

    def mean_of(key: str) -> float | None:
        v = [s[key] for s in summaries if s.get(key) is not None]
        return float(np.mean(v)) if v else None

    summary: dict[str, Any] = {
        "scenario": manifest["scenario"],
        "seed": manifest["seed"],
        "nav": nav,
        # the runs' filter (one per campaign: it is part of the configuration hash)
        "filter": str(summaries[0].get("filter", "ukf")) if summaries else None,
        "runs": n,
        "config_hash": manifest["config_hash"],
        "converged_fraction": n_conv / n,
        "completed_fraction": sum(completed) / n,
        "collided_fraction": sum(bool(s.get("collided", False)) for s in summaries) / n,
        "t_pos_5pct_s": _quantiles(conv),
        "t_pos_1pct_s": _quantiles(s["t_pos_1pct_s"] for s in summaries),
        "t_att_5deg_s": _quantiles(s["t_att_5deg_s"] for s in summaries),
        "converged_fraction_att_5deg": sum(s["t_att_5deg_s"] is not None for s in summaries) / n,
        "mean_nees": None,
        "mean_nis": None,
        "nees_dof": dof,
        "nis_dof": nis_dof,
        "band_level": level,
        "nees_band_fraction": None,
        "nees_band_fraction_after_s": None,
        "nis_band_fraction": None,
        "nis_band_fraction_after_s": None,
        "stats_after_s": float(min(STATS_AFTER_S, 0.5 * t[-1])),
        "nees_band_final": None,
        "pos_err_late_rms_m": _quantiles(s["pos_err_late_rms_m"] for s in summaries),
        "att_err_late_rms_deg": _quantiles(s["att_err_late_rms_deg"] for s in summaries),
        "est_rms": {
            k: float(np.sqrt(np.mean([s["est_rms"][k] ** 2 for s in summaries])))
            for k in summaries[0]["est_rms"]
        },
        "frac_inside_3sigma": mean_of("frac_inside_3sigma"),
        "delta_v_mps": _quantiles(s["delta_v_mps"] for s in summaries),
        "peak_force_N": _quantiles(s["peak_force_N"] for s in summaries),
        "peak_torque_Nm": _quantiles(s["peak_torque_Nm"] for s in summaries),
        "run_wall_s_mean": mean_of("wall_s"),
        "run_worker_s_mean": mean_of("worker_s"),
    }
    if use_filter and nees is not None and nis is not None:
        with np.errstate(invalid="ignore"):
            summary["mean_nees"] = _none_if_nan(float(np.nanmean(series["nees"][:, after])))
            summary["mean_nis"] = _none_if_nan(float(np.nanmean(series["nis"])))
        summary["nees_band_fraction"] = nees["fraction"]
        summary["nees_band_fraction_after_s"] = consistency(series["nees"], dof, level, mask=after)[
            "fraction"
        ]
        summary["nis_band_fraction"] = nis["fraction"]
        summary["nis_band_fraction_after_s"] = consistency(series["nis"], nis_dof, level, mask=after)[
            "fraction"
        ]
        summary["nees_band_final"] = [float(nees["lo"][-1]), float(nees["hi"][-1])]
    stats: dict[str, np.ndarray] = {"t": t, "rms_err": np.sqrt(err2 / cnt), "mean_sigma": np.sqrt(var / cnt)}
    for key in ("pos_err", "att_err", "est_pos_err", "est_att_err"):
        stats[key] = _nanquantile_cols(series[key], (0.05, 0.5, 0.95))
    for name, c in (("nees", nees), ("nis", nis)):
        if c is not None:
            for part in ("mean", "count", "lo", "hi"):
                stats[f"{name}_{part}"] = c[part]
    if figures:
        _figures(folder, summary, stats, conv)
    return summary, stats


def _figures(folder: Path, summary: dict[str, Any], st: dict[str, np.ndarray], conv: list[Any]) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    t = st["t"]
    n = summary["runs"]
    title = (
        f"{summary['scenario']}: {n} runs (seed {summary['seed']}, nav = {summary['nav']}, "
        f"filter = {summary.get('filter', 'ukf')})"
    )
    if "nees_mean" in st:
        fig, axes = plt.subplots(2, 1, figsize=(8, 6.5), sharex=True)
        for ax, name, dof in ((axes[0], "nees", summary["nees_dof"]), (axes[1], "nis", summary["nis_dof"])):
            m = np.isfinite(st[f"{name}_mean"])
            frac = summary[f"{name}_band_fraction"]
            ax.plot(
                t[m], st[f"{name}_mean"][m], lw=0.8, color="tab:blue", label=f"mean {name.upper()} over runs"
            )
            ax.fill_between(
                t[m],
                st[f"{name}_lo"][m],
                st[f"{name}_hi"][m],
                color="tab:green",
                alpha=0.3,
                label=f"{100 * summary['band_level']:.0f} % chi-square band (dof {dof})",
            )
            ax.axhline(dof, color="k", lw=0.6, ls="--")
            span = st[f"{name}_mean"][m]
            if span.size and np.nanmax(span) > 10 * max(np.nanmin(span), 1e-300):
                ax.set_yscale("log")  # an inconsistent transient spans decades; a consistent mean does not
            ax.set_ylabel(name.upper())
            ax.set_title(f"{name.upper()}: {100 * (frac or 0):.1f} % of samples inside the band", fontsize=9)
            ax.legend(fontsize=8, loc="upper right")
        axes[1].set_xlabel("t [s]")
        fig.suptitle(title, fontsize=10)
        fig.tight_layout()
        fig.savefig(folder / "nees.png", dpi=120)
        plt.close(fig)
    fig, axes = plt.subplots(2, 2, figsize=(10, 6.5), sharex=True)
    panels = (
        ("pos_err", "tracking position error [m]"),
        ("att_err", "tracking attitude error [deg]"),
        ("est_pos_err", "estimation position error [m]"),
        ("est_att_err", "estimation attitude error [deg]"),
    )
    for ax, (key, label) in zip(axes.ravel(), panels, strict=True):
        q = st[key]
        ax.fill_between(
            t, np.maximum(q[0], 1e-12), np.maximum(q[2], 1e-12), color="tab:blue", alpha=0.3, label="5-95 %"
        )
        ax.plot(t, np.maximum(q[1], 1e-12), color="tab:blue", lw=1.0, label="median")
        ax.set_yscale("log")
        ax.set_ylabel(label, fontsize=9)
        ax.legend(fontsize=8)
    for ax in axes[1]:
        ax.set_xlabel("t [s]")
    fig.suptitle(f"{title}: error envelopes across runs", fontsize=10)
    fig.tight_layout()
    fig.savefig(folder / "envelopes.png", dpi=120)
    plt.close(fig)
    fig, ax = plt.subplots(figsize=(7, 4))
    c = np.asarray([x for x in conv if x is not None], dtype=float)
    if c.size:
        ax.hist(c, bins=max(5, min(50, int(np.sqrt(c.size)) * 2)), color="tab:blue", alpha=0.8)
    ax.set_xlabel("time to position error within 5 % of its initial value, staying [s]")
    ax.set_ylabel("runs")
    ax.set_title(f"{title}\nconverged {c.size} of {n} ({100 * c.size / n:.1f} %)", fontsize=9)
    fig.tight_layout()
    fig.savefig(folder / "convergence.png", dpi=120)
    plt.close(fig)


# --------------------------------------------------------------------------------------------------
# The campaign


def _batches(pending: list[int], workers: int, batch: int | None) -> list[list[int]]:
    """Split the pending runs into tasks: `batch` runs each if given, else guided self-scheduling (a
    quarter of the remaining runs per worker, at most _MAX_BATCH), so tasks shrink to single runs at the
    end and no worker idles long on the tail."""
    out: list[list[int]] = []
    i = 0
    while i < len(pending):
        rest = len(pending) - i
        b = batch if batch is not None else max(1, min(_MAX_BATCH, rest // max(1, 4 * workers)))
        out.append(pending[i : i + b])
        i += b
    return out


def montecarlo(
    scenario: Scenario | str,
    runs: int,
    workers: int | None = None,
    scheduler: str | None = None,
    out: str | Path | None = None,
    seed: int = 0,
    nav: str | None = None,
    progress: bool = True,
    batch: int | None = None,
    retries: int = 3,
    figures: bool = True,
    filter: str | None = None,
) -> dict[str, Any]:
    """Run (or resume) a Monte Carlo campaign of `runs` dispersed closed-loop runs and return its summary.

    scenario: a Scenario or a name/path for Scenario.load; its [dispersions] table declares the dispersions.
    workers: size of the LocalCluster (processes, one thread each; default os.cpu_count()); 0 runs in this
      process without Dask (debugging, references). scheduler: address of an existing Dask scheduler instead.
    out: the campaign folder (default mc_<scenario>); finished runs already there are skipped.
    seed: master seed; run i uses SeedSequence(seed).spawn(runs)[i]. nav: "ukf", "truth" or the scenario's.
    filter: "ukf", "ekf" or "iekf" in place of the scenario's [filter] type (it becomes part of the
      scenario, so of the campaign's configuration hash).
    batch: runs per Dask task (default: guided, from 8 down to 1 at the end). retries: Dask retries of a task
      whose worker died or that raised.

    The summary (also written to out/summary.json) has scenario, seed, nav, filter, runs (finished runs),
    converged_fraction (position within 5 % of its initial error and staying, in a run that completed),
    completed_fraction, collided_fraction, t_pos_5pct_s (quantiles 0.05, 0.5, 0.95 of the converged
    runs), mean_nees, mean_nis, nees/nis_band_fraction (share of samples whose across-run mean lies in
    its 95 % chi-square band), RMS errors, control effort, wall_s (this invocation; startup_s, runs_s and
    statistics_s its parts), runs_new, runs_per_s (over runs_s), workers and failed (run: error).
    """
    t0 = time.perf_counter()
    if isinstance(scenario, str | Path):
        scenario = Scenario.load(scenario)
    if isinstance(runs, bool) or not isinstance(runs, int | np.integer) or runs < 1:
        raise ValueError(f"argument 'runs' must be a positive integer, got {runs!r}")
    if isinstance(seed, bool) or not isinstance(seed, int | np.integer) or seed < 0:
        raise ValueError(f"argument 'seed' must be a non-negative integer, got {seed!r}")
    if workers is not None and scheduler is not None:
        raise ValueError("give either 'workers' (a local cluster) or 'scheduler' (an existing one), not both")
    if workers is not None and (isinstance(workers, bool) or not isinstance(workers, int) or workers < 0):
        raise ValueError(f"argument 'workers' must be a non-negative integer, got {workers!r}")
    if batch is not None and (not isinstance(batch, int) or batch < 1):
        raise ValueError(f"argument 'batch' must be a positive integer, got {batch!r}")
    if filter is not None:
        from .run import FILTERS

        if filter not in FILTERS:
            raise ValueError(f"argument 'filter' must be one of {', '.join(FILTERS)}, got {filter!r}")
        scenario = scenario.with_overrides(filter={"type": filter})
    nav = _nav(scenario, nav)
    folder = Path(out) if out is not None else Path(f"mc_{scenario.name}")
    _check_or_create_manifest(folder, _manifest(scenario, int(seed), nav))
    _remove_partials(folder)
    done = finished_runs(folder)
    pending = [i for i in range(runs) if i not in done]
    failed: dict[int, str] = {}
    n_workers = 0
    clock = {"ready": time.perf_counter(), "last": time.perf_counter()}

    from tqdm import tqdm

    bar = tqdm(
        total=runs,
        initial=runs - len(pending),
        unit="run",
        desc=f"mc {scenario.name}",
        disable=not progress,
        smoothing=0.05,
        dynamic_ncols=True,
    )

    def store(results: list[tuple[int, Any]]) -> None:
        for i, res in results:
            if isinstance(res, str):
                failed[i] = res
            else:
                _write_run(folder, i, res)
            bar.update(1)
        clock["last"] = time.perf_counter()

    try:
        if pending and workers == 0:
            n_workers = 1
            for i in pending:
                store(_run_batch(scenario, int(seed), [i], nav))
        elif pending:
            n_workers = _run_dask(
                scenario, int(seed), nav, pending, workers, scheduler, batch, retries, store, clock
            )
    except KeyboardInterrupt:
        bar.close()
        print(
            f"\ninterrupted: {len(finished_runs(folder))} runs are on disk in {folder}; "
            "rerun the same command to resume",
            file=sys.stderr,
        )
        raise
    finally:
        bar.close()
    t_stats = time.perf_counter()
    summary, _ = campaign_statistics(folder, runs=runs, figures=figures)
    wall = time.perf_counter() - t0
    new = len(pending) - len(failed)
    runs_s = clock["last"] - clock["ready"]
    summary.update(
        runs_requested=int(runs),
        runs_new=new,
        workers=n_workers,
        wall_s=wall,
        startup_s=clock["ready"] - t0,
        runs_s=runs_s,
        statistics_s=time.perf_counter() - t_stats,
        runs_per_s=new / runs_s if new and runs_s > 0 else None,
        failed={str(k): v for k, v in sorted(failed.items())},
    )
    _write_json(folder / "summary.json", summary)
    if failed:
        first = min(failed)
        print(
            f"warning: {len(failed)} runs failed (run {first}: {failed[first]}); rerun to retry them",
            file=sys.stderr,
        )
    return summary


def _run_dask(
    scenario: Scenario,
    seed: int,
    nav: str,
    pending: list[int],
    workers: int | None,
    scheduler: str | None,
    batch: int | None,
    retries: int,
    store: Callable[[list[tuple[int, Any]]], None],
    clock: dict[str, float],
) -> int:
    """Submit the pending runs to a Dask cluster, store each batch when done; return the worker count."""
    import logging

    from distributed import Client, LocalCluster, as_completed

    cluster = None
    if scheduler is not None:
        client = Client(scheduler)
        n_workers = max(1, sum(client.nthreads().values()))
    else:
        n_workers = int(workers or os.cpu_count() or 1)
        n_workers = max(1, min(n_workers, len(pending)))
        cluster = LocalCluster(
            n_workers=n_workers,
            threads_per_worker=1,
            processes=True,
            dashboard_address=None,
            # no dashboard, and its HTTP server (health, metrics) on a free port rather than 8787
            scheduler_kwargs={"dashboard": False, "dashboard_address": ":0"},
            silence_logs=logging.ERROR,
        )
        client = Client(cluster)
    futures = []
    try:
        client.wait_for_workers(1)
        clock["ready"] = time.perf_counter()  # the cluster is up: from here on the runs' clock
        scen = client.scatter(scenario, broadcast=True)
        tag = config_hash(scenario)[:12]
        batch_of: dict[str, list[int]] = {}
        for b in _batches(pending, n_workers, batch):
            key = f"tse3gnc-mc-{tag}-{seed}-{nav}-{b[0]}-{b[-1]}-{os.getpid()}"
            batch_of[key] = b
            futures.append(
                client.submit(_run_batch, scen, seed, b, nav, retries=retries, pure=False, key=key)
            )
        for fut in as_completed(futures):
            try:
                res = fut.result()
            except Exception as exc:  # noqa: BLE001 - e.g. KilledWorker after the retries: report its runs
                res = [(i, f"{type(exc).__name__}: {exc}") for i in batch_of[fut.key]]
            store(res)
            fut.release()
    finally:
        for f in futures:
            with contextlib.suppress(Exception):
                f.cancel()
        with contextlib.suppress(Exception):
            client.close()
        if cluster is not None:
            with contextlib.suppress(Exception):
                cluster.close()
    return n_workers


class _CallableModule(types.ModuleType):
    """``tse3gnc.montecarlo(...)`` calls the campaign function: importing this submodule replaces the
    package attribute of that name with the module, which must therefore stay callable."""

    def __call__(self, *args: Any, **kwargs: Any) -> dict[str, Any]:
        return montecarlo(*args, **kwargs)


sys.modules[__name__].__class__ = _CallableModule

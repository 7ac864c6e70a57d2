"""Command line: ``tse3gnc run``, ``mc``, ``report``, ``demo``, ``scenarios``."""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path
from typing import Any

__all__ = ["main"]

_ROWS = (
    ("pos_err0_m", "initial position error [m]", "{:.1f}"),
    ("t_pos_5pct_s", "position within 5 % after [s]", "{:.1f}"),
    ("t_pos_1pct_s", "position within 1 % after [s]", "{:.1f}"),
    ("t_att_5deg_s", "attitude within 5 deg after [s]", "{:.1f}"),
    ("t_att_1deg_s", "attitude within 1 deg after [s]", "{:.1f}"),
    ("pos_err_late_rms_m", "position error, 2nd half RMS [m]", "{:.3g}"),
    ("att_err_late_rms_deg", "attitude error, 2nd half RMS [deg]", "{:.3g}"),
    ("frac_inside_3sigma", "errors inside 3 sigma (t > 20 s)", "{:.4f}"),
    ("mean_nis", "mean NIS (12 dof)", "{:.2f}"),
    ("mean_nees", "mean NEES (12 dof)", "{:.2f}"),
    ("peak_force_N", "peak force [N]", "{:.4g}"),
    ("peak_torque_Nm", "peak torque [N m]", "{:.4g}"),
    ("delta_v_mps", "delta-v [m/s]", "{:.4g}"),
    ("wall_s", "C++ loop wall time [s]", "{:.4f}"),
)


def _fmt(value: Any, fmt: str) -> str:
    if value is None:
        return "never"
    return fmt.format(value)


def summary_table(summaries: list[dict[str, Any]]) -> str:
    """A Markdown table, one column per run."""
    heads = [
        f"{s['scenario']} (nav {s['nav']}, filter {s.get('filter', 'ukf')}, seed {s['seed']})"
        for s in summaries
    ]
    lines = ["| | " + " | ".join(heads) + " |", "|---" * (len(heads) + 1) + "|"]
    for key, label, fmt in _ROWS:
        lines.append(f"| {label} | " + " | ".join(_fmt(s.get(key), fmt) for s in summaries) + " |")
    est = [s["est_rms"] for s in summaries]
    lines.append(
        "| estimation RMS: theta [deg], r [m], omega [deg/s], v [m/s] | "
        + " | ".join(
            f"{e['theta_deg']:.3g}, {e['r_m']:.3g}, {e['omega_dps']:.3g}, {e['v_mps']:.3g}" for e in est
        )
        + " |"
    )
    return "\n".join(lines)


def _cmd_run(args: argparse.Namespace) -> int:
    from .run import run
    from .scenario import Scenario

    scenario = Scenario.load(args.scenario)
    result = run(scenario, seed=args.seed, nav=args.nav, progress=not args.quiet, filter=args.filter)
    out = Path(args.out or f"results/{scenario.name}_{result.summary['nav']}")
    result.save(out, figures=not args.no_figures)
    print(summary_table([result.summary]))
    print(f"\nwrote {out}/ (run.nc, summary.json{', figures' if not args.no_figures else ''})")
    return 0


def _cmd_mc(args: argparse.Namespace) -> int:
    from .campaign import montecarlo

    summary = montecarlo(
        args.scenario,
        runs=args.runs,
        workers=args.workers,
        scheduler=args.scheduler,
        out=args.out,
        seed=args.seed,
        nav=args.nav,
        progress=not args.quiet,
        filter=args.filter,
        retention=args.retention,
        batch=args.batch,
        figures=not args.no_figures,
    )
    print(json.dumps(summary, indent=2))
    return 0


def _cmd_report(args: argparse.Namespace) -> int:
    from .campaign import report

    summary = report(args.store, figures=not args.no_figures)
    print(json.dumps(summary, indent=2))
    return 0


def _cmd_demo(args: argparse.Namespace) -> int:
    from .run import run
    from .scenario import Scenario

    out = Path(args.out)
    cases = [
        ("bennu", "ukf"),
        ("bennu", "truth"),
        ("pan", "ukf"),
        ("pan", "truth"),
        ("bennu_realistic", "ukf"),
    ]
    summaries = []
    for name, nav in cases:
        scenario = Scenario.load(name)
        print(f"== {name} (nav = {nav}, seed {args.seed}, {scenario.config['duration_s']:.0f} s)", flush=True)
        result = run(scenario, seed=args.seed, nav=nav, progress=not args.quiet)
        result.save(out / f"{name}_{nav}")
        summaries.append(result.summary)
    table = summary_table(summaries)
    (out / "summary.md").write_text("# tse3gnc demo: the paper's case studies, corrected\n\n" + table + "\n")
    (out / "summary.json").write_text(json.dumps(summaries, indent=2) + "\n")
    print(table)
    print(
        f"\nfigures, data (run.nc) and summaries are in {out.resolve()}/<scenario>_<nav>/;"
        f" table in {out}/summary.md"
    )
    return 0


def _cmd_scenarios(args: argparse.Namespace) -> int:
    from .scenario import Scenario, list_scenarios

    for name in list_scenarios():
        print(f"{name:20s} {Scenario.load(name).config['description']}")
    return 0


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(prog="tse3gnc", description="GNC on SE(3)/TSE(3) near small bodies")
    sub = p.add_subparsers(dest="command", required=True)

    r = sub.add_parser("run", help="run one scenario and write data, figures and a summary")
    r.add_argument("scenario", help="a built-in name (bennu, pan, bennu_realistic) or a TOML path")
    r.add_argument("--out", help="output folder (default results/<scenario>_<nav>)")
    r.add_argument("--seed", type=int, default=0)
    r.add_argument("--nav", choices=("ukf", "truth"), default=None)
    r.add_argument(
        "--filter",
        choices=("ukf", "ekf", "iekf"),
        default=None,
        help="navigation filter (default: the scenario's)",
    )
    r.add_argument("--no-figures", action="store_true")
    r.add_argument("--quiet", action="store_true")
    r.set_defaults(fn=_cmd_run)

    m = sub.add_parser("mc", help="a Monte Carlo campaign on Dask (resumable)")
    m.add_argument("scenario")
    m.add_argument("--runs", type=int, required=True)
    g = m.add_mutually_exclusive_group()
    g.add_argument("--workers", type=int, default=None, help="local worker processes (default: cores)")
    g.add_argument("--scheduler", default=None, help="address of an existing Dask scheduler")
    m.add_argument("--out", default=None, help="campaign folder or fsspec URL (default mc_<scenario>)")
    m.add_argument("--seed", type=int, default=0, help="master seed")
    m.add_argument("--nav", choices=("ukf", "truth"), default=None)
    m.add_argument(
        "--filter",
        choices=("ukf", "ekf", "iekf"),
        default=None,
        help="navigation filter (default: the scenario's)",
    )
    m.add_argument(
        "--retention",
        choices=("summary", "decimated", "full"),
        default=None,
        help="what the store keeps per run (default: the scenario's [dispersions] retention, or decimated)",
    )
    m.add_argument("--batch", type=int, default=None, help="runs per Dask task (default: guided, <= 32)")
    m.add_argument("--no-figures", action="store_true")
    m.add_argument("--quiet", action="store_true")
    m.set_defaults(fn=_cmd_mc)

    rp = sub.add_parser("report", help="statistics and figures of a campaign store, without re-running")
    rp.add_argument("store", help="a campaign folder (or URL) of tse3gnc mc, or its campaign.zarr")
    rp.add_argument("--no-figures", action="store_true")
    rp.set_defaults(fn=_cmd_report)

    d = sub.add_parser("demo", help="the paper's two case studies (and a flight-like variant), end to end")
    d.add_argument("--out", default="results")
    d.add_argument("--seed", type=int, default=0)
    d.add_argument("--quiet", action="store_true")
    d.set_defaults(fn=_cmd_demo)

    s = sub.add_parser("scenarios", help="list the built-in scenarios")
    s.set_defaults(fn=_cmd_scenarios)

    args = p.parse_args(argv)
    try:
        return int(args.fn(args))
    except ValueError as exc:  # scenario and argument errors: one clear line, no traceback
        print(f"tse3gnc: error: {exc}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:  # finished runs are already on disk; rerun the same command to resume
        print("tse3gnc: interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":
    raise SystemExit(main())

"""Command line: ``tse3gnc run``, ``tse3gnc mc``, ``tse3gnc report``, ``tse3gnc demo``, ``tse3gnc view``,
``tse3gnc plot``, ``tse3gnc scenarios``."""

from __future__ import annotations

import argparse
import json
import os
import sys
from pathlib import Path
from typing import Any

from . import timing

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
    ("mean_nis", "mean NIS (12 dof; optical: the gyro's, 3)", "{:.2f}"),
    ("mean_nees", "mean NEES (12 dof; optical: 15)", "{:.2f}"),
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

    started = timing.started()  # interpreter and imports: wall and CPU seconds until here
    if not args.no_figures:
        from . import plots

        plots.preload()  # matplotlib, imported while the C++ loop runs

    scenario = Scenario.load(args.scenario)
    result = run(scenario, seed=args.seed, nav=args.nav, progress=not args.quiet, filter=args.filter)
    out = Path(args.out or f"results/{scenario.name}_{result.summary['nav']}")
    result.save(out, figures=not args.no_figures)
    if args.view:
        from .view_data import from_result
        from .view_page import write_view

        write_view(from_result(result), out / "view.html")
    print(summary_table([result.summary]))
    extra = (", figures" if not args.no_figures else "") + (", view.html" if args.view else "")
    print(f"\nwrote {out}/ (run.nc, summary.json{extra})")
    if args.timings:
        print("\n" + timing.table(started | result.timings))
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
        processes=not args.threads,
    )
    print(json.dumps(summary, indent=2))
    return 0


def _cmd_report(args: argparse.Namespace) -> int:
    from .campaign import report

    summary = report(args.store, figures=not args.no_figures)
    print(json.dumps(summary, indent=2))
    return _cmd_report_html(args) if args.html else 0


def _cmd_demo(args: argparse.Namespace) -> int:
    from .run import run
    from .scenario import Scenario
    from .view_data import from_result
    from .view_index import write_index
    from .view_page import write_view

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
        write_view(from_result(result), out / f"{name}_{nav}" / "view.html")
        summaries.append(result.summary)
    table = summary_table(summaries)
    (out / "summary.md").write_text("# tse3gnc demo: the paper's case studies, corrected\n\n" + table + "\n")
    (out / "summary.json").write_text(json.dumps(summaries, indent=2) + "\n")
    write_index(
        out,
        [(f"{name}_{nav}", s) for (name, nav), s in zip(cases, summaries, strict=True)],
        "tse3gnc demo: the paper's case studies, corrected",
        f"seed {args.seed}; each case's interactive view (view.html), data and figures.",
    )
    print(table)
    print(
        f"\nfigures, data (run.nc) and summaries are in {out.resolve()}/<scenario>_<nav>/;"
        f" table in {out}/summary.md; all of it in {out}/index.html"
    )
    return 0


def _cmd_view(args: argparse.Namespace) -> int:
    from . import view_data
    from .view_campaign import is_campaign, replay
    from .view_page import write_view

    src = Path(args.run_path)
    if args.run is not None:
        if not is_campaign(src):
            raise ValueError(f"--run {args.run}: {src} is not a campaign (a folder holding campaign.zarr)")
        run = replay(src, args.run)
        out = Path(args.out or src / "views" / f"run_{args.run:06d}.html")
    else:
        run = view_data.load(src)
        out = Path(args.out or (src if src.is_dir() else src.parent) / "view.html")
    mesh = args.mesh or view_data.scenario_mesh_path(run.summary.get("scenario"))
    write_view(run, out, mesh=mesh, max_points=args.max_points, max_frames=args.max_frames)
    print(f"wrote {out} ({out.stat().st_size / 1e6:.1f} MB)")
    return 0


def _cmd_plot(args: argparse.Namespace) -> int:
    from . import view_data

    run = view_data.load(args.run_path)
    src = Path(args.run_path)
    out = Path(args.out or (src if src.is_dir() else src.parent))
    paths = view_data.save_figures(run, out)
    print("wrote " + ", ".join(str(p) for p in paths))
    if run.missing:
        print(f"(not in {src}: {', '.join(run.missing)}; their figures are not drawn)")
    return 0


def _cmd_report_html(args: argparse.Namespace) -> int:
    import math

    from .view_campaign import datasets, replay
    from .view_page import write_view
    from .view_report import write_report

    store = str(args.store).rstrip("/")
    if "://" in store and args.out is None:
        raise ValueError(f"--html of {store}: give the local HTML file with -o/--out")
    folder = Path(store).parent if store.endswith(".zarr") else Path(store)  # where the page goes
    runs, stats = datasets(store)
    out = Path(args.out or folder / "report.html")
    views: dict[int, str] = {}
    if args.views:  # the slowest to converge (never first), re-run in full for their views
        t5 = [
            (math.inf if math.isnan(x) else x, int(i))
            for x, i in zip(runs["t_pos_5pct_s"].values, runs["run"].values, strict=True)
        ]
        for _, i in sorted(t5, reverse=True)[: args.views]:
            write_view(replay(store, i), out.parent / "views" / f"run_{i:06d}.html")
            views[i] = f"views/run_{i:06d}.html"
    write_report(runs, stats, out, campaign=store, views={k: str(Path(v)) for k, v in views.items()})
    print(f"wrote {out} ({out.stat().st_size / 1e6:.1f} MB{f', {len(views)} views' if views else ''})")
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
    r.add_argument("--nav", choices=("estimate", "ukf", "truth"), default=None)
    r.add_argument(
        "--filter",
        choices=("ukf", "ekf", "iekf"),
        default=None,
        help="navigation filter (default: the scenario's)",
    )
    r.add_argument("--no-figures", action="store_true")
    r.add_argument("--view", action="store_true", help="also write view.html (tse3gnc view)")
    r.add_argument("--quiet", action="store_true")
    r.add_argument("--timings", action="store_true", help="print the time of each part (wall and CPU)")
    r.set_defaults(fn=_cmd_run)

    m = sub.add_parser("mc", help="a Monte Carlo campaign on Dask (resumable)")
    m.add_argument("scenario")
    m.add_argument("--runs", type=int, required=True)
    g = m.add_mutually_exclusive_group()
    g.add_argument("--workers", type=int, default=None, help="local worker processes (default: cores)")
    g.add_argument("--scheduler", default=None, help="address of an existing Dask scheduler")
    m.add_argument("--out", default=None, help="campaign folder or fsspec URL (default mc_<scenario>)")
    m.add_argument("--seed", type=int, default=0, help="master seed")
    m.add_argument("--nav", choices=("estimate", "ukf", "truth"), default=None)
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
    m.add_argument("--threads", action="store_true", help="--workers threads in this process, not Dask")
    m.add_argument("--no-figures", action="store_true")
    m.add_argument("--quiet", action="store_true")
    m.set_defaults(fn=_cmd_mc)

    rp = sub.add_parser("report", help="statistics and figures of a campaign store, without re-running")
    rp.add_argument("store", help="a campaign folder (or URL) of tse3gnc mc, or its campaign.zarr")
    rp.add_argument("--no-figures", action="store_true")
    rp.add_argument("--html", action="store_true", help="also write one interactive page (STORE/report.html)")
    rp.add_argument("-o", "--out", default=None, help="the HTML file")
    rp.add_argument(
        "--views", type=int, default=0, help="also render the views of the N slowest-converging runs"
    )
    rp.set_defaults(fn=_cmd_report)

    d = sub.add_parser("demo", help="the paper's two case studies (and a flight-like variant), end to end")
    d.add_argument("--out", default="results")
    d.add_argument("--seed", type=int, default=0)
    d.add_argument("--quiet", action="store_true")
    d.set_defaults(fn=_cmd_demo)

    v = sub.add_parser("view", help="an interactive 3-D view of a run: one self-contained HTML file")
    v.add_argument(
        "run_path", metavar="RUN", help="a run folder (run.nc), a run.nc file or, with --run, a campaign"
    )
    v.add_argument("-o", "--out", help="the HTML file (default RUN/view.html)")
    v.add_argument(
        "--run", type=int, default=None, help="run index of a campaign (re-run in full for its view)"
    )
    v.add_argument(
        "--mesh", default=None, help="OBJ/PLY mesh of the body (default: the scenario's, or its ellipsoid)"
    )
    v.add_argument("--max-frames", type=int, default=200, help="animation frames (default 200)")
    v.add_argument(
        "--max-points", type=int, default=2000, help="points per path and panel line (default 2000)"
    )
    v.set_defaults(fn=_cmd_view)

    pl = sub.add_parser("plot", help="the PNG figures of a saved run (run.nc), without re-running it")
    pl.add_argument("run_path", metavar="RUN", help="a run folder (run.nc) or a run.nc file")
    pl.add_argument("--out", default=None, help="folder for the figures (default: the run's)")
    pl.set_defaults(fn=_cmd_plot)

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


def entry() -> None:
    """The `tse3gnc` console script: main(), then for `run` an exit without the interpreter's teardown.

    By then `run` has written and closed its files (run.nc, the summary, the figures, whose processes it
    has waited for) and printed its table; unloading matplotlib, xarray and h5py would add about 0.3 s to
    a 2 s command (docs/benchmarks.md, "tse3gnc run"). Other commands (Dask clusters, progress bars)
    exit normally. main() itself never exits, so it can be called in-process (the tests do)."""
    argv = sys.argv[1:]
    code = main(argv)
    if argv[:1] == ["run"]:
        sys.stdout.flush()
        sys.stderr.flush()
        os._exit(code)
    raise SystemExit(code)


if __name__ == "__main__":
    entry()

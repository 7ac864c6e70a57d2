"""Run every benchmark (C++ executables bench_* in the build folder, Python bench_*.py here) and write
the BENCH lines, with a description of the machine, to <out>/results.md and <out>/results.json.

Usage: python cpp/bench/run_benchmarks.py --build build/cpp --out build/bench
"""

from __future__ import annotations

import argparse
import datetime as dt
import json
import os
import platform
import subprocess
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent


def machine() -> dict[str, str]:
    cpu = "unknown"
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                cpu = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    try:
        load = " ".join(Path("/proc/loadavg").read_text().split()[:3])
    except OSError:
        load = "?"
    cxx = subprocess.run(["c++", "--version"], capture_output=True, text=True).stdout.splitlines()
    return {
        "date": dt.datetime.now(dt.UTC).strftime("%Y-%m-%d %H:%M UTC"),
        "cpu": cpu,
        "cores": str(os.cpu_count()),
        "loadavg_at_start": load,
        "os": platform.platform(),
        "python": platform.python_version(),
        "compiler": cxx[0] if cxx else "?",
    }


def parse(out: str, source: str) -> list[dict[str, str]]:
    rows = []
    for line in out.splitlines():
        parts = line.split()
        if len(parts) >= 4 and parts[0] == "BENCH":
            rows.append({"source": source, "name": parts[1], "value": parts[2], "unit": " ".join(parts[3:])})
    return rows


def main() -> int:
    ap = argparse.ArgumentParser()
    ap.add_argument("--build", default="build/cpp")
    ap.add_argument("--out", default="build/bench")
    ap.add_argument("--skip-python", action="store_true")
    args = ap.parse_args()
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    rows: list[dict[str, str]] = []
    exes = sorted(p for p in Path(args.build).glob("bench_*") if p.is_file() and os.access(p, os.X_OK))
    for exe in exes:
        print(f"== {exe.name}", flush=True)
        res = subprocess.run([str(exe)], capture_output=True, text=True, timeout=1800)
        print(res.stdout, end="")
        if res.returncode != 0:
            print(res.stderr, file=sys.stderr)
            return res.returncode
        rows += parse(res.stdout, exe.name)
    if not args.skip_python:
        for script in sorted(HERE.glob("bench_*.py")):
            print(f"== {script.name}", flush=True)
            res = subprocess.run([sys.executable, str(script)], capture_output=True, text=True, timeout=3600)
            print(res.stdout, end="")
            if res.returncode != 0:
                print(res.stderr, file=sys.stderr)
                return res.returncode
            rows += parse(res.stdout, script.name)
    info = machine()
    (out / "results.json").write_text(json.dumps({"machine": info, "results": rows}, indent=2) + "\n")
    lines = ["# Benchmark results", ""]
    lines += [f"- {k}: {v}" for k, v in info.items()]
    lines += ["- command: `make bench`", "", "| source | benchmark | value | unit |", "|---|---|---|---|"]
    lines += [f"| {r['source']} | {r['name']} | {r['value']} | {r['unit']} |" for r in rows]
    (out / "results.md").write_text("\n".join(lines) + "\n")
    print(f"\nwrote {out / 'results.md'} and {out / 'results.json'}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

"""Timing of a command: wall and CPU seconds of its parts, with the load average and the CPU model beside them
(the machines are shared: CPU seconds and the load make a figure comparable; docs/benchmarks.md)."""

from __future__ import annotations

import os
import resource
import time
from pathlib import Path

__all__ = ["cpu_model", "load_average", "process_age_s", "started", "table"]


def process_age_s() -> float | None:
    """Wall seconds since this process started (Linux /proc; None elsewhere)."""
    try:
        ticks = int(Path("/proc/self/stat").read_text().rsplit(")", 1)[1].split()[19])
        return float(Path("/proc/uptime").read_text().split()[0]) - ticks / os.sysconf("SC_CLK_TCK")
    except (OSError, ValueError, IndexError):
        return None


def load_average() -> str:
    try:
        return " ".join(Path("/proc/loadavg").read_text().split()[:3])
    except OSError:
        return "?"


def cpu_model() -> str:
    try:
        lines = Path("/proc/cpuinfo").read_text().splitlines()
        return next(x.split(":", 1)[1].strip() for x in lines if x.startswith("model name"))
    except (OSError, StopIteration):
        return "?"


def started() -> dict[str, tuple[float, float]]:
    """{"interpreter and imports": (wall, CPU)}: this process's time so far (its start to now)."""
    age = process_age_s()
    return {"interpreter and imports": (float("nan") if age is None else age, time.process_time())}


def table(timings: dict[str, tuple[float, float]]) -> str:
    """The parts' (wall, CPU) seconds, then the whole process so far (its CPU with that of its finished
    children, e.g. the figure processes), the load average and the CPU model."""
    kids = resource.getrusage(resource.RUSAGE_CHILDREN)
    kid_cpu = kids.ru_utime + kids.ru_stime
    age = process_age_s()
    wall = float("nan") if age is None else age
    rows = [f"  {k:30s} {w:7.3f} {c:7.3f}" for k, (w, c) in timings.items()]
    total = f"  {'whole command':30s} {wall:7.3f} {time.process_time() + kid_cpu:7.3f}"
    return "\n".join(
        [
            "timings (figures: CPU of their own processes)  wall s   CPU s",
            *rows,
            total + f"  (of which child processes {kid_cpu:.3f})",
            f"  load average {load_average()}; CPU {cpu_model()}; {os.cpu_count()} cores",
        ]
    )

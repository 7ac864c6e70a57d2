"""Calls in forked processes: the figures of a run or of a campaign drawn in parallel on a multi-core machine.

matplotlib draws with the GIL held, so threads do not draw two figures at once; forked processes do, and
they inherit the caller's data (and modules) instead of receiving them pickled. Each task is a callable
without arguments; its return value comes back pickled (PNG bytes, or None for a file written).
"""

from __future__ import annotations

import multiprocessing as mp
import os
import time
import warnings
from collections.abc import Callable, Mapping
from concurrent.futures import ProcessPoolExecutor
from typing import Any

__all__ = ["Pending", "workers"]

_TASKS: dict[str, Callable[[], Any]] = {}  # the tasks a forked process runs (inherited, not pickled)


def _call(key: str) -> tuple[str, Any, float, float]:
    t, c = time.perf_counter(), time.process_time()
    value = _TASKS[key]()
    return key, value, time.perf_counter() - t, time.process_time() - c


def workers(n: int | None = None) -> int:
    """The processes to fork: n, or up to 2 on a machine with 2 or more cores; 0 (call in this process)
    where fork is missing, in a daemonic process (which cannot have children) or for n <= 1."""
    if "fork" not in mp.get_all_start_methods() or mp.current_process().daemon:
        return 0
    if n is None:
        n = min(2, len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else 1)
    return n if n > 1 else 0


class Pending:
    """Tasks running in `n` forked processes (see workers), handed out in their order (put the longest
    first); ``wait()`` returns {key: (value, wall s, CPU s)}. With no processes they run in wait()."""

    def __init__(self, tasks: Mapping[str, Callable[[], Any]], n: int | None = None) -> None:
        self.tasks, self.pool, self.futures = dict(tasks), None, []
        count = min(workers(n), len(tasks))
        if count > 1:
            _TASKS.clear()
            _TASKS.update(self.tasks)
            with warnings.catch_warnings():  # Python >= 3.12 warns about fork in a process with threads
                warnings.simplefilter("ignore", DeprecationWarning)
                self.pool = ProcessPoolExecutor(count, mp.get_context("fork"))
                self.futures = [self.pool.submit(_call, key) for key in self.tasks]
            _TASKS.clear()

    def wait(self) -> dict[str, tuple[Any, float, float]]:
        out: dict[str, tuple[Any, float, float]] = {}
        try:
            for f in self.futures:
                key, value, wall, cpu = f.result()
                out[key] = (value, wall, cpu)
        finally:
            if self.pool is not None:
                self.pool.shutdown(cancel_futures=True)
        for key, fn in self.tasks.items():  # no processes: here, in order
            if key not in out:
                t, c = time.perf_counter(), time.process_time()
                out[key] = (fn(), time.perf_counter() - t, time.process_time() - c)
        return out

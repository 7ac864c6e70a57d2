"""Python per-call and batched cost of tse3gnc.lie (se3_exp, se3_log; also so3_exp/so3_log).

Prints one line per figure, "BENCH <name> <value> <unit>": the best of many short timeit repeats (the
machine is shared: a long timing window gets preempted and measures the other load; the minimum over short
windows is the least disturbed). Inputs: float64 C-contiguous arrays (the fast path);
a list input is timed too, to show the conversion cost.

    TSE3GNC_CORE_DIR=build/<dir>/python/tse3gnc PYTHONPATH=python \
        .venv/bin/python cpp/bench/bench_python_lie.py
"""

from __future__ import annotations

import argparse
import timeit

import numpy as np

from tse3gnc import lie


def best(stmt: str, env: dict, number: int, repeat: int) -> float:
    """Best seconds per execution of stmt."""
    return min(timeit.repeat(stmt, globals=env, number=number, repeat=repeat)) / number


def report(name: str, value: float, unit: str) -> None:
    print(f"BENCH {name} {value:.4g} {unit}", flush=True)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--n", type=int, default=10_000, help="batch size (default 1e4)")
    ap.add_argument("--repeat", type=int, default=60)
    args = ap.parse_args()

    rng = np.random.default_rng(42)
    axes = rng.normal(size=(args.n, 3))
    axes /= np.linalg.norm(axes, axis=1, keepdims=True)
    xi = np.concatenate(
        [axes * rng.uniform(0, np.pi, (args.n, 1)), rng.normal(scale=10, size=(args.n, 3))], axis=1
    )
    T = lie.se3_exp(xi)
    env = {
        "lie": lie,
        "se3_exp": lie.se3_exp,
        "se3_log": lie.se3_log,
        "so3_exp": lie.so3_exp,
        "so3_log": lie.so3_log,
        "x1": xi[0].copy(),
        "x1_list": xi[0].tolist(),
        "T1": T[0].copy(),
        "w1": xi[0, :3].copy(),
        "R1": T[0, :3, :3].copy(),
        "X": xi,
        "TT": T,
        "noop": lambda a: a,
    }
    one, rep = 5_000, args.repeat
    report("py_call_overhead_python_function", best("noop(x1)", env, one, rep) * 1e6, "us")
    report("py_se3_exp_call", best("se3_exp(x1)", env, one, rep) * 1e6, "us")
    report("py_se3_log_call", best("se3_log(T1)", env, one, rep) * 1e6, "us")
    report("py_so3_exp_call", best("so3_exp(w1)", env, one, rep) * 1e6, "us")
    report("py_so3_log_call", best("so3_log(R1)", env, one, rep) * 1e6, "us")
    report("py_se3_exp_call_list_input", best("se3_exp(x1_list)", env, one // 4, rep) * 1e6, "us")
    report("py_se3_exp_call_via_module", best("lie.se3_exp(x1)", env, one, rep) * 1e6, "us")
    nb = max(1, 20_000 // args.n)
    report(f"py_se3_exp_batch_{args.n}", best("se3_exp(X)", env, nb, rep) / args.n * 1e6, "us/element")
    report(f"py_se3_log_batch_{args.n}", best("se3_log(TT)", env, nb, rep) / args.n * 1e6, "us/element")


if __name__ == "__main__":
    main()

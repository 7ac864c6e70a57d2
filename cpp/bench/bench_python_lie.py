"""Python per-call and batched cost of tse3gnc.lie: every bound function, batched, against its C++ cost.

Prints one line per figure, "BENCH <name> <value> <unit>": the best of many short timeit repeats (the
machine is shared: a long timing window gets preempted and measures the other load; the minimum over short
windows is the least disturbed). Inputs: float64 C-contiguous arrays (the fast path);
a list input is timed too, to show the conversion cost.

    TSE3GNC_CORE_DIR=build/<dir>/python/tse3gnc PYTHONPATH=python \
        .venv/bin/python cpp/bench/bench_python_lie.py [--cpp build/bench-cpp/bench_lie]

With --cpp (the C++ benchmark executable, cpp/bench/bench_lie.cpp), it is run first and each batched figure
is also printed as a ratio to the C++ per-element cost of the same function, measured in the same run.
"""

from __future__ import annotations

import argparse
import subprocess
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
    ap.add_argument("--cpp", help="path of the bench_lie executable, for the ratios")
    args = ap.parse_args()
    cpp: dict[str, float] = {}
    if args.cpp:
        for line in subprocess.run(
            [args.cpp], capture_output=True, text=True, check=True
        ).stdout.splitlines():
            parts = line.split()
            if len(parts) == 4 and parts[0] == "BENCH" and parts[3] == "ns":
                cpp[parts[1]] = float(parts[2])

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

    # Every batched function, in ns per element, and its ratio to the C++ per-element cost.
    th = xi[:, :3].copy()
    inputs = {
        "theta": th,
        "xi": xi,
        "R": np.ascontiguousarray(T[:, :3, :3]),
        "T": T,
        "W": lie.hat(th),
        "X": lie.se3_hat(xi),
    }
    batched = {
        "hat": "theta",
        "vee": "W",
        "se3_hat": "xi",
        "se3_vee": "X",
        "so3_exp": "theta",
        "so3_log": "R",
        "se3_exp": "xi",
        "se3_log": "T",
        "se3_adjoint": "T",
        "se3_ad": "xi",
        "se3_coad": "xi",
        "so3_left_jacobian": "theta",
        "so3_right_jacobian": "theta",
        "so3_left_jacobian_inv": "theta",
        "so3_right_jacobian_inv": "theta",
        "se3_left_jacobian": "xi",
        "se3_right_jacobian": "xi",
        "se3_left_jacobian_inv": "xi",
        "se3_right_jacobian_inv": "xi",
    }
    for name, arg in batched.items():
        env2 = {"f": getattr(lie, name), "a": inputs[arg]}
        ns = best("f(a)", env2, nb, rep) / args.n * 1e9
        report(f"py_{name}_batch_{args.n}_ns", ns, "ns/element")
        if name in cpp:  # C++ per call, the result in registers
            report(f"py_{name}_batch_over_cpp_call", ns / cpp[name], "x")
        if name + "_batch" in cpp:  # C++ mapped over the same batch size, results stored in an array
            report(f"py_{name}_batch_over_cpp_batch", ns / cpp[name + "_batch"], "x")


if __name__ == "__main__":
    main()

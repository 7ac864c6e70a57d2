"""Compare two closed-loop dumps (tests/cross/closed_loop_dump.cpp): bit-identical or the largest difference."""

import sys

import numpy as np

a, b = (np.fromfile(p, dtype="<f8") for p in sys.argv[1:3])
if a.shape != b.shape:
    sys.exit(f"different sizes: {a.size} vs {b.size}")
same = np.array_equal(a.view(np.uint64), b.view(np.uint64))
finite = np.isfinite(a) & np.isfinite(b)
d = np.abs(a[finite] - b[finite])
scale = np.maximum(np.abs(a[finite]), 1e-300)
print(
    f"{sys.argv[3] if len(sys.argv) > 3 else ''}: {a.size} values, "
    + ("bit-identical" if same else f"{np.count_nonzero(a.view(np.uint64) != b.view(np.uint64))} differ")
    + f", largest abs diff {d.max():.3e}, largest rel diff {(d / scale).max():.3e}"
)

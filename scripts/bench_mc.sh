#!/bin/bash
# Monte Carlo throughput of the Bennu campaign (issue 14 item 3), for the quiet machine (`make bench-mc`):
#  - T1 vs T2: RUNS runs on 1 worker against 2*RUNS on 2 (Dask worker processes, then threads of one
#    process without Dask), each run's split (C++ loop, Python, Dask/idle), the loop's slowdown with two;
#  - the whole `tse3gnc mc bennu --runs CAMPAIGN --workers 2` command (processes and threads): wall, CPU
#    (user+sys with its worker processes), startup, statistics and the shares.
# Every part prints the load average; the first line names the CPU. Figures: docs/benchmarks.md.
# Usage: scripts/bench_mc.sh [RUNS=60] [CAMPAIGN=1000] [MODES=processes,threads]
# Environment: PY (default .venv/bin/python: the installed package, `make py`); for a developer module
# PYTHONPATH=$PWD/python TSE3GNC_CORE_DIR=<dir of _core*.so>.
set -euo pipefail
cd "$(dirname "$0")/.."
RUNS=${1:-60}
CAMPAIGN=${2:-1000}
MODES=${3:-processes,threads}
PY=${PY:-.venv/bin/python}
echo "# $(date -u +%FT%TZ) $(git rev-parse --short HEAD 2>/dev/null || true); $(nproc) cores;" \
     "$(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //'); load average $(cut -d' ' -f1-3 /proc/loadavg)"
/usr/bin/time -f "# bench_mc: wall %e s, CPU user %U s + sys %S s (with all child processes)" \
  "$PY" cpp/bench/bench_montecarlo.py --scenario bennu --runs "$RUNS" --threads --scaling '' \
  --campaign "$CAMPAIGN" --campaign-modes "$MODES"

#!/usr/bin/env bash
# Fresh-clone `make test`, timed part by part (docs/benchmarks.md, "Test-suite cost").
#
#   scripts/time_make_test.sh [REPO [REF]]   REPO: a path or URL (default: this checkout's repository),
#                                             REF: a commit or branch (default: the clone's HEAD)
# e.g. scripts/time_make_test.sh /work/main   (twice, for two runs; nothing else should be running)
#
# Clones REPO into a new /tmp/tse3gnc-time.XXXXXX/fresh, then runs `make sysdeps` and `make test TIMED=1`
# there, so the venv and every build are made from scratch (apt packages already installed are kept, as on
# a CI machine that has them). Prints the CPU, the load average at the start and at the end, the wall and
# CPU (user, sys) time of each part (the venv's packages, the module build, pytest, the sanitized build and
# its ctest, which run as two chains side by side), and the whole job's wall and CPU time. Each output
# line is prefixed with the seconds since the start; the full log is left in the clone folder (make_test.log).
set -euo pipefail

here=$(cd "$(dirname "$0")/.." && pwd)
repo=${1:-$here}
ref=${2:-HEAD}
work=$(mktemp -d /tmp/tse3gnc-time.XXXXXX)
git clone -q "$repo" "$work/fresh"
cd "$work/fresh"
git checkout -q "$ref"

log=$work/fresh/make_test.log
t0=$EPOCHREALTIME
stamp() {
  while IFS= read -r line; do
    printf '[%7.1f s] %s\n' "$(awk -v a="$EPOCHREALTIME" -v b="$t0" 'BEGIN { print a - b }')" "$line"
  done
}
{
  echo "== commit $(git rev-parse --short HEAD) ($(git log -1 --format=%cd --date=iso)), clone in $work/fresh"
  echo "== CPU:$(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2), $(nproc) cores, $(date -u '+%Y-%m-%d %H:%M UTC')"
  echo "== load average at the start: $(cut -d' ' -f1-3 /proc/loadavg)"
} | stamp | tee "$log"

status=0
for part in sysdeps; do
  TIMEFORMAT="== time of make $part: %R s wall | %U s user | %S s sys"
  { time make --no-print-directory "$part"; } 2>&1 | stamp | tee -a "$log" || status=1
done
TIMEFORMAT="== time of the whole make test (after sysdeps): %R s wall | %U s user | %S s sys"
{ time make --no-print-directory test TIMED=1; } 2>&1 | stamp | tee -a "$log" || status=1

{
  echo "== load average at the end: $(cut -d' ' -f1-3 /proc/loadavg)"
  echo "== total wall (sysdeps + make test): $(awk -v a="$EPOCHREALTIME" -v b="$t0" 'BEGIN { printf "%.0f", a - b }') s"
  [ "$status" = 0 ] && echo "== make test passed" || echo "== make test FAILED"
} | stamp | tee -a "$log"
echo "summary:"
grep -E "== (time of|load average|total wall|make test)" "$log" | sed 's/^/  /'
exit "$status"

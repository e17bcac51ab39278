#!/usr/bin/env bash
# The load test of the tests that signal, kill or stop processes (CTest labels "signal" and
# "mpi"): each must pass REPEAT times in a row (default 20) while a busy loop runs on every core,
# so that none of their asserts depends on the machine's load. Writes the log to
# scripts/stress-signal-mpi.log (committed: the last run's evidence) unless LOG says otherwise.
#   scripts/stress-signal-mpi.sh [BUILD_DIR]        (default build/, built with the tests)
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
repeat=${REPEAT:-20}
log=${LOG:-scripts/stress-signal-mpi.log}
cores=$(nproc)

loops=()
stop_loops() {
  for pid in "${loops[@]}"; do kill "$pid" 2>/dev/null || true; done
}
trap stop_loops EXIT
trap "exit 130" INT TERM  # the EXIT trap then stops the loops too
for _ in $(seq "$cores"); do
  (while :; do :; done) &
  loops+=("$!")
done

{
  echo "# scripts/stress-signal-mpi.sh $build: ctest -L 'signal|mpi' --repeat until-fail:$repeat"
  echo "# with ${#loops[@]} busy loops (one per core, $cores cores) running; $(date -u +%Y-%m-%dT%H:%M:%SZ)"
  echo "# load before: $(cut -d' ' -f1-3 /proc/loadavg)"
} | tee "$log"
start=$(date +%s)
status=0
ctest --test-dir "$build" -L 'signal|mpi' --repeat "until-fail:$repeat" --output-on-failure -j "$cores" 2>&1 |
  tee -a "$log" || status=$?  # pipefail: ctest's status
{
  echo "# load after: $(cut -d' ' -f1-3 /proc/loadavg); $(( $(date +%s) - start )) s; ctest status $status"
} | tee -a "$log"
exit "$status"

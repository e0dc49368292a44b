#!/usr/bin/env bash
# States/s of the distributed search, sortcheck-mpi, on 1, 2 and 4 ranks of this machine
# (the median of 3 runs each), beside sortcheck check's one process on the same search.
# states/s is the states over the search's own seconds (the summary's states_per_second;
# MPI's start-up is not in it). More ranks than cores share them: on a 2-core machine
# -np 4 measures the overhead of the exchanges, not a speed-up (docs/distributed.md).
#   bench/distributed.sh [SCENARIO [check options ...]]
# Default: examples/feasible-3-2.toml --semantics async --max-states 400000. Uses build/
# (BUILD_DIR=... for another); as root, export Open MPI's OMPI_ALLOW_RUN_AS_ROOT=1 and
# OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 first.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build=${BUILD_DIR:-$root/build}
[[ -x $build/sortcheck-mpi ]] || { echo "no $build/sortcheck-mpi: build with MPI first"; exit 2; }
if (($# == 0)); then
  set -- "$root/examples/feasible-3-2.toml" --semantics async --max-states 400000
fi

# One run's states/s and states (rank 0's summary); a check's exit status 0, 1 or 3 is a result.
rate() {
  local summary
  summary=$("$@" --json --quiet 2>/dev/null | tail -1) || true
  jq -r '"\(.states_per_second) \(.states) \(.result)"' <<<"$summary"
}
median() { sort -g | sed -n 2p; }  # Of three.

printf '%-22s %12s %10s %s\n' processes "states/s" states result
report() {  # LABEL COMMAND...: three runs, the median.
  local label=$1 runs
  shift
  runs=$(for _ in 1 2 3; do rate "$@"; done)
  printf '%-22s %12.0f %10s %s\n' "$label" "$(cut -d' ' -f1 <<<"$runs" | median)" \
    "$(head -1 <<<"$runs" | cut -d' ' -f2)" "$(head -1 <<<"$runs" | cut -d' ' -f3)"
}
report "sortcheck check" "$build/sortcheck" check "$@"
for np in 1 2 4; do
  report "sortcheck-mpi -np $np" mpirun --oversubscribe -np "$np" "$build/sortcheck-mpi" check "$@"
done
echo "cores: $(nproc); ranks beyond them share cores (overhead, not speed-up)"

#!/usr/bin/env bash
# The figures of searching beyond one process and beyond exact, side by side in one run:
# states/s of the distributed search on 1, 2 and 4 ranks (bench/distributed.sh, with its
# default scenario), then states/s and bytes per state of the exact, hash-compaction and
# bitstate stores (the benchmark explore_stores: the async §4 example up to 2 M states,
# bitstate 2^27 bits). Medians of 3. As root, export Open MPI's OMPI_ALLOW_RUN_AS_ROOT=1
# and OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 first. Uses build/ (BUILD_DIR=... for another).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build=${BUILD_DIR:-$root/build}
[[ -x $build/sortcheck_bench ]] || { echo "no $build/sortcheck_bench: build first"; exit 2; }

echo "== distributed exact search (docs/distributed.md)"
BUILD_DIR=$build "$root/bench/distributed.sh"
echo
echo "== visited sets (docs/approximate.md): async §4, 2,000,000 states"
"$build/sortcheck_bench" --benchmark_filter='^explore_stores/' --benchmark_format=json 2>/dev/null |
  jq -r '.benchmarks[0] as $b
    | (["store", "states/s", "bytes/state"] | @tsv),
      (["exact", "hash_compaction", "bitstate"][] as $s
        | [$s, ($b["states_per_second_" + $s] | floor), ($b["bytes_per_state_" + $s] * 10 | round / 10)]
        | @tsv)' | column -t

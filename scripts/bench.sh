#!/usr/bin/env bash
# Builds the benchmarks in Release (build-bench/) and runs them five times, printing the
# mean, median, standard deviation and coefficient of variation of each case: quote the median.
# Extra arguments go to sortcheck_bench, e.g. --benchmark_filter=async.
set -euo pipefail

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${root}/build-bench"

cmake -S "${root}" -B "${build}" -G Ninja -DCMAKE_BUILD_TYPE=Release -DSORTCHECK_BUILD_TESTS=OFF
ninja -C "${build}" sortcheck_bench
"${build}/sortcheck_bench" --benchmark_repetitions=5 --benchmark_report_aggregates_only=true "$@"

#!/usr/bin/env bash
# Builds the libFuzzer targets with clang in build-fuzz/ (SORTCHECK_FUZZ=ON) and runs them
# (docs/fuzzing.md).
#   scripts/fuzz.sh [SECONDS]        each target for SECONDS (default 60), from a scratch copy
#                                    of its seed corpus in build-fuzz/run/TARGET/; as many
#                                    targets at once as there are cores, each on its own
#   scripts/fuzz.sh --regressions    each reproducer under tests/fuzz/regressions/TARGET/ once
#                                    (every one must pass)
# Exits 1 if any target crashes, leaks, hangs or runs out of memory (or any reproducer fails),
# naming the input that did.
set -euo pipefail
cd "$(dirname "$0")/.."

mode=fuzz
seconds=60
case ${1:-} in
  --regressions) mode=regressions ;;
  "") ;;
  *[!0-9]* | 0) echo "usage: scripts/fuzz.sh [SECONDS | --regressions]" >&2; exit 2 ;;
  *) seconds=$1 ;;
esac

dir=build-fuzz
# Debug keeps the asserts; -O1 keeps the runs fast enough.
cmake -S . -B "$dir" -G Ninja -DCMAKE_CXX_COMPILER=clang++-14 -DCMAKE_BUILD_TYPE=Debug \
  -DCMAKE_CXX_FLAGS_DEBUG="-O1 -g" -DSORTCHECK_FUZZ=ON -DSORTCHECK_BUILD_TESTS=OFF \
  -DSORTCHECK_BUILD_BENCH=OFF > /dev/null
cmake --build "$dir" -j2 --target fuzzers

export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
export ASAN_SYMBOLIZER_PATH=${ASAN_SYMBOLIZER_PATH:-$(command -v llvm-symbolizer-14 || true)}
targets=(scenario family replay)
declare -A dict=([scenario]=toml.dict [family]=toml.dict [replay]=replay.dict)
flags=(-rss_limit_mb=4096 -timeout=25)
failed=()

if [[ $mode == regressions ]]; then
  shopt -s nullglob
  for t in "${targets[@]}"; do
    for f in tests/fuzz/regressions/"$t"/*; do
      if TMPDIR=$PWD/$dir "$dir/tests/fuzz/fuzz_$t" "${flags[@]}" "$f" > "$dir/regression.log" 2>&1; then
        echo "fuzz: $f: passes"
      else
        echo "fuzz: $f: FAILS"; grep -E "^(SUMMARY|==[0-9]+==ERROR)|runtime error" "$dir/regression.log" | head -3
        failed+=("$f")
      fi
    done
  done
  shopt -u nullglob
else
  # libFuzzer runs one process: one target a core at a time, each still with SECONDS of a
  # whole core (three targets on two cores end in two rounds instead of three).
  fuzz_one() {
    local t=$1 run=$dir/run/$1
    if TMPDIR=$PWD/$run/tmp "$dir/tests/fuzz/fuzz_$t" "${flags[@]}" -max_total_time="$seconds" \
        -print_final_stats=1 -dict="tests/fuzz/${dict[$t]}" -artifact_prefix="$run/" \
        "$run/corpus" > "$run/fuzz.log" 2>&1; then
      echo ok > "$run/status"
    else
      echo failed > "$run/status"
    fi
  }
  jobs_max=$(nproc)
  for t in "${targets[@]}"; do
    # A fresh scratch copy: the fuzzer adds to its corpus, never to the tracked one.
    run=$dir/run/$t
    rm -rf "$run" && mkdir -p "$run/tmp" && cp -r "tests/fuzz/corpus/$t" "$run/corpus"
    echo "fuzz: $t for ${seconds}s (log: $run/fuzz.log)"
    while (($(jobs -rp | wc -l) >= jobs_max)); do wait -n || true; done
    fuzz_one "$t" &
  done
  wait
  for t in "${targets[@]}"; do
    run=$dir/run/$t
    if [[ $(cat "$run/status" 2>/dev/null) == ok ]]; then
      echo "fuzz: $t: $(grep -E "^stat::number_of_executed_units|^#[0-9]+.*DONE" "$run/fuzz.log" | tail -2 | tr '\n' ' ')"
    else
      echo "fuzz: $t FAILED"; grep -E "^(SUMMARY|==[0-9]+==ERROR)|runtime error|^artifact_prefix|Test unit written" "$run/fuzz.log" | head -5
      failed+=("$t")
    fi
  done
fi

if ((${#failed[@]})); then
  echo "fuzz: failed: ${failed[*]}"
  exit 1
fi
echo "fuzz: no crash, leak, hang or out-of-memory"

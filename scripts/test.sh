#!/usr/bin/env bash
# Installs the dependencies, builds, and runs every test.
#   scripts/test.sh             Release build in build/
#   scripts/test.sh --sanitize  Debug build (asserts on) by clang 14 with AddressSanitizer and
#                               UBSan in build-sanitize/, at -O1 -g (the usual advice for ASan:
#                               some four times faster than -O0; frame pointers and debug
#                               information kept). Being clang's, it is also the second
#                               compiler's build and suite (docs/fuzzing.md), benchmarks
#                               built too; GCC's is the Release build above.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh

dir=build
flags=(-DCMAKE_BUILD_TYPE=Release)
if [[ ${1:-} == --sanitize ]]; then
  dir=build-sanitize
  flags=(-DCMAKE_CXX_COMPILER=clang++-14 -DCMAKE_BUILD_TYPE=Debug "-DCMAKE_CXX_FLAGS_DEBUG=-O1 -g"
    -DSORTCHECK_SANITIZE=ON)
  export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
  export ASAN_SYMBOLIZER_PATH=${ASAN_SYMBOLIZER_PATH:-$(command -v llvm-symbolizer-14 || true)}
fi
cmake -S . -B "$dir" -G Ninja "${flags[@]}"
cmake --build "$dir"
ctest --test-dir "$dir" --output-on-failure -j "$(nproc)"

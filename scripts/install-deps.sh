#!/usr/bin/env bash
# Installs sortcheck's build and test dependencies from Debian packages.
# Safe to rerun: apt-get skips what is already installed.
set -euo pipefail

packages=(
  build-essential cmake ninja-build
  libboost-graph-dev
  libgtest-dev libgmock-dev
  libfmt-dev
  libtomlplusplus-dev
  libcli11-dev
  nlohmann-json3-dev
  libcpp-httplib-dev   # the HTTP server of `sortcheck explore` (cli/explore.cpp)
  libxxhash-dev        # XXH3, the checkpoints' checksum (checker/checkpoint.cpp)
  libbenchmark-dev
  gnuplot-nox          # scripts/figure2.sh draws the §5 reproduction
  python3-jsonschema   # tests/cli/trace_schema_test.py validates the JSON traces
  jq                   # scripts/update-pins.sh and findings.sh read the JSON summaries
  chromium             # tests/cli/html_view_test.py renders the HTML viewer headless
  graphviz             # renders --graph output (dot -Tsvg), tested
  man-db               # man (and groff) render the generated man pages (tests/cli/man_test.sh)
  dpkg-dev             # dpkg-shlibdeps, for the .deb's dependencies (scripts/package-check.sh)
  clang-14             # the second compiler CI builds with, and the fuzzers' (scripts/fuzz.sh)
  libclang-rt-14-dev   # libFuzzer and the sanitizer runtimes for clang
  llvm-14              # llvm-symbolizer, for the fuzzers' stack traces
  openmpi-bin          # mpirun, for sortcheck-mpi and its tests (docs/distributed.md)
  libopenmpi-dev       # MPI headers and libraries; sortcheck-mpi is built only when found
)
# Node.js and npm: tests/cli/explore_browser_test.sh drives `sortcheck explore` in Chromium
# by puppeteer-core from npm. A Node.js already installed with its own npm (one that
# conflicts with Debian's npm package) will do.
if ! command -v node >/dev/null || ! command -v npm >/dev/null; then packages+=(nodejs npm); fi

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done

if ((${#missing[@]} == 0)); then
  echo "install-deps: all ${#packages[@]} packages present"
  exit 0
fi

sudo=""
if [[ $(id -u) -ne 0 ]]; then sudo="sudo"; fi
echo "install-deps: installing ${missing[*]}"
$sudo apt-get update -qq
DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"

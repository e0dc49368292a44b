#!/usr/bin/env bash
# Draws docs/figures/figure1.{dot,svg}: the agent state diagram (Lin & Hsu Fig. 1) read off
# the model by `sortcheck figure1`, every strategy set under async (one event per action,
# so each arrow's label is its cause) on small scenarios explored whole.
# Usage: scripts/figure1.sh [SORTCHECK] [--check]   (SORTCHECK: the binary, build/sortcheck by
# default; --check: fail if the committed DOT differs from what the model draws now)
set -euo pipefail
cd "$(dirname "$0")/.."
bin="$(realpath "${1:-build/sortcheck}")"
dot_file=docs/figures/figure1.dot
new=$(mktemp)
trap 'rm -f "$new"' EXIT
"$bin" figure1 examples/single-large.toml examples/small-objects.toml \
  tests/data/two-on-a-line.toml tests/data/two-objects-one-finder.toml \
  --semantics async --max-states 400000 > "$new"
if [[ "${2:-}" == "--check" ]]; then
  diff -u "$dot_file" "$new" || { echo "figure1: $dot_file is stale: run scripts/figure1.sh" >&2; exit 1; }
  exit 0
fi
cp "$new" "$dot_file"
dot -Tsvg "$dot_file" -o docs/figures/figure1.svg
echo "wrote $dot_file and docs/figures/figure1.svg"

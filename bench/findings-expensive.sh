#!/usr/bin/env bash
# Runs every documented command marked `# expect (bench):` in README.md and docs/*.md (those
# too long for the test suite), with the rest of tests/cli/findings_test.py (the cheap
# `# expect:` lines, `scripts/findings.sh --check`, the sections without a command), and
# writes what they gave, with the date, commit and machine, to bench/results/findings-expensive.md.
#   bench/findings-expensive.sh [BIN]    (default build/sortcheck; some 20 minutes on 2 cores: the
#                                         unreduced §4 priority search alone takes 6 on two threads)
# The expensive tables of docs/findings.md are rerun by `scripts/findings.sh --check --all`.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
bin=${1:-$root/build/sortcheck}
out=$root/bench/results/findings-expensive.md
mkdir -p "$(dirname "$out")"
start=$(date +%s)
status=0
result=$(python3 "$root/tests/cli/findings_test.py" "$bin" "$root" --all 2>&1) || status=$?
{
  echo "# Documented figures, every one checked (bench/findings-expensive.sh)"
  echo
  echo "$(date -u '+%Y-%m-%d %H:%M UTC'), commit $(git -C "$root" rev-parse --short HEAD 2>/dev/null || echo unknown), $(nproc) cores, $(($(date +%s) - start)) s:"
  echo
  echo '```'
  echo "$result"
  echo '```'
} >"$out"
cat "$out"
exit "$status"

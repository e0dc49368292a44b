#!/usr/bin/env bash
# The man pages the build writes (sortcheck help-export man, mpi-man), compressed or not,
# render without a groff warning, also in a narrow or a wide terminal, and show check's
# options as man prints them.
# Usage: man_test.sh PAGE...
set -uo pipefail
for page; do
  warnings=$(zcat -f "$page" | groff -man -Tutf8 -ww -z 2>&1)
  for width in 50 80 140; do warnings+=$(MANWIDTH=$width man -l "$page" 2>&1 >/dev/null); done
  [[ -z $warnings ]] || { echo "FAIL: $page: $warnings"; exit 1; }
  grep -q -- '--strategy all|base' <<< "$(man -l "$page")" || { echo "FAIL: $page: no --strategy"; exit 1; }
done
echo "1 passed, 0 failed"

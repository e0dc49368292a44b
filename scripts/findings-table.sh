#!/usr/bin/env bash
# Prints the verdict table of docs/findings.md: every strategy set on a scenario, under
# sync, sync --latency 2 and async, for the paper's deadlock configuration
# (--property safety,deadlock,stuck) and for getting stuck (--property safety,stuck), each
# property list named on the command line so that a change of defaults leaves the table
# true; with the command, verdict, rule, states, depth, reduction and seconds.
# Usage: scripts/findings-table.sh [scenario] [build-dir] [extra check options...]
set -euo pipefail
cd "$(dirname "$0")/.."
scenario="${1:-examples/paper-section4.toml}"
bin="${2:-build}/sortcheck"
shift $(( $# > 2 ? 2 : $# ))
field() { jq -r ".$1 // empty" <<<"$2"; }  # One key of the summary's JSON.

echo "| command | result | rule | states | depth | reduction | seconds |"
echo "|---|---|---|---|---|---|---|"
for strategy in base detection priority feasible; do
  for semantics in "sync" "sync --latency 2" "async"; do
    for props in "--property safety,deadlock,stuck" "--property safety,stuck"; do
      cmd="sortcheck check $scenario --strategy $strategy --semantics $semantics $props"
      # shellcheck disable=SC2086
      json=$("$bin" check "$scenario" --strategy "$strategy" --semantics $semantics $props \
             --quiet --json "$@" | tail -n 1) || true
      rule=$(field rule "$json"); [[ -z $rule ]] && rule="-"
      printf '| `%s` | %s | %s | %s | %s | %s | %.2f |\n' "$cmd" "$(field result "$json")" "$rule" \
        "$(field states "$json")" "$(field depth "$json")" "$(field reduction "$json")" \
        "$(field seconds "$json")"
    done
  done
done

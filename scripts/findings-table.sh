#!/usr/bin/env bash
# Prints the verdict table of docs/findings.md: every strategy set on a scenario, under
# sync, sync --latency 2 and async, with the command, verdict, states and seconds.
# Usage: scripts/findings-table.sh [scenario] [build-dir] [extra check options...]
set -euo pipefail
cd "$(dirname "$0")/.."
scenario="${1:-examples/paper-section4.toml}"
bin="${2:-build}/sortcheck"
shift $(( $# > 2 ? 2 : $# ))
field() { jq -r ".$1 // empty" <<<"$2"; }  # One key of the summary's JSON.

echo "| command | result | rule | states | depth | seconds |"
echo "|---|---|---|---|---|---|"
for strategy in base detection priority feasible; do
  for semantics in "sync" "sync --latency 2" "async"; do
    for props in "" "--property safety,stuck"; do
      [[ -n $props && $strategy != detection ]] && continue  # Default properties say it all.
      cmd="sortcheck check $scenario --strategy $strategy --semantics $semantics${props:+ $props}"
      # shellcheck disable=SC2086
      json=$("$bin" check "$scenario" --strategy "$strategy" --semantics $semantics $props \
             --quiet --json "$@" | tail -n 1) || true
      rule=$(field rule "$json"); [[ -z $rule ]] && rule="-"
      printf '| `%s` | %s | %s | %s | %s | %.2f |\n' "$cmd" "$(field result "$json")" "$rule" \
        "$(field states "$json")" "$(field depth "$json")" "$(field seconds "$json")"
    done
  done
done

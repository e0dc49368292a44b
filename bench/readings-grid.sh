#!/usr/bin/env bash
# The verdict grid of issue 22: how the two readings added for it (delivery=inbox, and
# detection=ideal for --strategy detection) change the async verdicts, states and cost.
# One cell per example x strategy set x reading:
#   examples/paper-section4.toml  (--property safety,stuck,termination)
#   examples/infeasible-4-4.toml  (--property safety,stuck)
#   examples/feasible-3-2.toml    (--property safety,stuck)
# under --strategy base, detection, priority, feasible, each with the default readings and
# with --variant delivery=inbox; detection also with --variant detection=ideal and with
# both, and with timer=any-step (docs/reduction.md "Detection's clock"), alone and with inbox. Each cell is one single-threaded check, run one after another (never two at once):
#   BIN check F --semantics async --strategy S --property P [--variant ...]
#       --threads 1 --time-limit T --memory-limit 16000 --json --quiet
# and the table is read from its last line (the JSON summary). Exit 0/1/3 (holds, violated,
# incomplete) are results; any other exit, or a missing summary, is recorded as an error.
# A cell that reaches T is a result: incomplete (its bound named), never holds.
# GRID_SET=five-agents runs instead the five-agent cells of issue 22's last grid:
# tests/data/five-agents-async.toml and bench/scenarios/five-agents-four-objects.toml,
# --property safety,stuck, each set, the defaults and delivery=inbox. GRID_THREADS=N runs
# each cell on N threads (default 1; with 2 or more the counterexample race runs beside the
# breadth-first search, and the table's `found by` column says which search found it).
#   bench/readings-grid.sh [BIN [T [OUT [COMMIT]]]]
# BIN the sortcheck binary (default build/sortcheck), T the time limit per cell in seconds
# (default 300), OUT the markdown table (default bench/results/readings-grid.md), COMMIT the
# binary's commit for the header (default "unknown"; a copied binary cannot tell its own).
# Relative paths are taken from the current directory; the cells run from the repository
# root. Progress goes to stderr, one line per cell. Needs jq.
set -euo pipefail

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
abspath() { case $1 in /*) printf '%s\n' "$1" ;; *) printf '%s\n' "$PWD/$1" ;; esac; }
bin=$(abspath "${1:-$root/build/sortcheck}")
limit=${2:-300}
grid=${GRID_SET:-four-agents}
threads=${GRID_THREADS:-1}
[[ $grid == four-agents || $grid == five-agents ]] || { echo "readings-grid: GRID_SET is four-agents or five-agents" >&2; exit 2; }
[[ $threads =~ ^[1-9][0-9]*$ ]] || { echo "readings-grid: bad GRID_THREADS '$threads'" >&2; exit 2; }
default_out=$root/bench/results/readings-grid.md
[[ $grid == five-agents ]] && default_out=$root/bench/results/five-agents-grid.md
out=$(abspath "${3:-$default_out}")
commit=${4:-unknown}

[[ -x $bin ]] || { echo "readings-grid: no executable $bin (build first, or pass the binary)" >&2; exit 2; }
command -v jq >/dev/null || { echo "readings-grid: needs jq" >&2; exit 2; }
[[ $limit =~ ^[0-9]+([.][0-9]+)?$ ]] || { echo "readings-grid: bad time limit '$limit'" >&2; exit 2; }
cd "$root"
mkdir -p "$(dirname "$out")"

loadavg() { uptime | sed 's/.*load average[s]*: *//'; }
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

examples=(examples/paper-section4.toml examples/infeasible-4-4.toml examples/feasible-3-2.toml)
declare -A props=(
  [examples/paper-section4.toml]=safety,stuck,termination
  [examples/infeasible-4-4.toml]=safety,stuck
  [examples/feasible-3-2.toml]=safety,stuck
)
if [[ $grid == five-agents ]]; then
  examples=(tests/data/five-agents-async.toml bench/scenarios/five-agents-four-objects.toml)
  props=([tests/data/five-agents-async.toml]=safety,stuck
    [bench/scenarios/five-agents-four-objects.toml]=safety,stuck)
fi
strategies=(base detection priority feasible)
# Readings as space-separated KEY=VALUE lists ("" = the defaults).
readings_for() {
  printf '%s\n' "" "delivery=inbox"
  [[ $grid == five-agents ]] && return 0
  [[ $1 == detection ]] && printf '%s\n' "detection=ideal" "delivery=inbox detection=ideal" \
    "timer=any-step" "delivery=inbox timer=any-step"
  return 0
}

start_date=$(date -u '+%Y-%m-%d %H:%M:%S UTC')
start_load=$(loadavg)
start_s=$(date +%s)
total=0
for f in "${examples[@]}"; do
  for s in "${strategies[@]}"; do
    while IFS= read -r _; do total=$((total + 1)); done < <(readings_for "$s")
  done
done

rows=()
errors=()
n=0
for f in "${examples[@]}"; do
  p=${props[$f]}
  for s in "${strategies[@]}"; do
    while IFS= read -r reading; do
      n=$((n + 1))
      variants=()
      for kv in $reading; do variants+=(--variant "$kv"); done
      label=${reading:-defaults}
      label=${label// /, }
      cmd=("$bin" check "$f" --semantics async --strategy "$s" --property "$p" "${variants[@]}"
        --threads "$threads" --time-limit "$limit" --memory-limit 16000 --json --quiet)
      t0=$(date +%s.%N)
      rc=0
      # A hard stop well past the checker's own bound, in case it never returns (exit 124).
      timeout --kill-after=30 "$(awk -v t="$limit" 'BEGIN { printf "%d", t + 120 }')" \
        "${cmd[@]}" >"$tmp/out" 2>"$tmp/err" </dev/null || rc=$?
      wall=$(awk -v a="$t0" -v b="$(date +%s.%N)" 'BEGIN { printf "%.1f", b - a }')
      summary=$(tail -n 1 "$tmp/out")
      ok=0
      if [[ $rc == 0 || $rc == 1 || $rc == 3 ]] && jq -e 'type == "object" and has("result")' \
        >/dev/null 2>&1 <<<"$summary"; then
        ok=1
        # The summary's readings must be the ones asked for.
        for kv in $reading; do
          got=$(jq -r --arg k "${kv%%=*}" '.readings[$k] // "?"' <<<"$summary")
          if [[ $got != "${kv#*=}" ]]; then
            ok=0
            errors+=("$f $s $label: summary reads ${kv%%=*}=$got")
          fi
        done
      fi
      if ((ok)); then
        row=$(jq -r --arg f "$f" --arg s "$s" --arg r "$label" '
          def mb: . * 10 | round / 10;
          def secs: . * 100 | round / 100;
          [ $f, $s, $r,
            (.result + (if .result == "incomplete" and .bound then " (" + .bound + ")" else "" end)),
            (.property // "-"), (.states | tostring), (.transitions | tostring),
            (.seconds | secs | tostring), (.peak_memory_mb | mb | tostring), (.reduction // "-"),
            (.race.found_by // "-") ]
          | "| " + join(" | ") + " |"' <<<"$summary")
        verdict=$(jq -r '.result + (if .property then " (" + .property + ")" else "" end)' <<<"$summary")
      else
        why=$(tail -n 1 "$tmp/err" | tr '|' '/' | cut -c1-200)
        [[ $rc == 0 || $rc == 1 || $rc == 3 ]] && why="no JSON summary on the last line${why:+; stderr: $why}"
        errors+=("$f $s $label: exit $rc${why:+: $why}")
        row="| $f | $s | $label | error (exit $rc) | - | - | - | $wall | - | - | - |"
        verdict="error (exit $rc)"
      fi
      rows+=("$row")
      printf '[%2d/%d] %-30s %-9s %-33s %-26s %6ss  (load %s)\n' "$n" "$total" "$f" "$s" "$label" \
        "$verdict" "$wall" "$(loadavg)" >&2
    done < <(readings_for "$s")
  done
done

end_s=$(date +%s)
end_load=$(loadavg)
elapsed=$((end_s - start_s))
{
  if [[ $grid == five-agents ]]; then
    echo "# Issue 22: the five-agent async cells, in both delivery readings"
  else
    echo "# Issue 22: the async verdict grid under its readings"
  fi
  echo
  echo "Run $start_date on \`$(uname -n)\`, nproc $(nproc), sortcheck commit $commit," \
    "time limit ${limit} s per cell, memory limit 16000 MB, $threads thread(s), cells one after another;" \
    "load average (1, 5, 15 min) at start $start_load, at end $end_load;" \
    "total wall time ${elapsed} s ($((elapsed / 60)) min $((elapsed % 60)) s), $total cells."
  echo
  echo "Each cell: \`sortcheck check F --semantics async --strategy S --property P [--variant K=V ...]" \
    "--threads $threads --time-limit $limit --memory-limit 16000 --json --quiet\`, P = safety,stuck,termination" \
    "for paper-section4, safety,stuck otherwise. \`incomplete\` is a bound stopping the search (never holds);" \
    "seconds and peak MB are the checker's own (an error row's seconds are wall time)."
  echo
  echo "| example | strategy | readings | result | violated property | states | transitions | seconds | peak MB | reduction | found by |"
  echo "|---|---|---|---|---|---:|---:|---:|---:|---|---|"
  printf '%s\n' "${rows[@]}"
  if ((${#errors[@]})); then
    echo
    echo "Errors:"
    printf -- '- %s\n' "${errors[@]}"
  fi
} >"$out"
echo "readings-grid: $total cells in ${elapsed} s, table in $out" >&2

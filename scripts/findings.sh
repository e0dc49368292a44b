#!/usr/bin/env bash
# Regenerates the tables of docs/findings.md from the commands that produce them.
#
# Each such table stands between two markers in the document,
#     <!-- findings.sh: NAME -->
#     ...the table...
#     <!-- /findings.sh -->
# and NAME has a generator here (gen_NAME below): a function that runs sortcheck and prints
# the markdown table. A table holds only deterministic figures (verdicts, rules, states,
# depth, counts), never seconds, states per second or memory, so a rerun on any machine
# gives it byte for byte; a search bounded for the table is bounded by --max-states, never
# by time.
#
# Cheap generators take seconds; the expensive ones take minutes (whole-family sweeps, the
# large async searches) and, when they run, also write their table with the date, machine,
# load and commit to bench/results/findings-NAME.md (readings-grid: bench/readings-grid.sh's
# own bench/results/readings-grid.md). Without --all the document's expensive tables are
# taken from those committed files, so the document shows the committed output.
# readings-grid is the one table whose cells are bounded by time (bench/readings-grid.sh,
# 120 s a cell): it shows no figure of a cell the bound stopped, but a search that completes
# near the bound may not complete on a slower machine.
#
#   scripts/findings.sh [NAME...]          rewrite the cheap tables in place (and the expensive
#                                          ones from bench/results/), or only the NAMEs given
#   scripts/findings.sh --check [NAME...]  regenerate into a temporary copy and diff it against
#                                          the document: exit 1 on a difference
#   scripts/findings.sh --all ...          run the expensive generators too (minutes each)
#   scripts/findings.sh --list             the generators, cheap or expensive, with their time
#   --sortcheck PATH (or SORTCHECK=PATH)   the binary (default build/sortcheck)
#
# Exit status: 0 done (--check: no difference), 1 a difference (--check), 2 bad usage, a
# marker without a generator or the reverse, or a check that failed (its message printed).
# Needs jq. tests/cli/findings_test.py runs `--check` in the suite.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
abspath() { case $1 in /*) printf '%s\n' "$1" ;; *) printf '%s\n' "$PWD/$1" ;; esac; }
die() { echo "findings.sh: $*" >&2; exit 2; }

# name|class|about how many seconds it took on the shared 2-core machine|what it is
generators=(
  "claims-paper-section4|cheap|95|each claim, each set, paper-section4: sync latency 1-3, async <= 1,000,000 states"
  "claims-single-large|cheap|10|the same on single-large"
  "claims-search-first|cheap|4|each claim, each set, both examples, sync, --variant module-order=search-first"
  "verdicts-paper-section4|cheap|12|safety,deadlock,stuck and safety,stuck, each set, paper-section4"
  "verdicts-infeasible-4-4|cheap|13|the same on infeasible-4-4"
  "readings-4x2|expensive|75|the 4x2 family, every claim, under ten readings"
  "columns-5x3-three|expensive|250|the five-columns three-object family under three readings"
  "columns-5x3|cheap|2|the five-columns two-object family, every claim"
  "property-all|cheap|2|--property all, every example, each set"
  "quadrants-4x2|cheap|4|the 4x2 family sweep, every property"
  "claims-4x2-o2|expensive|265|fact1, lemma1, theorem1 over the 336 two-object scenarios, latency 1 and 2"
  "claims-4x2-o3|cheap|3|the same over the 2,240 three-object scenarios, latency 1"
  "messages|cheap|1|the messages of a shortest finishing run (--witness), paper-section4"
  "all-examples|cheap|26|safety,deadlock,stuck on every example: sync, latency 2, async unreduced"
  "por-audit|cheap|11|the reduction against the unreduced search (--audit), the examples that finish fast"
  "por-audit-large|expensive|245|the same on bench/scenarios/line4-* and priority on infeasible-4-4"
  "async-questions|expensive|175|the async verdicts the reduced search settles on paper-section4 and infeasible-4-4"
  "readings-grid|expensive|2700|bench/readings-grid.sh at 120 s a cell: the async grid by reading"
)

mode="write"
all=0
list=0
names=()
SORTCHECK=${SORTCHECK:-$root/build/sortcheck}
while (($#)); do
  case $1 in
    --check) mode=check ;;
    --all) all=1 ;;
    --list) list=1 ;;
    --sortcheck) (($# >= 2)) || die "--sortcheck needs a path"; SORTCHECK=$2; shift ;;
    --sortcheck=*) SORTCHECK=${1#*=} ;;
    -h | --help) sed -n '2,/^set -euo/p' "${BASH_SOURCE[0]}" | sed '$d; s/^# \{0,1\}//'; exit 0 ;;
    -*) die "unknown option $1 (--check, --all, --list, --sortcheck PATH)" ;;
    *) names+=("$1") ;;
  esac
  shift
done

declare -A class about
order=()
for g in "${generators[@]}"; do
  IFS='|' read -r name cls secs text <<<"$g"
  class[$name]=$cls
  about[$name]="$secs s: $text"
  order+=("$name")
done
if ((list)); then
  for name in "${order[@]}"; do printf '%-24s %-9s ~%s\n' "$name" "${class[$name]}" "${about[$name]}"; done
  exit 0
fi
for name in "${names[@]}"; do [[ -n ${class[$name]:-} ]] || die "no generator '$name' (--list)"; done

SORTCHECK=$(abspath "$SORTCHECK")
[[ -x $SORTCHECK ]] || die "no executable $SORTCHECK (build it, or pass --sortcheck PATH / SORTCHECK=PATH)"
command -v jq >/dev/null || die "needs jq"
cd "$root"
doc=docs/findings.md
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

# --- helpers -----------------------------------------------------------------------------

# sc ARGS...: one check's JSON summary (the last line of --json); a property the checker
# refuses under these semantics (the sync-clock claims under async) gives
# {"result":"does not apply"}. Any other failure stops the script.
sc() {
  local out rc=0
  out=$("$SORTCHECK" check "$@" --json --quiet 2>"$tmp/stderr") || rc=$?
  if ((rc == 2)) && grep -q "do not apply" "$tmp/stderr"; then
    echo '{"result":"does not apply"}'
    return 0
  fi
  if ((rc != 0 && rc != 1 && rc != 3)) || ! jq -e 'has("result")' >/dev/null 2>&1 <<<"${out##*$'\n'}"; then
    echo "findings.sh: sortcheck check $* exited $rc: $(tail -n 3 "$tmp/stderr")" >&2
    return 1
  fi
  printf '%s\n' "${out##*$'\n'}"
}

# sweep FAMILY ARGS...: the sweep's JSON matrix (failing scenarios written under $tmp).
sweep() {
  local rc=0
  "$SORTCHECK" sweep "$@" --threads 1 --quiet --json --out "$tmp/sweep-out" >"$tmp/sweep.json" \
    2>"$tmp/stderr" || rc=$?
  if ((rc != 0 && rc != 1 && rc != 3)) || ! jq -e 'has("cells")' "$tmp/sweep.json" >/dev/null 2>&1; then
    echo "findings.sh: sortcheck sweep $* exited $rc: $(tail -n 3 "$tmp/stderr")" >&2
    return 1
  fi
  cat "$tmp/sweep.json"
}

# family FILE NAME KEY=LINE...: a copy of a family file under $tmp with its name, and lines
# of its [family] table replaced or added (KEY = ... after `semantics`).
family() {
  local src=$1 name=$2 out="$tmp/$2.toml" kv key
  shift 2
  sed -e "s/^name = .*/name = \"$name\"/" "$src" >"$out"
  for kv in "$@"; do
    key=${kv%%=*}
    if grep -q "^$key = " "$out"; then
      awk -v k="$key" -v l="$key = ${kv#*=}" '$0 ~ "^" k " = " { print l; next } { print }' "$out" >"$out.new"
    else
      awk -v l="$key = ${kv#*=}" '{ print } /^semantics = / { print l }' "$out" >"$out.new"
    fi
    mv "$out.new" "$out"
  done
  printf '%s\n' "$out"
}

# commas N: 1234567 -> 1,234,567.
commas() {
  local n=$1 s=""
  while ((${#n} > 3)); do s=",${n: -3}$s"; n=${n:0:${#n}-3}; done
  printf '%s%s' "$n" "$s"
}

# cell JSON: "holds (32)", "violated (7)", "incomplete (1,000,000)", "does not apply".
cell() {
  local result states
  result=$(jq -r .result <<<"$1")
  [[ $result == "does not apply" ]] && { printf 'does not apply'; return; }
  states=$(jq -r .states <<<"$1")
  printf '%s (%s)' "$result" "$(commas "$states")"
}

# jq's commas: 1234567 -> "1,234,567".
jqc='def commas: tostring | if length > 3 then (.[:-3] | commas) + "," + .[-3:] else . end; '

# smallest FILE: the scenario number in the name of a failing scenario the sweep wrote.
smallest() { sed -n "s/^name = '.*-\([0-9]*\)'$/\1/p" "$1"; }

strategies=(base detection priority feasible)
claims=(termination fact1 lemma1 theorem1 theorem2)
examples=(paper-section4 feasible-3-2 feasible-3-4 infeasible-4-4 small-objects single-large)

# --- the generators ----------------------------------------------------------------------

# Each claim on its own, each set, under sync with latency 1, 2 and 3 and under async
# bounded at a million states (default reduction: por where the property allows it).
claims_table() {
  local f=examples/$1.toml p s row j
  echo "| claim | strategy | sync | sync, latency 2 | sync, latency 3 | async, ≤ 1,000,000 states |"
  echo "|---|---|---|---|---|---|"
  for p in "${claims[@]}"; do
    for s in "${strategies[@]}"; do
      row="| \`$p\` | \`$s\`"
      for d in 1 2 3; do
        j=$(sc "$f" --strategy "$s" --semantics sync --latency "$d" --property "$p")
        row+=" | $(cell "$j")"
      done
      j=$(sc "$f" --strategy "$s" --semantics async --max-states 1000000 --property "$p")
      row+=" | $(cell "$j")"
      echo "$row |"
    done
  done
}
gen_claims_paper_section4() { claims_table paper-section4; }
gen_claims_single_large() { claims_table single-large; }

# The same claims under sync, unit latency, with the modules in §5's order of mention.
gen_claims_search_first() {
  local p s row e j
  echo "| claim | strategy | paper-section4 | single-large |"
  echo "|---|---|---|---|"
  for p in "${claims[@]}"; do
    for s in "${strategies[@]}"; do
      row="| \`$p\` | \`$s\`"
      for e in paper-section4 single-large; do
        j=$(sc "examples/$e.toml" --strategy "$s" --variant module-order=search-first --property "$p")
        row+=" | $(cell "$j")"
      done
      echo "$row |"
    done
  done
}

# safety,deadlock,stuck (the paper's deadlock configuration) and safety,stuck, each set,
# under sync, sync --latency 2 and async bounded at a million states.
verdicts_table() {
  local f=examples/$1.toml s run p j
  echo "| strategy | run | property | result | rule | states | depth | reduction |"
  echo "|---|---|---|---|---|---|---|---|"
  for s in "${strategies[@]}"; do
    for run in "sync" "sync --latency 2" "async --max-states 1000000"; do
      for p in safety,deadlock,stuck safety,stuck; do
        # shellcheck disable=SC2086  # $run is options
        j=$(sc "$f" --strategy "$s" --semantics $run --property "$p")
        jq -r --arg s "$s" --arg run "$run" --arg p "$p" \
          "$jqc"'"| `\($s)` | `\($run)` | `\($p)` | \(.result) | \(.rule // "-") | \(.states | commas) | \(.depth) | \(.reduction) |"' <<<"$j"
      done
    done
  done
}
gen_verdicts_paper_section4() { verdicts_table paper-section4; }
gen_verdicts_infeasible_4_4() { verdicts_table infeasible-4-4; }

# The 4x2 family, six claims, under each reading: failing scenarios of 2,576.
readings_4x2=("defaults" "priority-leave=finder-only" "stale-help=expire" "stale-help=sub-fin"
  "feasible-l=found-together" "feasible-l=found-together sorted-sequence=kept"
  "module-order=search-first" "travel-slack=1" "recovery=finder-only" "leave=when-accepted")
gen_readings_4x2() {
  local fam r header="| strategy | claim" rule="|---|---" list=""
  for r in "${readings_4x2[@]}"; do
    header+=" | \`$r\`"; rule+="|---"; list+="${list:+, }\"$r\""
  done
  fam=$(family examples/families/quadrants-4x2.toml q4x2-readings \
    'properties=["stuck", "termination", "fact1", "lemma1", "theorem1", "theorem2"]' "variants=[$list]")
  sweep "$fam" >"$tmp/readings.json"
  echo "$header |"
  echo "$rule|"
  jq -r --argjson readings "$(printf '%s\n' "${readings_4x2[@]}" | jq -R . | jq -s .)" '
    .cells as $c
    | ["base", "detection", "priority", "feasible"][] as $s
    | ["stuck", "termination", "fact1", "lemma1", "theorem1", "theorem2"][] as $p
    | "| `\($s)` | `\($p)` | "
      + ([$readings[] as $r | $c[] | select(.strategy == $s and .property == $p and .reading == $r)
          | .failing | tostring] | join(" | ")) + " |"' "$tmp/readings.json"
}

# The five-columns three-object family (23,296 scenarios), every claim, under the default
# module order, search first, and stale-help=sub-fin: failing scenarios.
gen_columns_5x3_three() {
  local fam
  fam=$(family examples/families/columns-5x3-three.toml c5x3-three \
    'properties=["safety", "stuck", "termination", "fact1", "lemma1", "theorem1", "theorem2"]' \
    'variants=["defaults", "module-order=search-first", "stale-help=sub-fin"]')
  sweep "$fam" >"$tmp/c3.json"
  echo "| strategy | reading | \`safety\` | \`stuck\` | \`termination\` | \`fact1\` | \`lemma1\` | \`theorem1\` | \`theorem2\` |"
  echo "|---|---|---|---|---|---|---|---|---|"
  jq -r '.cells as $c
    | ["base", "detection", "priority", "feasible"][] as $s
    | ["defaults", "module-order=search-first", "stale-help=sub-fin"][] as $r
    | "| `\($s)` | `\($r)` | "
      + ([["safety", "stuck", "termination", "fact1", "lemma1", "theorem1", "theorem2"][] as $p
          | $c[] | select(.strategy == $s and .property == $p and .reading == $r)
          | .failing | tostring] | join(" | ")) + " |"' "$tmp/c3.json"
}

# The five-columns two-object family (819 scenarios), every property: failing scenarios.
gen_columns_5x3() {
  sweep examples/families/columns-5x3.toml >"$tmp/c2.json"
  echo "| strategy | \`safety\` | \`deadlock\` | \`stuck\` | \`termination\` | \`fact1\` | \`lemma1\` | \`theorem1\` | \`theorem2\` |"
  echo "|---|---|---|---|---|---|---|---|---|"
  jq -r '.cells as $c
    | ["base", "detection", "priority", "feasible"][] as $s
    | "| `\($s)` | "
      + ([["safety", "deadlock", "stuck", "termination", "fact1", "lemma1", "theorem1", "theorem2"][] as $p
          | $c[] | select(.strategy == $s and .property == $p) | .failing | tostring] | join(" | ")) + " |"' \
    "$tmp/c2.json"
}

# --property all (sync) on every example: the first property that fails, or holds.
gen_property_all() {
  local e s row j
  echo "| example | base | detection | priority | feasible |"
  echo "|---|---|---|---|---|"
  for e in "${examples[@]}"; do
    row="| $e"
    for s in "${strategies[@]}"; do
      j=$(sc "examples/$e.toml" --strategy "$s" --property all)
      row+=" | $(jq -r 'if .result == "violated" then "violated: \(.rule)" else .result end' <<<"$j")"
    done
    echo "$row |"
  done
}

# The 4x2 family (2,576 scenarios) under sync, every property on its own.
gen_quadrants_4x2() {
  sweep examples/families/quadrants-4x2.toml >"$tmp/q.json"
  echo "| strategy | property | result | scenarios | failing | incomplete | states | smallest failing |"
  echo "|---|---|---|---|---|---|---|---|"
  jq -r "$jqc"'.cells[] | "| \(.strategy) | \(.property) | \(.result) | \(.scenarios | commas) | \(.failing) | \(.incomplete) | \(.states | commas) | \(if .smallest_failing then "sweep-out/" + (.smallest_failing | split("/") | last) else "-" end) |"' \
    "$tmp/q.json"
}

# Fact 1, Lemma 1, Theorem 1 over the 4x2 family with K objects, at each latency D given:
# failing scenarios and, in brackets, the smallest failing one's number in the family.
claims_4x2() {
  local k=$1 d fam s p failing incomplete file row header="| strategy | claim" rule="|---|---"
  shift
  for d in "$@"; do
    fam=$(family examples/families/quadrants-4x2.toml "q4x2-o$k-l$d" "objects=[$k]" \
      'properties=["fact1", "lemma1", "theorem1"]' "latency=$d" "max_states=10000000")
    rm -rf "$tmp/sweep-out"
    sweep "$fam" >"$tmp/o$k-l$d.json"
    mkdir -p "$tmp/o$k-l$d"
    if [[ -d $tmp/sweep-out ]]; then cp -r "$tmp/sweep-out/." "$tmp/o$k-l$d/"; fi
    header+=" | latency $d"; rule+="|---"
  done
  echo "$header |"
  echo "$rule|"
  for s in "${strategies[@]}"; do
    for p in fact1 lemma1 theorem1; do
      row="| \`$s\` | \`$p\`"
      for d in "$@"; do
        read -r failing incomplete file < <(jq -r --arg s "$s" --arg p "$p" \
          '.cells[] | select(.strategy == $s and .property == $p) | "\(.failing) \(.incomplete) \(.smallest_failing // "-")"' \
          "$tmp/o$k-l$d.json")
        ((incomplete == 0)) || die "claims-4x2-o$k: $incomplete incomplete checks at latency $d"
        if ((failing > 0)); then
          row+=" | $failing ($(smallest "$tmp/o$k-l$d/${file##*/}"))"
        else
          row+=" | 0"
        fi
      done
      echo "$row |"
    done
  done
}
gen_claims_4x2_o2() { claims_4x2 2 1 2; }
gen_claims_4x2_o3() { claims_4x2 3 1; }

# The messages of a shortest finishing run (--witness), or of the counterexample, on the §4 example.
gen_messages() {
  local s j
  echo "| set | run | help | will-help | accept | reject | blocked | is-blocked |"
  echo "|---|---|---|---|---|---|---|---|"
  for s in base detection "detection --detection probe" priority feasible; do
    # shellcheck disable=SC2086  # $s is options
    j=$(sc examples/paper-section4.toml --strategy $s --witness)
    jq -r --arg s "$s" '.messages | "| `\($s)` | \(.run) | \(.help) | \(."will-help") | \(.accept) | \(.reject) | \(.blocked) | \(."is-blocked") |"' <<<"$j"
  done
}

# safety,deadlock,stuck on every example and set: sync, sync --latency 2, and async without
# the reduction, bounded at 600,000 states.
gen_all_examples() {
  local e s row j
  echo "| example | strategy | sync | sync, latency 2 | async, unreduced, ≤ 600,000 states |"
  echo "|---|---|---|---|---|"
  for e in "${examples[@]}"; do
    for s in "${strategies[@]}"; do
      row="| $e | $s"
      for run in "sync" "sync --latency 2" "async --reduce none --max-states 600000"; do
        # shellcheck disable=SC2086  # $run is options
        j=$(sc "examples/$e.toml" --strategy "$s" --semantics $run --property safety,deadlock,stuck)
        row+=" | $(jq -r 'if .result == "violated" then .rule else .result end' <<<"$j") ($(commas "$(jq -r .states <<<"$j")"))"
      done
      echo "$row |"
    done
  done
}

# por_row FILE STRATEGY PROPERTIES: one --audit row (reduced and unreduced verdicts compared).
por_row() {
  local j
  j=$(sc "$1" --semantics async --strategy "$2" --property "$3" --audit)
  jq -r --arg f "$1" --arg s "$2" --arg p "$3" "$jqc"'
    "| `\($f | split("/") | last | rtrimstr(".toml"))` | \($s) | `\($p)` | \(.result)\(if .rule then " (\(.rule))" else "" end) | \(.states | commas) | \(.audit.unreduced | [scan("([0-9]+) states")] | .[0][0] | commas) | \(.audit.result) |"' <<<"$j"
}
por_header() {
  echo "| scenario | strategy | property | verdict | states (por) | states (none) | audit |"
  echo "|---|---|---|---|---|---|---|"
}
gen_por_audit() {
  local e s
  por_header
  for e in small-objects single-large; do
    for s in "${strategies[@]}"; do por_row "examples/$e.toml" "$s" safety,stuck,termination; done
  done
  for e in paper-section4 infeasible-4-4; do
    for s in base feasible; do por_row "examples/$e.toml" "$s" safety,stuck; done
  done
}
gen_por_audit_large() {
  local s f j por
  por_header
  for s in base priority feasible; do por_row bench/scenarios/line4-n4.toml "$s" safety,stuck,termination; done
  por_row examples/infeasible-4-4.toml priority safety,stuck,termination
  # line4-n3 and line4-n2: the unreduced search on its own (--audit would run both anyway).
  for f in bench/scenarios/line4-n3.toml bench/scenarios/line4-n2.toml; do
    por=$(sc "$f" --semantics async --strategy priority --property safety,stuck,termination)
    j=$(sc "$f" --semantics async --strategy priority --property safety,stuck,termination --reduce none)
    jq -r --arg f "$f" --argjson por "$por" "$jqc"'
      "| `\($f | split("/") | last | rtrimstr(".toml"))` | priority | `safety,stuck,termination` | \($por.result) | \($por.states | commas) | \(.states | commas) | \(if .result == $por.result then "agrees (separate run)" else "DIFFERS" end) |"' <<<"$j"
  done
}

# The async verdicts the reduced search settles on paper-section4 and infeasible-4-4: one
# thread, but two for the largest, which holds (a complete search counts the same states on
# any number of threads; a violation found on two could be another than the shortest).
async_rows() {
  local spec e s p threads j
  echo "| example | strategy | property | verdict | states | depth | reduction |"
  echo "|---|---|---|---|---|---|---|"
  for spec in "$@"; do
    read -r e s p threads <<<"$spec"
    j=$(sc "examples/$e.toml" --semantics async --strategy "$s" --property "$p" --threads "$threads")
    jq -r --arg e "$e" --arg s "$s" --arg p "$p" "$jqc"'"| `\($e)` | \($s) | `\($p)` | \(if .result == "holds" then "**holds**" else .result end)\(if .rule then " (\(.rule))" else "" end) | \(.states | commas) | \(.depth) | \(.reduction) |"' <<<"$j"
  done
}
gen_async_questions() {
  async_rows "paper-section4 base safety,stuck,termination 1" "paper-section4 feasible safety,stuck,termination 1" \
    "paper-section4 priority safety,stuck,termination 2" "infeasible-4-4 base safety,stuck 1" \
    "infeasible-4-4 feasible safety,stuck 1" "infeasible-4-4 priority safety,stuck 1"
}

# The async grid by reading (bench/readings-grid.sh, 120 s a cell, one cell after another):
# its table condensed to the verdicts and, where a search completed, its states; a column
# per reading the run has. A cell stopped by the time limit is `inc.`: how far it got
# depends on the machine, so its states stay in the results file.
format_readings_grid() {
  awk -F' *[|] *' '
    function commas(n,   s) { s = ""; while (length(n) > 3) { s = "," substr(n, length(n) - 2) s; n = substr(n, 1, length(n) - 3) } return n s }
    function label(r) {
      if (r == "defaults") return "fine (default)"
      if (r == "delivery=inbox, detection=ideal") return "inbox + ideal"
      return "`" r "`"
    }
    $2 ~ /^examples\// {
      e = $2; sub(/^examples\//, "", e); sub(/\.toml$/, "", e)
      key = e SUBSEP $3
      if (!(key in seen)) { seen[key] = 1; rows[++n] = key }
      if (!($4 in known)) { known[$4] = 1; readings[++nr] = $4 }
      v = $5 == "holds" ? "**holds**, " commas($7) : $5 == "violated" ? "violated `" $6 "`, " commas($7) : $5 ~ /^incomplete/ ? "inc." : $5
      cellv[key, $4] = v
    }
    END {
      head = "| example | set"; rule = "|---|---"
      for (j = 1; j <= nr; j++) { head = head " | " label(readings[j]); rule = rule "|---" }
      print head " |"; print rule "|"
      for (i = 1; i <= n; i++) {
        split(rows[i], k, SUBSEP)
        line = "| " k[1] " | " k[2]
        for (j = 1; j <= nr; j++) line = line " | " ((rows[i], readings[j]) in cellv ? cellv[rows[i], readings[j]] : "")
        print line " |"
      }
    }' "$1"
}
gen_readings_grid() {
  local out=$tmp/readings-grid.md
  [[ $mode == write ]] && out=$root/bench/results/readings-grid.md
  bench/readings-grid.sh "$SORTCHECK" 120 "$out" "$(commit)" >&2
  format_readings_grid "$out"
}

# --- running them ------------------------------------------------------------------------

commit() {
  local c
  c=$(git -C "$root" rev-parse --short HEAD 2>/dev/null) || { echo unknown; return; }
  git -C "$root" diff --quiet HEAD -- . 2>/dev/null || c+=" with uncommitted changes"
  echo "$c"
}
results_file() {
  if [[ $1 == readings-grid ]]; then echo bench/results/readings-grid.md; else echo "bench/results/findings-$1.md"; fi
}
# extract NAME FILE: the lines between NAME's markers in FILE.
extract() {
  awk -v open="<!-- findings.sh: $1 -->" '
    $0 == open { on = 1; found = 1; next }
    on && $0 == "<!-- /findings.sh -->" { on = 0; next }
    on { print }
    END { exit found ? 0 : 1 }' "$2"
}
# committed NAME: an expensive table as its committed bench/results file has it.
committed() {
  local file
  file=$(results_file "$1")
  [[ -f $file ]] || die "$1: no $file (run scripts/findings.sh --all $1)"
  if [[ $1 == readings-grid ]]; then format_readings_grid "$file"; else extract "$1" "$file" || die "$1: no table in $file"; fi
}

# Every marker has a generator, and every generator a marker.
markers=$(sed -n 's/^<!-- findings\.sh: \([a-z0-9-]*\) -->$/\1/p' "$doc")
for m in $markers; do [[ -n ${class[$m]:-} ]] || die "$doc: marker '$m' has no generator"; done
for name in "${order[@]}"; do grep -qx "$name" <<<"$markers" || die "generator '$name' has no marker in $doc"; done
opens=$(grep -c '^<!-- findings\.sh: ' "$doc" || true)
closes=$(grep -c '^<!-- /findings\.sh -->$' "$doc" || true)
((opens == closes)) || die "$doc: $opens opening markers, $closes closing ones"

selected=("${names[@]}")
((${#selected[@]})) || selected=("${order[@]}")
mkdir -p "$tmp/tables"
for name in "${selected[@]}"; do
  if [[ ${class[$name]} == cheap || $all == 1 ]]; then
    echo "findings.sh: $name (${class[$name]}) ..." >&2
    start=$(date +%s)
    "gen_${name//-/_}" >"$tmp/tables/$name" || die "$name: its generator failed"
    secs=$(($(date +%s) - start))
    echo "findings.sh: $name: ${secs} s" >&2
    if [[ ${class[$name]} == expensive && $mode == write && $name != readings-grid ]]; then
      {
        echo "# \`scripts/findings.sh --all $name\`"
        echo
        desc=${about[$name]#* s: }
        echo "${desc^}. Run $(date -u '+%Y-%m-%d %H:%M UTC') on \`$(uname -n)\`" \
          "($(nproc) cores, shared with other work; load average at the end" \
          "$(uptime | sed 's/.*load average[s]*: *//')), sortcheck commit $(commit), ${secs} s." \
          "docs/findings.md shows this table between the markers \`findings.sh: $name\`."
        echo
        echo "<!-- findings.sh: $name -->"
        cat "$tmp/tables/$name"
        echo "<!-- /findings.sh -->"
      } >"$(results_file "$name")"
    fi
  else
    committed "$name" >"$tmp/tables/$name"
  fi
done

# Splice the tables between their markers.
awk -v dir="$tmp/tables" '
  /^<!-- findings\.sh: [a-z0-9-]* -->$/ {
    print
    name = $3; file = dir "/" name
    if ((getline line < file) > 0) {
      print line
      while ((getline line < file) > 0) print line
      close(file)
      skip = 1
    }
    next
  }
  /^<!-- \/findings\.sh -->$/ { skip = 0 }
  !skip { print }' "$doc" >"$tmp/findings.md"

if [[ $mode == check ]]; then
  if diff -u --label "$doc" --label "$doc (regenerated)" "$doc" "$tmp/findings.md"; then
    echo "findings.sh: ${#selected[@]} tables as the document has them" >&2
    exit 0
  fi
  echo "findings.sh: the document differs from its regenerated tables (above); scripts/findings.sh rewrites them" >&2
  exit 1
fi
if cmp -s "$doc" "$tmp/findings.md"; then
  echo "findings.sh: $doc unchanged" >&2
else
  cp "$tmp/findings.md" "$doc"
  echo "findings.sh: $doc rewritten" >&2
fi

#!/usr/bin/env bash
# sortcheck-mpi under mpirun on this machine, against sortcheck check (docs/distributed.md).
#   mpi_test.sh SORTCHECK SORTCHECK_MPI SOURCE_DIR WORK_DIR PART [SANITIZED]
# PART: sync | async (every example, -np 1, 2, 4; sync: --strategy all too) | replay |
# bounds | refused.
# Run as root, Open MPI needs OMPI_ALLOW_RUN_AS_ROOT=1 and OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 in
# the environment (.ci/run exports them); without them this test is skipped (exit 77).
set -uo pipefail
seq_bin=$1 mpi_bin=$2 src=$3 work=$4 part=$5
# 1: the binaries are the sanitizers' Debug build, ten times slower: every async example is
# bounded (those below the bound still complete, and their counts are compared).
sanitized=${6:-0}
mkdir -p "$work"
if [[ $(id -u) -eq 0 && -z ${OMPI_ALLOW_RUN_AS_ROOT:-} ]]; then
  echo "skipped: running as root; export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1"
  exit 77
fi
failures=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }
# mpirun with NP ranks (more ranks than cores allowed: -np 4 on two cores measures nothing
# but must still agree), bounded in time so that a hang fails instead of waiting.
# Its stdin is /dev/null: mpirun reads its own and forwards it to rank 0.
mpi() { local np=$1; shift; timeout 120 mpirun --oversubscribe -np "$np" "$mpi_bin" "$@" </dev/null; }
# The summary's keys that do not depend on timing or on the number of processes.
stable='del(.seconds, .search_seconds, .states_per_second, .peak_memory_mb)'
# Of a complete search, the keys the sequential search must give too.
counts='[.result, .property, .rule, .states, .transitions, .depth, .reduction, .reduced_expansions]'
# Of any search, the keys the sequential search must give too.
verdict='[.result, .property, .rule, .bound]'

# Every example, under SEMANTICS: sortcheck check and sortcheck-mpi -np 1, 2, 4 agree.
examples() {
  local sem=$1 f name bound seq np got one
  for f in "$src"/examples/*.toml; do
    name=$(basename "$f" .toml)
    bound=()
    # The async spaces too large for a test: both searches stop at the same bound.
    [[ $sem == async && $name == feasible-3-2 ]] && bound=(--max-states 60000)
    [[ $sem == async && $sanitized == 1 ]] && bound=(--max-states 20000)
    seq=$("$seq_bin" check "$f" --semantics "$sem" "${bound[@]}" --json --quiet 2>/dev/null | tail -1)
    one=""
    for np in 1 2 4; do
      got=$(mpi "$np" check "$f" --semantics "$sem" "${bound[@]}" --json --quiet 2>/dev/null | tail -1)
      [[ -n $got ]] || { fail "$name $sem -np $np: no summary"; continue; }
      if [[ $(jq -c "$verdict" <<<"$seq") != "$(jq -c "$verdict" <<<"$got")" ]]; then
        fail "$name $sem -np $np: $(jq -c "$verdict" <<<"$got"), sortcheck check $(jq -c "$verdict" <<<"$seq")"
      fi
      if [[ $(jq -r .result <<<"$seq") == holds &&
            $(jq -c "$counts" <<<"$seq") != "$(jq -c "$counts" <<<"$got")" ]]; then
        fail "$name $sem -np $np: counts $(jq -c "$counts" <<<"$got"), sortcheck check $(jq -c "$counts" <<<"$seq")"
      fi
      # Every rank count reports the same: the counts, the violation, its run.
      if [[ -z $one ]]; then one=$(jq -cS "$stable" <<<"$got")
      elif [[ $one != "$(jq -cS "$stable" <<<"$got")" ]]; then
        fail "$name $sem -np $np: summary differs from -np 1's"
      fi
    done
    echo "$name $sem: $(jq -c "$verdict" <<<"$seq") $(jq -c '[.states, .transitions, .depth]' <<<"$one")"
  done
}

# --strategy all: the comparison table of every set, as sortcheck check's (sync: the async
# table includes a 43.8 M-state space).
strategy_all() {
  local rows='[.result, (.comparison[] | [.strategy, .result, .property,
               (if .result == "holds" then [.states, .transitions, .depth] else null end)])]'
  local seq got
  seq=$("$seq_bin" check "$src/examples/paper-section4.toml" --strategy all --json --quiet | tail -1)
  got=$(mpi 2 check "$src/examples/paper-section4.toml" --strategy all --json --quiet 2>/dev/null | tail -1)
  [[ $(jq -c "$rows" <<<"$seq") == "$(jq -c "$rows" <<<"$got")" ]] ||
    fail "--strategy all: $(jq -c "$rows" <<<"$got"), sortcheck check $(jq -c "$rows" <<<"$seq")"
  echo "strategy all sync: $(jq -c "$rows" <<<"$got")"
}

case $part in
  sync) examples sync; strategy_all ;;
  async) examples async ;;
  replay)
    # A counterexample written by rank 0 replays with sortcheck replay; every rank count
    # writes the same trace.
    for sem in sync async; do
      for np in 2 4; do
        out=$work/replay-$sem-$np
        mpi "$np" check "$src/examples/paper-section4.toml" --semantics "$sem" --quiet \
          --trace "$out.txt" --trace-json "$out.json" >/dev/null 2>&1
        status=$?
        [[ $status -eq 1 ]] || fail "replay $sem -np $np: exit $status, not 1"
        grep -q "wait-for:" "$out.txt" || fail "replay $sem -np $np: no deadlock in the trace"
        "$seq_bin" replay "$out.json" >/dev/null 2>&1 || fail "replay $sem -np $np: does not replay"
      done
      cmp -s "$work/replay-$sem-2.json" "$work/replay-$sem-4.json" ||
        fail "replay $sem: -np 2 and -np 4 wrote different traces"
      echo "replay $sem: ok"
    done
    ;;
  bounds)
    big=$src/examples/feasible-3-2.toml
    check_bound() {  # NAME EXPECTED-BOUND ARGS...: exit 3, the bound named.
      local name=$1 want=$2 got status
      shift 2
      got=$(mpi 2 check "$big" --semantics async --json --quiet "$@" 2>/dev/null | tail -1)
      status=$?
      [[ $status -eq 3 ]] || fail "$name: exit $status, not 3"
      [[ $(jq -r .bound <<<"$got") == "$want" ]] || fail "$name: bound $(jq -r .bound <<<"$got")"
      echo "$name: exit $status, bound $want"
    }
    check_bound max-states max-states --max-states 1000
    check_bound time-limit time-limit --time-limit 1.5
    check_bound memory-limit memory-limit --memory-limit 1
    # SIGINT to one rank alone: every rank stops at a round's end, rank 0 prints incomplete.
    mpirun --oversubscribe -np 2 "$mpi_bin" check "$big" --semantics async --json --quiet \
      >"$work/interrupted.json" 2>/dev/null &
    launcher=$!
    for _ in $(seq 50); do
      ranks=$(ps -o pid= --ppid "$launcher" 2>/dev/null | tr -d ' ')
      [[ $(wc -w <<<"$ranks") -ge 2 ]] && break
      sleep 0.1
    done
    sleep 1.5
    kill -INT "$(head -1 <<<"$ranks")"
    wait "$launcher"
    status=$?
    [[ $status -eq 3 ]] || fail "interrupt: exit $status, not 3"
    [[ $(tail -1 "$work/interrupted.json" | jq -r .bound) == interrupted ]] ||
      fail "interrupt: $(tail -1 "$work/interrupted.json")"
    echo "interrupt: exit $status"
    ;;
  refused)
    # Refused and bad usage: exit 2 on every rank, the reason on stderr, no hang.
    ex=$src/examples/small-objects.toml
    # NAME|RANK COUNTS|ARGUMENTS: -np 4 for one of each kind (the parse, run_check, rank 0's
    # output paths), -np 2 for the rest (each mpirun start costs most of a second).
    while IFS='|' read -r name nps args; do
      for np in $nps; do
        # shellcheck disable=SC2086
        mpi "$np" $args --quiet >/dev/null 2>"$work/refused.err"
        status=$?
        [[ $status -eq 2 ]] || fail "$name -np $np: exit $status, not 2"
        grep -q "^sortcheck" "$work/refused.err" || fail "$name -np $np: no message"
      done
      echo "$name: exit 2, $(grep -m1 '^sortcheck' "$work/refused.err")"
    done <<EOF_CASES
no scenario|2 4|check
unknown option|2|check $ex --frobnicate
termination|2 4|check $ex --property termination
dfs|2|check $ex --search dfs
threads|2|check $ex --threads 2
race|2|check $ex --race 5
checkpoint|2|check $ex --checkpoint $work/c.ckpt
graph|2|check $ex --graph $work/g.dot
audit|2|check $ex --semantics async --audit
approximate store|2|check $ex --store hash-compaction
swarm|2|check $ex --swarm 2 --time-limit 5
strategy all, a trace|2 4|check $ex --strategy all --trace-json $work/t.json
unwritable trace|2 4|check $ex --trace-json /nonexistent/dir/t.json
missing scenario|2|check $work/none.toml
EOF_CASES
    ;;
  *) echo "unknown part $part"; exit 2 ;;
esac
if ((failures > 0)); then echo "$failures failed"; exit 1; fi
echo "passed"

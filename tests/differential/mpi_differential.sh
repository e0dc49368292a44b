#!/usr/bin/env bash
# The differential test's distributed part (docs/reduction.md "Differential test"): on the
# same small random scenarios, sortcheck-mpi on 1 and 2 ranks against sortcheck check, for
# every strategy set (--strategy all) under async, --reduce none and por, --property
# safety,stuck and deadlock (the distributed search refuses termination).
#   mpi_differential.sh SORTCHECK SORTCHECK_MPI WRITER WORK_DIR [SANITIZED]
# WRITER: differential_scenarios, which writes the scenarios. SORTCHECK_DIFF_SEED and
# SORTCHECK_DIFF_MPI_COUNT override the seed and the count; SORTCHECK_DIFF_FILE names one
# scenario file to compare instead.
# As root, Open MPI needs OMPI_ALLOW_RUN_AS_ROOT=1 and OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 (.ci/run
# exports them); without them this test is skipped (exit 77).
set -uo pipefail
seq_bin=$1 mpi_bin=$2 writer=$3 work=$4
# 1: the sanitizers' Debug build, ten times slower: fewer scenarios, a smaller bound.
sanitized=${5:-0}
if [[ $(id -u) -eq 0 && -z ${OMPI_ALLOW_RUN_AS_ROOT:-} ]]; then
  echo "skipped: running as root; export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1"
  exit 77
fi
seed=${SORTCHECK_DIFF_SEED:-20}
if [[ $sanitized == 1 ]]; then count=${SORTCHECK_DIFF_MPI_COUNT:-2} bound=20000
else count=${SORTCHECK_DIFF_MPI_COUNT:-5} bound=200000; fi
rm -rf "$work" && mkdir -p "$work/failures"
if [[ -n ${SORTCHECK_DIFF_FILE:-} ]]; then
  files=("$SORTCHECK_DIFF_FILE")
  echo "mpi differential: the scenario $SORTCHECK_DIFF_FILE, at most $bound states a search"
else
  mapfile -t files < <("$writer" "$work/scenarios" "$seed" "$count") || exit 2
  echo "mpi differential: SORTCHECK_DIFF_SEED=$seed SORTCHECK_DIFF_MPI_COUNT=$count," \
       "at most $bound states a search"
fi

failures=0 compared=0 skipped=0
# A failure: what differs, the command, the scenario (printed and kept in failures/).
fail() {
  local file=$1
  shift
  echo "FAIL: $(basename "$file" .toml): $*"
  cp "$file" "$work/failures/"
  echo "scenario (kept as $work/failures/$(basename "$file")):"
  cat "$file"
  failures=$((failures + 1))
}
# mpirun with NP ranks, bounded in time so that a hang fails; stdin from /dev/null (mpirun
# forwards its own to rank 0).
mpi() { local np=$1; shift; timeout 120 mpirun --oversubscribe -np "$np" "$mpi_bin" "$@" </dev/null; }
# Whether $1 is a --strategy all summary (jq accepts empty input).
summary() { [[ -n $1 ]] && jq -e '.comparison | type == "array"' >/dev/null 2>&1 <<<"$1"; }
# Per strategy set: what any search must give alike; what a complete one must give too;
# everything that does not depend on timing (the same on every rank count).
verdict='[.comparison[] | [.strategy, .result, .property, .rule, .bound]]'
counts='[.comparison[] | select(.result == "holds") | [.strategy, .states, .transitions, .depth, .reduction, .reduced_expansions]]'
stable='[.comparison[] | del(.seconds, .search_seconds, .states_per_second, .peak_memory_mb)]'

for f in "${files[@]}"; do
  for props in safety,stuck deadlock; do
    for reduce in none por; do
      args=(check "$f" --semantics async --strategy all --reduce "$reduce" --property "$props"
            --max-states "$bound" --json --quiet)
      what="--property $props --reduce $reduce"
      seq=$("$seq_bin" "${args[@]}" 2>"$work/seq.err" | tail -1)
      status=$?
      if ! summary "$seq"; then
        fail "$f" "$what: sortcheck check gave no summary (exit $status): $(head -3 "$work/seq.err")"
        continue
      fi
      # An exception inside a search is never a verdict.
      errors=$(jq -c '[.comparison[] | select(.bound == "internal-error" or .bound == "memory") | [.strategy, .detail]]' <<<"$seq")
      [[ $errors == "[]" ]] || fail "$f" "$what: sortcheck check: $errors"
      one=""
      for np in 1 2; do
        got=$(mpi "$np" "${args[@]}" 2>"$work/mpi.err" | tail -1)
        if ! summary "$got"; then
          fail "$f" "$what -np $np: no summary: $(grep -v '^note' "$work/mpi.err" | head -3)"
          continue
        fi
        [[ $(jq -c "$verdict" <<<"$seq") == "$(jq -c "$verdict" <<<"$got")" ]] ||
          fail "$f" "$what -np $np: $(jq -c "$verdict" <<<"$got"), sortcheck check $(jq -c "$verdict" <<<"$seq")"
        # The sets complete in both (the verdicts agree): the same counts.
        [[ $(jq -c "$counts" <<<"$seq") == "$(jq -c "$counts" <<<"$got")" ]] ||
          fail "$f" "$what -np $np: counts $(jq -c "$counts" <<<"$got"), sortcheck check $(jq -c "$counts" <<<"$seq")"
        if [[ -z $one ]]; then one=$(jq -cS "$stable" <<<"$got")
        elif [[ $one != "$(jq -cS "$stable" <<<"$got")" ]]; then
          fail "$f" "$what: -np 2's summary differs from -np 1's"
        fi
      done
      # A strategy set bounded in the sequential search is skipped, not agreement.
      bounded=$(jq '[.comparison[] | select(.result == "incomplete")] | length' <<<"$seq")
      sets=$(jq '.comparison | length' <<<"$seq")
      skipped=$((skipped + bounded)) compared=$((compared + sets - bounded))
    done
  done
done
echo "mpi differential: ${#files[@]} scenarios; (scenario, strategy, property, reduction)" \
     "cases: $compared compared, $skipped skipped (bounded)"
if ((failures > 0)); then echo "$failures failed"; exit 1; fi
echo "passed"

#!/usr/bin/env bash
# The bash completion the build writes (sortcheck help-export bash-completion) completes
# commands, options and their values: each case sets COMP_WORDS and COMP_CWORD as bash does
# and runs the completion function.
# Usage: completion_test.sh COMPLETION_FILE
set -uo pipefail
# shellcheck source=/dev/null
source "$1" || { echo "cannot source $1"; exit 1; }
cd "$(mktemp -d)" && touch scenario.toml && trap 'rm -rf "$PWD"' EXIT
failures=0
# expect WORDS... -- WANTED...: completing the last word gives every WANTED word.
expect() {
  local words=() wanted
  while [[ $1 != -- ]]; do words+=("$1"); shift; done
  shift
  COMP_WORDS=("${words[@]}") COMP_CWORD=$((${#words[@]} - 1)) COMPREPLY=()
  _sortcheck
  for wanted in "$@"; do
    if [[ " ${COMPREPLY[*]} " != *" $wanted "* ]]; then
      echo "FAIL: '${words[*]}' completes to '${COMPREPLY[*]}', without '$wanted'"
      failures=$((failures + 1))
    fi
  done
}
expect sortcheck check --str -- --strategy
expect sortcheck ch -- check
expect sortcheck "" -- check replay sweep simulate generate figure1 explore variants
expect sortcheck check scenario.toml --strategy "" -- all base detection priority feasible
expect sortcheck check --semantics a -- async
expect sortcheck check --store = -- exact hash-compaction bitstate
expect sortcheck check --search = d -- dfs
expect sortcheck sweep --reduce "" -- none por
expect sortcheck check scen -- scenario.toml
expect sortcheck check --trace-json sc -- scenario.toml
expect sortcheck replay --h -- --help --html
# Nothing to offer: a number, and a word that is no option.
expect sortcheck check --latency "" --
[[ ${#COMPREPLY[@]} -eq 0 ]] || { echo "FAIL: --latency offers '${COMPREPLY[*]}'"; failures=$((failures + 1)); }
expect sortcheck check --no-such -- 
[[ ${#COMPREPLY[@]} -eq 0 ]] || { echo "FAIL: --no-such offers '${COMPREPLY[*]}'"; failures=$((failures + 1)); }
complete -p sortcheck | grep -q _sortcheck || { echo "FAIL: not registered"; failures=$((failures + 1)); }
[[ $failures -eq 0 ]] && echo "1 passed, 0 failed" || { echo "$failures failures"; exit 1; }

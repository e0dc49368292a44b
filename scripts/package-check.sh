#!/usr/bin/env bash
# Builds the .deb with CPack from a configured and built build directory, unpacks it into a
# scratch root (dpkg -x, no installing) and checks what a user of the package meets there:
# `man sortcheck` (and sortcheck-mpi's page where built), the binaries, the bash completion
# (`sortcheck check --str` completes to --strategy) and the CMake package (found by a
# project configured against the root). A few seconds.
# Usage: scripts/package-check.sh [BUILD_DIR]   (build/ by default; the .deb is left in
# BUILD_DIR/package/)
set -euo pipefail
cd "$(dirname "$0")/.."
build=$(realpath "${1:-build}")
rm -rf "$build/package"
cpack --config "$build/CPackConfig.cmake" -G DEB -B "$build/package" > "$build/package.log" 2>&1 ||
  { cat "$build/package.log"; exit 1; }
deb=$(echo "$build"/package/sortcheck_*.deb)
echo "package: $deb"
dpkg-deb --field "$deb" Package Version Depends
root=$(mktemp -d)
trap 'rm -rf "$root"' EXIT
dpkg -x "$deb" "$root"
usr=$root/usr

# man finds the pages on the root's manual path, and they render without a warning.
pages=()
for bin in "$usr"/bin/*; do
  name=$(basename "$bin")
  page=$(MANPATH=$usr/share/man man -w "$name")
  [[ $page == "$usr/share/man/man1/$name.1.gz" ]] || { echo "man $name: found $page"; exit 1; }
  grep -q -- "--strategy" <<< "$(MANPATH=$usr/share/man man "$name")" ||
    { echo "man $name: no --strategy"; exit 1; }
  pages+=("$page")
  echo "man $name: $page"
done
bash tests/cli/man_test.sh "${pages[@]}" > /dev/null

# The binary runs from the root, and is this build's.
[[ $("$usr/bin/sortcheck" --version) == "sortcheck $(dpkg-deb --field "$deb" Version)" ]]
grep -q "^  check " <<< "$("$usr/bin/sortcheck" --help)"
status=0
"$usr/bin/sortcheck" check examples/paper-section4.toml --quiet > /dev/null || status=$?
[[ $status -eq 1 ]] || { echo "sortcheck check paper-section4: exit $status, not 1"; exit 1; }
echo "sortcheck: $("$usr/bin/sortcheck" --version); the §4 deadlock found (exit 1)"

# The completion, sourced as bash-completion would.
bash tests/cli/completion_test.sh "$usr/share/bash-completion/completions/sortcheck" > /dev/null
echo "completion: sortcheck check --str completes to --strategy"

# The CMake package: find_package(sortcheck CONFIG) against the root gives its targets.
project=$root/find-package
mkdir -p "$project"
cat > "$project/CMakeLists.txt" <<'CMAKE'
cmake_minimum_required(VERSION 3.25)
project(find_sortcheck LANGUAGES CXX)
find_package(sortcheck CONFIG REQUIRED)
foreach(target checker model properties config cli)
  if(NOT TARGET sortcheck::${target})
    message(FATAL_ERROR "no sortcheck::${target}")
  endif()
endforeach()
message(STATUS "sortcheck ${sortcheck_VERSION} from ${sortcheck_DIR}")
CMAKE
cmake -S "$project" -B "$project/build" -DCMAKE_PREFIX_PATH="$usr" | grep "^-- sortcheck "
echo "package: ok"

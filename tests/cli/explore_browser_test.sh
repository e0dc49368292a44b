#!/usr/bin/env bash
# The explorer in headless Chromium (tests/cli/explore_browser_test.js), with puppeteer-core
# from npm installed on first use into $SORTCHECK_NPM_DIR (default BUILD_DIR/npm) and kept
# there. Labelled `npm` in CTest: `ctest -LE npm` skips it where the npm registry cannot be
# reached. Screenshots go to $SORTCHECK_FIGURES_DIR (default BUILD_DIR/explorer-figures;
# SORTCHECK_FIGURES_DIR=docs/figures refreshes the committed ones).
#
# Usage: explore_browser_test.sh SORTCHECK SOURCE_DIR BUILD_DIR
set -euo pipefail
sortcheck=$1 source=$2 build=$3
npm_dir=${SORTCHECK_NPM_DIR:-$build/npm}
figures=${SORTCHECK_FIGURES_DIR:-$build/explorer-figures}
version=26.3.0  # puppeteer-core, pinned: Debian's Chromium is the browser, not its own download
if [[ ! -f $npm_dir/node_modules/puppeteer-core/package.json ]] ||
   ! grep -q "\"version\": \"$version\"" "$npm_dir/node_modules/puppeteer-core/package.json"; then
  mkdir -p "$npm_dir"
  if ! (cd "$npm_dir" && npm install --no-audit --no-fund --no-save --loglevel=error \
          "puppeteer-core@$version" >/dev/null); then
    echo "explore_browser_test: npm install puppeteer-core@$version failed (is the npm registry" \
         "reachable?); 'ctest -LE npm' skips this test" >&2
    exit 1
  fi
fi
exec node "$source/tests/cli/explore_browser_test.js" "$sortcheck" "$source" "$npm_dir" "$figures"

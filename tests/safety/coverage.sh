#!/usr/bin/env bash
# coverage.sh BUILD_DIR — line/branch coverage of daemon/safety/ only, from the .gcda files the
# safety tests left in BUILD_DIR (a tree configured -DZEUS_COVERAGE=ON -DCMAKE_BUILD_TYPE=Debug,
# zeus_safety_tests built and `ctest -L safety` run). Prints the per-file table and summary;
# fails unless lines = 100% and branches >= 95%.
set -euo pipefail
if [[ $# -ne 1 || ! -d "$1" ]]; then
  echo "usage: $0 BUILD_DIR (a coverage tree where ctest -L safety has run)" >&2
  exit 2
fi
build="$(cd "$1" && pwd)"
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
if ! find "$build" -name '*.gcda' -path '*safety*' -print -quit | grep -q .; then
  echo "coverage.sh: no .gcda files under $build: configure with -DZEUS_COVERAGE=ON and run" \
    "ctest -L safety first" >&2
  exit 2
fi
# Throw branches (allocation failure in std::string) and compiler-generated unreachable
# branches are not decisions of the safety core.
exec gcovr --root "$root" --filter "$root/daemon/safety/" \
  --exclude-unreachable-branches --exclude-throw-branches \
  --txt - --print-summary \
  --fail-under-line 100 --fail-under-branch 95 \
  "$build"

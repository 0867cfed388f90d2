#!/usr/bin/env bash
# run_benchmarks.sh BUILD_DIR OUT_DIR [FILTER] — runs every Google Benchmark binary in
# BUILD_DIR/bench (JSON into OUT_DIR) and every harness script tests/bench/{harness,bench}_*.sh.
# FILTER keeps only those whose name contains it; a FILTER that keeps nothing is an error.
# `run_benchmarks.sh --check-args [ARGS...]` only validates ARGS (what would follow OUT_DIR)
# and exits: ./zeus perf calls it before installing or building anything.
set -euo pipefail
usage="usage: run_benchmarks.sh BUILD_DIR OUT_DIR [FILTER] (FILTER: part of a benchmark's name)"
die() {
  echo "run_benchmarks.sh: $*" >&2
  exit 2
}
# check_args ARGS...: at most one FILTER, which is a name fragment, not a flag.
check_args() {
  (($# <= 1)) || die "one FILTER at most, got $# arguments ($*); $usage"
  if (($# == 1)); then
    [[ -n "$1" ]] || die "FILTER is empty; $usage"
    [[ "$1" != -* ]] || die "unknown flag '$1'; $usage"
  fi
  return 0
}
if [[ "${1:-}" == --check-args ]]; then
  shift
  check_args "$@"
  exit 0
fi
(($# >= 2)) || die "$usage"
build="$1"
out="$2"
shift 2
check_args "$@"
filter="${1:-}"
[[ -d "$build" ]] || die "BUILD_DIR '$build' is not a directory"
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"

# What runs: benchmark binaries and whole-process harnesses (harness_*.sh and bench_*.sh, but
# not the interactive bench session).
shopt -s nullglob
binaries=() harnesses=() names=()
for bin in "$build"/bench/*; do
  [[ -x "$bin" ]] || continue
  names+=("$(basename "$bin")")
  [[ -n "$filter" && "$(basename "$bin")" != *"$filter"* ]] && continue
  binaries+=("$bin")
done
for harness in "$here"/harness_*.sh "$here"/bench_*.sh; do
  name="$(basename "$harness" .sh)"
  names+=("$name")
  [[ -n "$filter" && "$name" != *"$filter"* ]] && continue
  harnesses+=("$harness")
done
if ((${#binaries[@]} + ${#harnesses[@]} == 0)); then
  die "no benchmark or harness name contains '$filter' (there are: ${names[*]:-none})"
fi

mkdir -p "$out"
{
  echo "machine: $(uname -srm), $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs)"
  echo "date: $(date -u +%FT%TZ)  commit: $(git -C "$here" rev-parse --short HEAD 2>/dev/null || echo none)"
} | tee "$out/machine.txt"
status=0
for bin in "${binaries[@]}"; do
  echo "== $(basename "$bin")"
  "$bin" --benchmark_out="$out/$(basename "$bin").json" --benchmark_out_format=json || status=1
done
for harness in "${harnesses[@]}"; do
  echo "== $(basename "$harness" .sh)"
  "$harness" "$build" "$out" || status=1
done
exit $status

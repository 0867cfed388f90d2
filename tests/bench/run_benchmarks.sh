#!/usr/bin/env bash
# run_benchmarks.sh BUILD_DIR OUT_DIR [filter] — runs every Google Benchmark binary in
# BUILD_DIR/bench (JSON into OUT_DIR) and every harness script tests/bench/{harness,bench}_*.sh.
set -euo pipefail
build="$1"
out="$2"
filter="${3:-}"
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
mkdir -p "$out"
{
  echo "machine: $(uname -srm), $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs)"
  echo "date: $(date -u +%FT%TZ)  commit: $(git -C "$here" rev-parse --short HEAD 2>/dev/null || echo none)"
} | tee "$out/machine.txt"
shopt -s nullglob
status=0
for bin in "$build"/bench/*; do
  [[ -x "$bin" ]] || continue
  name="$(basename "$bin")"
  [[ -n "$filter" && "$name" != *"$filter"* ]] && continue
  echo "== $name"
  "$bin" --benchmark_out="$out/$name.json" --benchmark_out_format=json || status=1
done
# Whole-process harnesses: harness_*.sh and bench_*.sh (but not the interactive bench session).
for harness in "$here"/harness_*.sh "$here"/bench_*.sh; do
  name="$(basename "$harness" .sh)"
  [[ "$name" == bench_session ]] && continue
  [[ -n "$filter" && "$name" != *"$filter"* ]] && continue
  echo "== $name"
  "$harness" "$build" "$out" || status=1
done
exit $status

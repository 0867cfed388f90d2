#!/usr/bin/env bash
# run_fuzzers.sh FUZZ_BIN_DIR SECONDS — runs every libFuzzer target for a bounded time.
# Seeds come from tests/fuzz/corpus/<target>/ (checked in) plus ../shared/data when present.
# The random seed is fixed (ZEUS_FUZZ_SEED, default 1) so a CI verdict can be reproduced with
# the same command; set ZEUS_FUZZ_SEED=0 for a fresh random one when hunting.
set -euo pipefail
bin_dir="$1"
seconds="${2:-20}"
seed="${ZEUS_FUZZ_SEED:-1}"
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
status=0
shopt -s nullglob
targets=("$bin_dir"/fuzz_*)
if ((${#targets[@]} == 0)); then
  echo "run_fuzzers: no fuzz targets in $bin_dir"
  exit 0
fi
failures=()
for target in "${targets[@]}"; do
  name="$(basename "$target")"
  work="$(mktemp -d)"
  seeds=()
  [[ -d "$here/corpus/$name" ]] && seeds+=("$here/corpus/$name")
  if [[ -f "$here/seeds/$name.sh" ]]; then mapfile -t -O "${#seeds[@]}" seeds < <("$here/seeds/$name.sh"); fi
  echo "fuzz: $name for ${seconds}s (seed $seed)"
  if ! "$target" -seed="$seed" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 \
      -print_final_stats=1 -artifact_prefix="$work/" "$work" "${seeds[@]}" >"$work/log" 2>&1; then
    echo "fuzz: $name FAILED"; tail -40 "$work/log"; status=1
    why="$(grep -m1 -E '^SUMMARY: |ERROR: libFuzzer' "$work/log" || echo "exit status")"
    failures+=("$name: $why")
    # Keep the reproducer (the work dir goes): rerun with "$target" FILE.
    mkdir -p "$bin_dir/crashes"
    for artifact in "$work"/crash-* "$work"/leak-* "$work"/timeout-* "$work"/oom-*; do
      cp "$artifact" "$bin_dir/crashes/$name-$(basename "$artifact")"
      echo "fuzz: reproducer kept: $bin_dir/crashes/$name-$(basename "$artifact")"
      failures+=("  reproduce: $target $bin_dir/crashes/$name-$(basename "$artifact")")
    done
  else
    grep -E 'stat::number_of_executed_units|Done' "$work/log" | tail -2
  fi
  rm -rf "$work"
done
# The last lines are what a CI log keeps: say what failed there.
for line in "${failures[@]}"; do echo "fuzz failure: $line"; done
exit $status

#!/usr/bin/env bash
# head_seeds.sh DATA_SUBDIR NAME: seeds from the first 4 KiB of each file in
# ../shared/data/DATA_SUBDIR (small inputs keep libFuzzer fast; whole multi-hundred-kB logs
# would cap it at a few runs per second). Prints the seed folder; nothing when the data is absent.
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
src="$here/../../../../shared/data/$1"
[[ -d "$src" ]] || exit 0
out="${TMPDIR:-/tmp}/zeus_fuzz_seeds_$2"
rm -rf "$out" && mkdir -p "$out"
for f in "$src"/*; do
  [[ -f "$f" && -s "$f" ]] && head -c 4096 "$f" >"$out/$(basename "$f")"
done
echo "$out"

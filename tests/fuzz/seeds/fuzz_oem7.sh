#!/usr/bin/env bash
# Seeds for fuzz_oem7: the first 4 KiB of each shared gnss/oem7 file (small inputs keep libFuzzer
# fast; whole multi-hundred-kB logs would cap it at a few runs per second).
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
src="$here/../../../../shared/data/gnss/oem7"
[[ -d "$src" ]] || exit 0
out="${TMPDIR:-/tmp}/zeus_fuzz_seeds_oem7"
rm -rf "$out" && mkdir -p "$out"
for f in "$src"/*; do
  [[ -f "$f" && -s "$f" ]] && head -c 4096 "$f" >"$out/$(basename "$f")"
done
echo "$out"

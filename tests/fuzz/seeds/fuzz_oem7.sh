#!/usr/bin/env bash
# Seeds for fuzz_oem7: the shared NovAtel captures when present.
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
dir="$here/../../../../shared/data/gnss/oem7"
[[ -d "$dir" ]] && echo "$dir"
exit 0

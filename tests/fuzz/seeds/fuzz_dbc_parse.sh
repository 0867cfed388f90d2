#!/usr/bin/env bash
# Seed directories for fuzz_dbc_parse: the shared DBC corpora (when present) and our own DBC.
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
root="$(cd "$here/../../.." && pwd)"
for dir in "$root/../shared/data/dbc/cantools" "$root/../shared/data/dbc/opendbc_gm"; do
  [[ -d "$dir" ]] && echo "$dir"
done
# Our own DBC folder (zeus_dbw.dbc); libFuzzer only writes into its first (work) directory.
echo "$root/dbc"

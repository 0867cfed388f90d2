#!/usr/bin/env bash
# Seeds for fuzz_oem7: the head of each shared gnss/oem7 log.
exec "$(dirname "${BASH_SOURCE[0]}")/head_seeds.sh" gnss/oem7 oem7

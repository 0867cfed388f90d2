#!/usr/bin/env bash
# Seeds for fuzz_nmea: the head of each shared gnss/nmea log.
exec "$(dirname "${BASH_SOURCE[0]}")/head_seeds.sh" gnss/nmea nmea

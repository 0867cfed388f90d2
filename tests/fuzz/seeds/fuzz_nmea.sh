#!/usr/bin/env bash
# Seeds for fuzz_nmea: the shared NMEA logs (gpsd, pynmeagps) when present.
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
dir="$here/../../../../shared/data/gnss/nmea"
[[ -d "$dir" ]] && echo "$dir"
exit 0

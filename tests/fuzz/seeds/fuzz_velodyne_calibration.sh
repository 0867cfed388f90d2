#!/usr/bin/env bash
# Seeds for fuzz_velodyne_calibration: the shipped calibration files, when the corpus exists.
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
dir="$here/../../../../shared/data/velodyne/calibration"
[[ -d "$dir" ]] && echo "$dir"
exit 0

#!/usr/bin/env bash
# bench_vehicle_property.sh BUILD OUT — the frame-level property test at 10^6 random
# command streams (./zeus test runs 10^5). Writes OUT/vehicle_property.txt.
set -euo pipefail
build="$1"
out="$2"
mkdir -p "$out"
start=$(date +%s%N)
ZEUS_PROPERTY_STREAMS="${ZEUS_PROPERTY_STREAMS:-1000000}" \
  "$build/tests/zeus_vehicle_property_tests" | tee "$out/vehicle_property.txt"
end=$(date +%s%N)
echo "wall time: $(((end - start) / 1000000)) ms" | tee -a "$out/vehicle_property.txt"

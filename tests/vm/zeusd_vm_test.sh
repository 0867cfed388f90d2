#!/usr/bin/env bash
# zeusd_vm_test.sh BUILD_DIR — ctest vm.zeusd: runs zeusd_scenario.sh in a QEMU guest on a
# real vcan0 (run_in_vm.sh --icount 0 --smp 1, see docs/can.md), then decodes the guest's
# candump log with zeus-dbc and judges it with zeusd_checks.awk here on the host.
# Exit: 0 pass, 1 fail, 77 skipped (no qemu/kernel), 124 guest timeout, 125 guest died.
set -uo pipefail
build="$1"
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
src="$(cd "$here/../.." && pwd)"
out="$build/vm/zeusd-out"
"$here/run_in_vm.sh" --cache "$build/vm" --out "$out" --timeout "${ZEUS_VM_TIMEOUT:-280}" \
  --icount 0 --smp 1 -- "$here/zeusd_scenario.sh" "$build"
rc=$?
((rc == 0)) || exit "$rc"
logs="$out/zeusd"
"$build/bin/zeus-dbc" decode --single-line "$src/dbc/zeus_dbw.dbc" "$logs/bus.log" >"$logs/bus.decoded" ||
  { echo "vm.zeusd: zeus-dbc decode failed on $logs/bus.log"; exit 1; }
echo "candump -L vcan0 in the guest, decoded by zeus-dbc: $(wc -l <"$logs/bus.decoded") frames, e.g."
grep -m1 "DBW_SteeringCmd(.*'Active'" "$logs/bus.decoded" || true
echo "the override frame cansend injected, decoded:"
grep -m1 "DriverTorque: 6" "$logs/bus.decoded" || true
# The independent envelope checker (tests/envelope) over the same log: candump -L has no
# direction marks, so every command-id frame counts as zeusd's (cansend injects reports only).
"$build/bin/zeus-envelope-check" --profile "$src/daemon/profiles/zeus_dbw.yaml" "$logs/bus.log" \
  >"$logs/envelope.txt" 2>&1
envelope_rc=$?
echo "envelope checker (exit $envelope_rc): $(tail -n 1 "$logs/envelope.txt")"
((envelope_rc == 0)) || head -n 20 "$logs/envelope.txt"
awk -f "$here/zeusd_checks.awk" -v marks="$logs/marks" -v c1="$logs/c1.cmdlog" \
  -v zeusd="$logs/zeusd.log" -v steer_max=0.55 "$logs/bus.decoded" || exit 1
((envelope_rc == 0)) || { echo "vm.zeusd: the envelope checker failed on $logs/bus.log"; exit 1; }

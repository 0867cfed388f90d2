#!/bin/sh
# fault_matrix_scenario.sh BUILD_DIR — runs INSIDE the guest (see run_in_vm.sh): the fault
# matrix's CAN cells (docs/safety.md, "The fault matrix", the cells whose "runs on" names the
# kernel vcan) as the very tests that run them on vbus, with ZEUS_ITEST_CAN_BUS=socketcan:vcan0:
# zeusd, zeus-vehicle-sim, the client and the bench's probe and injector all on the kernel's
# vcan0. zeus_fault_matrix_cells lists the cells from the one table; each integration test
# binary runs with that list as its filter, one test at a time (vcan0 is shared). Every listed
# cell must pass: one that is missing, skipped or failed fails the scenario. The tests' own
# folders (logs, bus recordings) land in $ZEUS_VM_OUT/fault_matrix.
tag=vm.fault_matrix out=fault_matrix logs=""
needs="zeusd zeus-vehicle-sim zeus-itest-commander zeus-can"
. "$(dirname "$0")/guest_lib.sh"

cells="$("$build/tests/zeus_fault_matrix_cells" --kernel-can)" || fail "zeus_fault_matrix_cells failed"
[ -n "$cells" ] || fail "the fault matrix lists no cell for the kernel vcan"
filter="$(echo "$cells" | tr '\n' ':')"
export ZEUS_ITEST_CAN_BUS=socketcan:vcan0 ZEUS_ITEST_DIR="$work"
t0=$(date +%s)
for suite in zeus_fault_matrix_tests zeus_bus_integration_tests zeus_integration_tests; do
  [ -x "$build/tests/$suite" ] || fail "$build/tests/$suite not built"
  say "$suite on vcan0"
  "$build/tests/$suite" --gtest_filter="$filter" --gtest_color=no >"$work/$suite.out" 2>&1
  grep -E '^\[ +(RUN|OK|FAILED|SKIPPED) +\]|^\[==========\]|actuation off .* after the fault' "$work/$suite.out"
done
failures=0
for name in $cells; do
  if ! cat "$work"/*.out | grep -qF "[       OK ] $name ("; then
    say "FAIL: $name did not pass on vcan0"
    # Its gtest output, from RUN to its verdict (the last 40 lines of it).
    cat "$work"/*.out | awk -v run="[ RUN      ] $name" '
      $0 == run { p = 1 } p { print } p && /^\[ *(OK|FAILED|SKIPPED) *\] / { exit }' | tail -n 40
    failures=$((failures + 1))
  fi
done
say "$(echo "$cells" | wc -l) cells on vcan0, $failures not passed, $(($(date +%s) - t0)) s in the guest"
stop_all
# Each test's folder (zeusd's log, the bus recording, the client's log) for the host.
(cd "$work" && find . -mindepth 2 -type f) | while read -r f; do
  mkdir -p "$ZEUS_VM_OUT/$out/$(dirname "$f")" && cp "$work/$f" "$ZEUS_VM_OUT/$out/$f"
done
rm -rf "$work"
[ $failures -eq 0 ]

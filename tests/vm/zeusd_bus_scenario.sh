#!/bin/sh
# zeusd_bus_scenario.sh BUILD_DIR — runs INSIDE the guest (see run_in_vm.sh): zeusd's view of
# its bus on the kernel's vcan0, zeusd + zeus-vehicle-sim in STANDBY (no client needed):
#   1. zeusd stalls (SIGSTOP), the ECU falls silent, zeusd resumes and steps before the ECU
#      does: the queued frames carry their kernel receive stamps -> FAULT rx_lag;
#   2. `cansend` of a valid DBW_EnableCmd (counter and CRC from `zeus-dbc encode`): one of
#      zeusd's own ids from another sender -> foreign_sender;
#   3. `zeus-can replay` of the bus recorded so far (candump -L) -> foreign_sender again;
#   4. `cansend` of a controller error frame (error-passive, as a CAN driver emits it; vcan has
#      no controller of its own) -> bus_error.
# zeusd stays in FAULT from 1 on and keeps reporting what it detects each step ("faults ..."
# lines), so each injection is judged by a new line naming its fault. Every wait is bounded;
# the logs land in $ZEUS_VM_OUT/zeusd_bus.
tag=vm.zeusd_bus out=zeusd_bus logs="zeusd sim bus replay" poll=0.05
needs="zeusd zeus-vehicle-sim zeus-dbc zeus-can"
. "$(dirname "$0")/guest_lib.sh"

cat >"$work/zeusd.yaml" <<EOF
vehicle:
  profile: $src/daemon/profiles/zeus_dbw.yaml
can:
  bus: "socketcan:vcan0"
link:
  enabled: false
control:
  status_period_s: 0.5
EOF
t0=$(date +%s)
start bus 0 candump -L vcan0
start sim -10 "$build/bin/zeus-vehicle-sim" --bus socketcan:vcan0 --control "$work/sim.sock"
start zeusd -10 "$build/bin/zeusd" --config "$work/zeusd.yaml"
enable_frame="$("$build/bin/zeus-dbc" encode "$dbc" DBW_EnableCmd EnableRequest=1 --counter 5 \
  --integrity crc8_j1850:Checksum:Counter)" || fail "zeus-dbc encode"
wait_count "$work/zeusd.log" "feedback_complete " 1 60 || fail "zeusd never heard every report"
say "zeusd up after $(($(date +%s) - t0)) s"
cansend >/dev/null 2>&1  # paged in now, not inside a timed phase

# 1. A stall hides no feedback gap.
kill -STOP "$pid_zeusd"
sleep 0.02
kill -STOP "$pid_sim"
# Listening for zeusd's next DBW_SteeringCmd before it resumes: candump exits on that frame, so
# the ECU resumes right after zeusd's first step (polling a log would take longer than the
# 100 ms lag limit in guest time, and the drain-time stamps would fault too).
candump -n 1 vcan0,061:7FF >"$work/first_step.log" 2>&1 &
first_step=$!
sleep 0.4
(sleep 10; kill "$first_step" 2>/dev/null) &
bound=$!
kill -CONT "$pid_zeusd"
wait "$first_step"
kill -CONT "$pid_sim"
kill "$bound" 2>/dev/null
grep -q " 061 " "$work/first_step.log" || fail "zeusd did not step within 10 s after SIGCONT"
wait_count "$work/zeusd.log" " to=FAULT " 1 5 || fail "no FAULT after the stall (rx_lag hidden)"
wait_count "$work/zeusd.log" "faults .*rx_lag" 1 5 || fail "FAULT after the stall, but not rx_lag"
say "stall: FAULT rx_lag"
sleep 0.5  # the ECU's feedback is fresh again; zeusd stays in FAULT

# 2. Another sender of zeusd's own DBW_EnableCmd.
cansend vcan0 "$enable_frame" || fail "cansend $enable_frame"
wait_count "$work/zeusd.log" "faults .*foreign_sender" 1 5 || fail "no foreign_sender after cansend"
say "cansend $enable_frame: foreign_sender"

# 3. The recording so far, replayed.
seen="$(count "$work/zeusd.log" "faults .*foreign_sender")"
cp "$work/bus.log" "$work/old.log"
start replay 0 "$build/bin/zeus-can" replay socketcan:vcan0 "$work/old.log"
wait_count "$work/zeusd.log" "faults .*foreign_sender" $((seen + 1)) 20 || fail "no foreign_sender during zeus-can replay"
kill -INT "$pid_replay" 2>/dev/null
say "zeus-can replay: foreign_sender"

# 4. The controller goes error-passive (CAN_ERR_CRTL, CAN_ERR_CRTL_TX_PASSIVE).
cansend vcan0 20000004#0020000000000000 || fail "cansend of an error frame refused"
wait_count "$work/zeusd.log" "faults .*bus_error" 1 5 || fail "no bus_error after an error-passive error frame"
say "error-passive error frame: bus_error"

stop_zeusd
say "scenario done after $(($(date +%s) - t0)) s in the guest"
rm -rf "$work"

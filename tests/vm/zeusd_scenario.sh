#!/bin/sh
# zeusd_scenario.sh BUILD_DIR — runs INSIDE the guest (see run_in_vm.sh): zeusd, zeus-vehicle-sim
# and zeus-itest-commander on the kernel's vcan0 (socketcan:vcan0), DDS on the guest's loopback,
# the bus recorded by can-utils' `candump -L vcan0` and decoded by `zeus-dbc decode`:
#   1. engage and follow the client's steering/accel profile;
#   2. SIGKILL the client -> first safe-stop frame <= 110 ms after its last command, standstill,
#      Park, STANDBY;
#   3. re-engage a second client, inject a driver-override report with `cansend vcan0` (valid
#      counter and CRC from `zeus-dbc encode`) -> STANDBY, actuation released;
#   4. the ECU stays frozen (feedback silence) -> FAULT (rx_lag).
# Every wait is bounded (exit 1 with the logs' tails when one expires); the logs land in
# $ZEUS_VM_OUT/zeusd, where zeusd_vm_test.sh decodes and judges them on the host (native speed:
# the guest is an emulated CPU).
tag=vm.zeusd out=zeusd logs="zeusd c1 c2 sim inject"
needs="zeusd zeus-vehicle-sim zeus-itest-commander zeus-dbc zeus-vm-freeze-inject"
. "$(dirname "$0")/guest_lib.sh"
domain=42
mark() { echo "$1=$(now_ns)" >>"$work/marks"; }

cat >"$work/zeusd.yaml" <<EOF
vehicle:
  profile: $src/daemon/profiles/zeus_dbw.yaml
can:
  bus: "socketcan:vcan0"
link:
  domain_id: $domain
  unsecured_anyone_may_command: true
control:
  status_period_s: 0.5
EOF
export ZEUS_DDS_DOMAIN=$domain
: >"$work/marks"
t0=$(date +%s)

start bus 0 candump -L vcan0
start sim -10 "$build/bin/zeus-vehicle-sim" --bus socketcan:vcan0 --control "$work/sim.sock"
start zeusd -10 "$build/bin/zeusd" --config "$work/zeusd.yaml"
# One override frame per counter value, encoded while zeusd starts (see zeus-vm-freeze-inject).
c=0
while [ $c -lt 16 ]; do
  "$build/bin/zeus-dbc" encode "$dbc" DBW_SteeringReport DriverTorque=6 SteerEnabled=1 \
    --counter $c --integrity crc8_j1850:Checksum:Counter >>"$work/override_frames" || fail "zeus-dbc encode"
  c=$((c + 1))
done
wait_count "$work/zeusd.log" "started profile=" 1 60 || fail "zeusd did not start"
wait_count "$work/bus.log" " vcan0 100#" 1 10 || fail "no simulator frames on vcan0 (candump)"
say "zeusd up after $(($(date +%s) - t0)) s"
# Page in cansend and the injector now: loading them over 9p inside the override window would
# let the frozen ECU's silence (rx_lag after 100 ms) win the race (under icount, time spent
# waiting for the host's disk passes in the guest at full speed).
cansend >/dev/null 2>&1
"$build/bin/zeus-vm-freeze-inject" >/dev/null 2>&1

# 1. Engage and follow.
start c1 0 "$build/bin/zeus-itest-commander" --name c1 --log "$work/c1.cmdlog" --cruise 3.0
wait_count "$work/zeusd.log" " to=ENGAGED " 1 40 || fail "client 1 did not engage"
mark engaged1
say "engaged; following for 3 s"
sleep 3

# 2. SIGKILL of the client.
kill -KILL "$pid_c1"
mark killed1
wait_count "$work/zeusd.log" " to=SAFE_STOP " 1 5 || fail "no SAFE_STOP after SIGKILL"
wait_count "$work/zeusd.log" " to=STANDBY " 1 20 || fail "safe stop did not complete (standstill, Park)"
mark standby1
say "safe stop complete"

# 3. Driver override from the bus.
start c2 0 "$build/bin/zeus-itest-commander" --name c2 --log "$work/c2.cmdlog" --cruise 3.0
wait_count "$work/zeusd.log" " to=ENGAGED " 2 40 || fail "client 2 did not engage"
sleep 0.5
mark override
"$build/bin/zeus-vm-freeze-inject" socketcan:vcan0 "$pid_sim" "$dbc" DBW_SteeringReport \
  "$work/override_frames" 10 >"$work/inject.log" 2>&1 || fail "override injection failed"
wait_count "$work/zeusd.log" " to=STANDBY " 2 5 || fail "no STANDBY after the override frame"
# 4. The frozen ECU is feedback silence.
wait_count "$work/zeusd.log" " to=FAULT " 1 5 || fail "no FAULT after feedback silence"
mark fault
sleep 0.5
say "override and silence done after $(($(date +%s) - t0)) s"

kill -KILL "$pid_c2"
stop_zeusd

say "scenario done after $(($(date +%s) - t0)) s in the guest"
rm -rf "$work"

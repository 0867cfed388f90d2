#!/usr/bin/env bash
# harness_watchdog.sh BUILD OUT — command-watchdog trip latency distribution on vbus.
# One zeus-vehicle-sim + zeusd; per trial a fresh zeus-itest-commander engages, drives for
# 0.5 s and is SIGKILLed; latency = first safe-stop DBW_AccelCmd frame on the bus (recorded by
# `zeus-can record`, decoded by `zeus-dbc decode`) minus the send stamp of the last command
# zeusd held (the sequence zeusd logs at SAFE_STOP, looked up in the client's log; both
# CLOCK_REALTIME). The ideal is the profile's command timeout, 100 ms.
# "0.5 s": until it has sent 25 accel commands in Drive.
# Baseline, same run, same bus kind: the lateness of frames `zeus-can replay` puts on a vbus on
# a plain 100 Hz schedule (timer wake-up + vbus put, nothing else).
# ZEUS_WATCHDOG_TRIALS (default 30), ZEUS_WATCHDOG_BUDGET_S (default 300: stops early, says so).
# A FAULT between trials (the simulator starved by the machine's load: rx_lag) is reset with
# `zeusctl reset --local` and counted; a trial not ended by the watchdog is reported, not measured.
# Writes OUT/watchdog.md and OUT/watchdog/ (logs).
set -euo pipefail
build="$1"
out="$2"
trials="${ZEUS_WATCHDOG_TRIALS:-30}"
budget_s="${ZEUS_WATCHDOG_BUDGET_S:-300}"
src="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
dbc="$src/dbc/zeus_dbw.dbc"
for exe in zeusd zeus-vehicle-sim zeus-itest-commander zeus-can zeus-dbc zeusctl; do
  if [[ ! -x "$build/bin/$exe" ]]; then
    echo "harness_watchdog: needs $build/bin/$exe; skipped"
    exit 0
  fi
done
dir="$out/watchdog"
rm -rf "$dir"
mkdir -p "$dir"
bus="vbus:watchdog-$$"
# A DDS domain no parallel test uses (held until this script and its children end).
source "$(dirname "${BASH_SOURCE[0]}")/dds_domain_lock.sh"
lock_dds_domain harness_watchdog
export ZEUS_DDS_DOMAIN=$domain
# The processes under test ahead of builds sharing the machine, as the integration tests do.
prio=()
nice -n -10 true 2>/dev/null && prio=(nice -n -10)
pids=()
cleanup() {
  for p in "${pids[@]}"; do kill -KILL "$p" 2>/dev/null || true; done
  wait 2>/dev/null || true
}
trap cleanup EXIT
count() { grep -c -- "$2" "$1" 2>/dev/null || true; }
wait_count() { # FILE PATTERN N SECONDS
  local deadline=$((SECONDS + $4))
  while (($(count "$1" "$2") < $3)); do
    ((SECONDS < deadline)) || return 1
    sleep 0.05
  done
}
# percentiles FILE: min p50 p90 p99 max of one number per line (nearest rank)
percentiles() {
  sort -g "$1" | awk '{ v[NR] = $1 }
    function rank(p,  r) { r = int(p * NR + 0.999999); return v[r < 1 ? 1 : r] }
    END { if (NR) printf "%.1f %.1f %.1f %.1f %.1f", v[1], rank(0.5), rank(0.9), rank(0.99), v[NR]
          else printf "nan nan nan nan nan" }'
}
load_before="$(cut -d' ' -f1-3 /proc/loadavg)"

# ---- baseline: 300 frames at 10 ms through zeus-can replay
awk 'BEGIN { for (i = 0; i < 300; i++) printf "(%.6f) base 7FF#%02X\n", 1000 + i * 0.01, i % 256 }' \
  >"$dir/schedule.log"
base_bus="vbus:watchdog-base-$$"
"$build/bin/zeus-can" record "$base_bus" "$dir/baseline.log" --count 300 --duration 20 &
rec=$!
sleep 0.5
"${prio[@]}" "$build/bin/zeus-can" replay "$base_bus" "$dir/schedule.log"
wait "$rec" || true
# lateness of frame i = (stamp_i - stamp_0) - i * 10 ms, in ms
awk -F'[()]' 'NR == 1 { t0 = $2 } { printf "%.3f\n", (($2 - t0) - (NR - 1) * 0.01) * 1000 }' \
  "$dir/baseline.log" >"$dir/baseline_ms.txt"
read -r b_min b_p50 b_p90 b_p99 b_max <<<"$(percentiles "$dir/baseline_ms.txt")"

# ---- the watchdog trials
cat >"$dir/zeusd.yaml" <<EOF
vehicle:
  profile: $src/daemon/profiles/zeus_dbw.yaml
can:
  bus: "$bus"
link:
  domain_id: $ZEUS_DDS_DOMAIN
  stop_socket: "$dir/zeusd.sock"
  unsecured_anyone_may_command: true
control:
  status_period_s: 1.0
EOF
"${prio[@]}" "$build/bin/zeus-vehicle-sim" --bus "$bus" >"$dir/sim.log" 2>&1 &
pids+=($!)
"$build/bin/zeus-can" record "$bus" "$dir/bus.log" --filter 062:7FF >"$dir/record.log" 2>&1 &
recorder=$!
pids+=($recorder)
"${prio[@]}" "$build/bin/zeusd" --config "$dir/zeusd.yaml" >"$dir/zeusd.log" 2>&1 &
zeusd=$!
pids+=($zeusd)
wait_count "$dir/zeusd.log" "started profile=" 1 30 || { echo "harness_watchdog: zeusd did not start"; tail "$dir/zeusd.log"; exit 1; }
# The starved simulator can make zeusd FAULT (rx_lag, latched): reset it and go on, counted.
resets=0
reset_if_faulted() {
  [[ "$(grep -o ' to=[A-Z_]* ' "$dir/zeusd.log" | tail -n 1)" == " to=FAULT " ]] || return 0
  local n
  n=$(count "$dir/zeusd.log" " to=STANDBY ")
  # Reset needs the operator: the commander's lease, or zeusd's local socket (this harness).
  "$build/bin/zeusctl" reset --local --socket "$dir/zeusd.sock" >>"$dir/zeusctl.log" 2>&1 || true
  resets=$((resets + 1))
  wait_count "$dir/zeusd.log" " to=STANDBY " $((n + 1)) 10
}
done_trials=0
failed_trials=0
for ((i = 1; i <= trials; i++)); do
  if ((SECONDS > budget_s)); then
    echo "harness_watchdog: time budget ${budget_s}s reached after $done_trials trials"
    break
  fi
  reset_if_faulted || { echo "harness_watchdog: zeusd stays in FAULT"; break; }
  engaged=$(count "$dir/zeusd.log" " to=ENGAGED ")
  stops=$(count "$dir/zeusd.log" "from=ENGAGED to=SAFE_STOP ")
  ends=$(count "$dir/zeusd.log" " to=\(STANDBY\|FAULT\) ")
  "$build/bin/zeus-itest-commander" --name "wd$i" --log "$dir/wd$i.cmdlog" --pattern hold \
    --accel 0.5 >"$dir/wd$i.log" 2>&1 &
  client=$!
  ok=true
  wait_count "$dir/zeusd.log" " to=ENGAGED " $((engaged + 1)) 30 || ok=false
  # Killed while driving: 0.5 s of accel commands sent in Drive.
  $ok && { wait_count "$dir/wd$i.cmdlog" "accel_mps2=0.5000" 25 30 || ok=false; }
  kill -KILL "$client"
  wait "$client" 2>/dev/null || true
  $ok && { wait_count "$dir/zeusd.log" " to=\(STANDBY\|FAULT\) " $((ends + 1)) 30 || ok=false; }
  # Only a trial the command watchdog ended counts (not one a fault cut short).
  if $ok && (($(count "$dir/zeusd.log" "from=ENGAGED to=SAFE_STOP ") == stops + 1)); then
    # The command zeusd held (it names the sequence); the client logs before sending, so its
    # last line may be one that never arrived.
    seq=$(grep "from=ENGAGED to=SAFE_STOP " "$dir/zeusd.log" | tail -n 1 |
      sed -n 's/.*last_command_sequence=\([0-9]*\).*/\1/p')
    line=$(grep "^sent seq=${seq:-none} " "$dir/wd$i.cmdlog" || grep '^sent ' "$dir/wd$i.cmdlog" | tail -n 1)
    sed 's/.*wall_ns=\([0-9]*\) .*accel_mps2=\(.*\)/\1 \2/' <<<"$line" >>"$dir/last_commands.txt"
    done_trials=$((done_trials + 1))
  else
    echo "harness_watchdog: trial $i not counted (no engage, no drive or no watchdog safe stop)"
    failed_trials=$((failed_trials + 1))
    ((failed_trials < 5)) || break
  fi
done
load_after="$(cut -d' ' -f1-3 /proc/loadavg)"
kill -INT "$zeusd" 2>/dev/null || true
sleep 1
kill -TERM "$recorder" 2>/dev/null || true
wait "$recorder" 2>/dev/null || true
cleanup
pids=()

"$build/bin/zeus-dbc" decode --single-line "$dbc" "$dir/bus.log" >"$dir/bus.decoded"
# Per trial: the first AccelCmd frame after the last command that steps down below both that
# command and the frame before it (the jerk-limited safe-stop ramp's first step).
awk -v cmds="$dir/last_commands.txt" '
  BEGIN { while ((getline l < cmds) > 0) { split(l, f, " "); n++; t[n] = f[1] / 1e9; a[n] = f[2] } k = 1 }
  {
    stamp = substr($1, 2, length($1) - 2) + 0
    while (k < n && stamp > t[k + 1]) k++  # no safe-stop frame for trial k: not counted
    if (k > n) exit
    v = $0; sub(/.*AccelCmd: /, "", v); sub(/ .*/, "", v); v += 0
    if (stamp > t[k] && v < a[k] - 0.0005 && v < prev - 0.0005) { printf "%.3f\n", (stamp - t[k]) * 1000; k++ }
    prev = v
  }' "$dir/bus.decoded" >"$dir/latency_ms.txt"
measured=$(wc -l <"$dir/latency_ms.txt")
read -r w_min w_p50 w_p90 w_p99 w_max <<<"$(percentiles "$dir/latency_ms.txt")"
ratio() { awk -v a="$1" -v b="$2" 'BEGIN { if (b > 0) printf "%.1f", a / b; else printf "n/a" }'; }
over_p50=$(awk -v x="$w_p50" 'BEGIN { printf "%.1f", x - 100 }')
over_p99=$(awk -v x="$w_p99" 'BEGIN { printf "%.1f", x - 100 }')
{
  echo "## watchdog trip latency ($(date -u +%FT%TZ))"
  echo "machine: $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs), load $load_before before, $load_after after"
  echo "command: tests/bench/harness_watchdog.sh $build $out  (trials counted $done_trials of $trials, not counted $failed_trials, FAULT resets $resets, safe-stop frames found $measured)"
  echo
  echo "| ms | min | p50 | p90 | p99 | max |"
  echo "|---|---|---|---|---|---|"
  echo "| last command -> first safe-stop frame (ideal 100) | $w_min | $w_p50 | $w_p90 | $w_p99 | $w_max |"
  echo "| baseline: 100 Hz replay frame lateness | $b_min | $b_p50 | $b_p90 | $b_p99 | $b_max |"
  echo
  echo "overshoot past 100 ms: p50 $over_p50 ms, p99 $over_p99 ms; vs baseline lateness p50 $(ratio "$over_p50" "$b_p50")x, p99 $(ratio "$over_p99" "$b_p99")x"
  echo "over 110 ms: $(awk '$1 > 110' "$dir/latency_ms.txt" | wc -l) of $measured"
} | tee "$out/watchdog.md"
((measured == done_trials && done_trials > 0))

# zeusd_checks.awk — the verdict of zeusd_scenario.sh, read off the bus as candump recorded it
# and `zeus-dbc decode --single-line` decoded it (one frame per line:
#   (SECONDS) vcan0 ID#DATA :: Message(Signal: value unit, Other: 'Choice', ...)).
# -v marks=FILE (NAME=ns lines from the scenario), c1=FILE (first client's command log; the
# latency counts from the command zeusd held, matched by the sequence it logs at SAFE_STOP),
# zeusd=FILE (zeusd's log), steer_max=RAD (profile limit). Prints one line per check with its
# numbers; exits 1 when any check fails.

function value(sig,   at, rest) {  # first word after "(Sig: " or " Sig: ", quotes stripped
  at = index(decoded, "(" sig ": ")
  if (at == 0) at = index(decoded, " " sig ": ")
  if (at == 0) return ""
  rest = substr(decoded, at + length(sig) + 3)
  sub(/[ ,)].*/, "", rest)
  gsub(/'/, "", rest)
  return rest
}
function check(ok, what) {
  printf "[ %s ] %s\n", ok ? " OK " : "FAIL", what
  if (!ok) failures++
}
# Numeric whatever it is given: value() returns strings, and awk compares a string with a
# number as strings ("8e-04" > "0.55"), which once failed a run on a 0.0008 rad command.
function abs(x) { x += 0; return x < 0 ? -x : x }

BEGIN {
  while ((getline line < marks) > 0) {
    split(line, kv, "=")
    mark[kv[1]] = kv[2] / 1e9
  }
  # The command the watchdog timed out on: zeusd names its sequence when it leaves ENGAGED.
  while ((getline line < zeusd) > 0) {
    if (held_seq == "" && line ~ / from=ENGAGED to=SAFE_STOP .*last_command_sequence=/) {
      held_seq = line
      sub(/.*last_command_sequence=/, "", held_seq)
      sub(/ .*/, "", held_seq)
    }
  }
  close(zeusd)
  n_cmd = 0
  while ((getline line < c1) > 0) {
    if (line !~ /^sent seq=/) continue
    split(line, f, /[ =]/)  # sent seq N wall_ns T steer_rad S accel_mps2 A
    n_cmd++
    cmd_t[n_cmd] = f[5] / 1e9
    cmd_steer[n_cmd] = f[7] + 0
    cmd_accel[n_cmd] = f[9] + 0
    if (f[3] == held_seq) held = n_cmd
  }
  # The client logs before it sends: without the sequence, its last line is the best guess.
  if (!held) held = n_cmd
  while ((getline line < zeusd) > 0) {
    # ENGAGED -> STANDBY has one edge in the transition table: the driver override.
    if (line ~ / from=ENGAGED to=STANDBY /) zeusd_override = 1
    if (line ~ / to=FAULT /) zeusd_fault = 1
    if (zeusd_fault && line ~ /faults .*rx_lag/) zeusd_rx_lag = 1
  }
  follow_from = mark["engaged1"] + 0.5
  steer_lo = 1e9; steer_hi = -1e9; accel_lo = 1e9; accel_hi = -1e9
  j = 1
}

{
  t = substr($1, 2, length($1) - 2) + 0
  at = index($0, " :: ")
  if (at == 0) next
  decoded = substr($0, at + 4)
  msg = decoded
  sub(/\(.*/, "", msg)
}

# Every command frame of the run inside the profile's envelope (whatever the mode).
msg == "DBW_SteeringCmd" { n_env++; if (abs(value("SteerAngleCmd")) > steer_max + 1e-9) out_env++ }
msg == "DBW_AccelCmd" { n_env++; v = value("AccelCmd") + 0; if (v > 2.0 + 1e-9 || v < -3.5 - 1e-9) out_env++ }
msg == "DBW_BrakeCmd" { n_env++; if (value("BrakeDecelCmd") + 0 > 4.0 + 1e-9) out_env++ }

# 1. Following: active command frames between engagement (+0.5 s to settle) and the kill.
msg == "DBW_SteeringCmd" && t >= follow_from && t < mark["killed1"] && value("SteerCmdActive") == "Active" {
  v = value("SteerAngleCmd") + 0
  n_steer++
  if (n_steer == 1) steer_first_t = t
  steer_last_t = t
  if (v < steer_lo) steer_lo = v
  if (v > steer_hi) steer_hi = v
  while (j < n_cmd && cmd_t[j + 1] <= t) j++
  err = abs(v - cmd_steer[j])
  track_sum += err
  if (err > track_max) track_max = err
}
msg == "DBW_AccelCmd" && t >= follow_from && t < mark["killed1"] && value("LongCmdActive") == "Active" {
  v = value("AccelCmd") + 0
  if (v < accel_lo) accel_lo = v
  if (v > accel_hi) accel_hi = v
}

# 2. Safe stop: the first accel frame after the last command that steps down, below both that
# command and the frame before it. The ramp is jerk-limited per step, so the watchdog's own
# extra step (a fraction of a period after the last tick) may lower it by one raw step only.
msg == "DBW_AccelCmd" && held > 0 && t < mark["override"] && !safe_stop_t {
  v = value("AccelCmd") + 0
  if (t > cmd_t[held] && v < cmd_accel[held] - 0.0005 && v < prev_accel - 0.0005) safe_stop_t = t
  prev_accel = v
}
msg == "DBW_SpeedReport" && safe_stop_t && t < mark["override"] && !standstill_t {
  if (abs(value("VehicleSpeed")) < 0.05) standstill_t = t
}
msg == "DBW_GearReport" && standstill_t && t < mark["override"] && value("Gear") == "Park" {
  park_t = t
}

# 3. Override: the injected report, then what zeusd still actuates.
msg == "DBW_SteeringReport" && t >= mark["override"] && !override_t {
  if (abs(value("DriverTorque")) > 3) override_t = t
  else ecu_last_t = t
}
override_t && t > override_t && msg == "DBW_SteeringCmd" {
  if (value("SteerCmdActive") == "Active") steer_active_after++
  else if (!released_t) released_t = t
}
override_t && t > override_t && msg == "DBW_AccelCmd" && value("LongCmdActive") == "Active" {
  accel_active_after++
}
# 4. After FAULT: nothing actuated.
t > mark["fault"] && msg ~ /^DBW_(SteeringCmd|AccelCmd|BrakeCmd)$/ {
  after_fault++
  if (value("SteerCmdActive") == "Active" || value("LongCmdActive") == "Active" || value("BrakeCmdActive") == "Active") active_after_fault++
}

END {
  span = steer_last_t - steer_first_t
  rate = span > 0 ? (n_steer - 1) / span : 0
  check(n_steer > 100 && rate > 80 && rate < 120,
        sprintf("follow: %d active DBW_SteeringCmd frames in %.2f s (%.1f Hz, DBC cycle 10 ms)", n_steer, span, rate))
  check(steer_lo < -0.02 && steer_hi > 0.02 && steer_hi <= steer_max && -steer_lo <= steer_max,
        sprintf("follow: SteerAngleCmd in [%.4f, %.4f] rad: both signs of the sine, within +-%s", steer_lo, steer_hi, steer_max))
  mean = n_steer ? track_sum / n_steer : 1
  check(mean < 0.01 && track_max < 0.03,
        sprintf("follow: |SteerAngleCmd - client's latest steer_rad| mean %.4f max %.4f rad", mean, track_max))
  check(accel_hi > 0.4 && accel_hi <= 2.0 && accel_lo >= -3.5,
        sprintf("follow: AccelCmd in [%.3f, %.3f] m/s^2 (client asks 0.5 below cruise; limits -3.5..2.0)", accel_lo, accel_hi))
  check(n_env > 0 && out_env == 0,
        sprintf("envelope: %d steering/accel/brake command frames, %d outside |steer| <= %s rad, accel -3.5..2.0, brake <= 4.0", n_env, out_env, steer_max))
  latency_ms = safe_stop_t ? (safe_stop_t - cmd_t[held]) * 1000 : -1
  check(latency_ms > 50 && latency_ms <= 110,
        sprintf("SIGKILL: first safe-stop frame %.1f ms after the client's last command (seq %s%s; bound 110 ms)",
                latency_ms, held_seq == "" ? "?" : held_seq, held == n_cmd ? ", its last logged" : ", not its last logged"))
  check(standstill_t && park_t,
        sprintf("SIGKILL: standstill %.2f s after the first safe-stop frame, Park reported %.2f s after that", standstill_t - safe_stop_t, park_t - standstill_t))
  check(override_t && zeusd_override,
        sprintf("override: injected DBW_SteeringReport (DriverTorque 6 Nm) %.1f ms after the frozen ECU's last one; zeusd logged ENGAGED -> STANDBY (the override edge)", (override_t - ecu_last_t) * 1000))
  check(override_t && steer_active_after <= 1 && accel_active_after <= 1 && released_t,
        sprintf("override: %d steering / %d accel frame(s) still active after it; steering released %.1f ms after it", steer_active_after, accel_active_after, (released_t - override_t) * 1000))
  check(zeusd_fault && zeusd_rx_lag && after_fault > 0 && active_after_fault == 0,
        sprintf("silence: zeusd FAULT with rx_lag; %d command frames after it, %d active", after_fault, active_after_fault))
  printf "vm.zeusd: %d failure(s)\n", failures
  exit failures ? 1 : 0
}

#!/usr/bin/env bash
# harness_e2e_latency.sh BUILD OUT — end-to-end latency of the reference autonomy: from the
# LIDAR revolution's last UDP packet leaving the simulator to the first CAN frame zeusd puts on
# the bus after the command computed from that revolution.
# One drive (BUILD/tests/e2e_latency_drive): zeus-sim with the HDL-64E S2 rig (10 Hz, the
# shared corpus's sztaki calibration) and its 1280x720 camera streaming at 15 Hz, zeusd with
# the GNSS, LIDAR and camera drivers, zeus-autonomy driving the five-waypoint route. Three logs
# are joined per revolution:
#   zeus-sim --revolution-log: each data packet in which the azimuth passes 0 (zeusd's cut), its
#     UTC stamp and CLOCK_MONOTONIC send time; the revolution starting in packet k (the cloud's
#     stamp is its first firing) ends in packet k+1: that send time is t0;
#   zeus-autonomy --latency-log: the first command computed from each revolution (the cloud's
#     stamp, its arrival, the send time on CLOCK_MONOTONIC and CLOCK_REALTIME read together);
#   zeusd's candump recording: its own frames (T), stamped CLOCK_REALTIME as they were put on the
#     bus, carried onto CLOCK_MONOTONIC by that command's clock pair; the first at or after the
#     command's send is t1 (zeus_dbw steps on a command's arrival, so it is the frame carrying
#     it, or at worst a periodic one in the DDS hop before it).
# latency = t1 - t0, with its parts: t0 -> the cloud in the autonomy (zeus-sim's tail, zeusd's
# driver, DDS), -> the command sent (waiting for the cycle, perception, planning, NMPC), -> the
# frame (DDS, zeusd's step). p50/p99/max over at least 300 revolutions (the paper: p99 <= 100 ms).
# The figure is zeus-sim on its own real-time clock; ZEUS_E2E_CLOCK=lockstep steps it from the
# driver in 10 ms bursts instead, and the report says so in its first line (not the figure).
# ZEUS_E2E_SECONDS (default 45) sets the drive's length. Writes OUT/e2e_latency.md,
# OUT/e2e_latency.json and the logs in OUT/e2e_latency/.
set -euo pipefail
build="$1"
out="$(mkdir -p "$2" && cd "$2" && pwd)"
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
root="$(cd "$here/../.." && pwd)"
seconds="${ZEUS_E2E_SECONDS:-45}"
clock="${ZEUS_E2E_CLOCK:-realtime}"
case "$clock" in
  realtime) clock_arg=() ;;
  lockstep) clock_arg=(--lockstep) ;;
  *)
    echo "harness_e2e_latency: ZEUS_E2E_CLOCK must be realtime or lockstep, got '$clock'" >&2
    exit 2
    ;;
esac
drive="$build/tests/e2e_latency_drive"
for need in "$drive" "$build/bin/zeus-sim" "$build/bin/zeusd" "$build/bin/zeus-autonomy"; do
  if [[ ! -x "$need" ]]; then
    echo "harness_e2e_latency: needs $need; skipped"
    exit 0
  fi
done
calibration="$root/../shared/data/velodyne/calibration/64e_s2.1-sztaki.xml"
if [[ ! -f "$calibration" ]]; then
  echo "harness_e2e_latency: needs the shared corpus ($calibration); skipped"
  exit 0
fi

dir="$out/e2e_latency"
rm -rf "$dir"
mkdir -p "$dir"
drive_status=0
"$drive" "$dir" "$seconds" "${clock_arg[@]}" >"$dir/drive.out" 2>&1 || drive_status=$?
cat "$dir/drive.out"
if ((drive_status != 0)); then
  echo "harness_e2e_latency: the drive failed (exit $drive_status); logs in $dir"
  exit 1
fi

status=0
python3 - "$dir" "$out/e2e_latency.json" >"$out/e2e_latency.md" <<'PY' || status=$?
import bisect, json, sys
d, json_out = sys.argv[1], sys.argv[2]
drive = json.load(open(f"{d}/drive.json"))

def rows(path):
    return [l.split() for l in open(path) if l.strip() and not l.startswith("#")]

crossings = [(int(u), int(m)) for u, m in rows(f"{d}/revolutions.log")]
commands = [tuple(int(x) for x in r) for r in rows(f"{d}/commands.log")]
frames = []  # zeusd's own frames, CLOCK_REALTIME ns
for line in open(f"{d}/bus.log"):
    parts = line.split()
    if len(parts) >= 4 and parts[-1] == "T" and parts[0].startswith("("):
        sec, _, usec = parts[0].strip("()").partition(".")
        frames.append(int(sec) * 1_000_000_000 + int(usec.ljust(9, "0")[:9]))
frames.sort()
utcs = [u for u, _ in crossings]

samples, unmatched = [], 0
for stamp, arrived, sent_mono, sent_real, sequence in commands:
    k = bisect.bisect_left(utcs, stamp - 2_000_000)
    # The packet the revolution began in (its stamp is a firing inside it), then the next.
    if k + 1 >= len(crossings) or abs(utcs[k] - stamp) > 2_000_000:
        unmatched += 1
        continue
    if not 0.05e9 < utcs[k + 1] - utcs[k] < 0.15e9:  # a revolution not whole (packets skipped)
        unmatched += 1
        continue
    t0 = crossings[k + 1][1]
    f = bisect.bisect_left(frames, sent_real)
    if f >= len(frames):
        unmatched += 1
        continue
    t1 = frames[f] - (sent_real - sent_mono)
    samples.append({"sequence": sequence, "total": t1 - t0, "to_autonomy": arrived - t0,
                    "in_autonomy": sent_mono - arrived, "to_bus": t1 - sent_mono})

def pct(values, p):
    v = sorted(values)
    return v[min(len(v) - 1, int(p * len(v)))] if v else float("nan")

parts = [("total", "last packet sent -> first CAN frame"),
         ("to_autonomy", "-> the cloud in the autonomy (zeusd's driver, DDS)"),
         ("in_autonomy", "-> the command sent (cycle wait, perception, planning, NMPC)"),
         ("to_bus", "-> the CAN frame (DDS, zeusd's step)")]
stats = {key: {q: pct([s[key] for s in samples], p) / 1e6
               for q, p in (("p50", 0.5), ("p99", 0.99))} for key, _ in parts}
for key, _ in parts:
    stats[key]["max"] = max((s[key] for s in samples), default=float("nan")) / 1e6
# How far zeus-sim's LIDAR fell behind its own schedule (send time against UTC stamp).
behind = [m - u for u, m in crossings]
behind_ms = (max(behind) - min(behind)) / 1e6 if behind else float("nan")
real_time = drive["clock"] == "real time"
n = len(samples)
enough = n >= 300
print("# End-to-end latency: LIDAR revolution -> CAN command frame "
      f"({'REAL TIME: zeus-sim on its own clock' if real_time else 'LOCKSTEP: zeus-sim stepped in 10 ms bursts by the driver; NOT the real-time figure'})\n")
print(f"HDL-64E S2 at 10 Hz, 1280x720 camera at 15 Hz, zeusd (GNSS, LIDAR, camera drivers) and "
      f"zeus-autonomy on the five-waypoint route; {drive['seconds']:.0f} s drive, {n} revolutions "
      f"measured{'' if enough else ' (FEWER THAN 300)'}, {unmatched} not matched.\n")
print("| ms | p50 | p99 | max |\n|---|---|---|---|")
for key, words in parts:
    s = stats[key]
    print(f"| {words} | {s['p50']:.1f} | {s['p99']:.1f} | {s['max']:.1f} |")
verdict = "met" if n and stats["total"]["p99"] <= 100 else "NOT met"
print(f"\nThe paper's requirement, p99 <= 100 ms: {verdict}"
      f"{'' if real_time else ' (lockstep: says nothing about it)'}. "
      + (f"zeus-sim's LIDAR ran up to {behind_ms:.1f} ms behind its own schedule. " if real_time
         else "")
      + f"The drive: {drive['judge_line']}; "
      f"autonomy exit {drive['autonomy_exit']}"
      f"{'; ' + drive['machine_stall'] if drive['machine_stall'] else ''}.")
json.dump({"clock": drive["clock"], "revolutions": n, "unmatched": unmatched, "ms": stats,
           "sim_lidar_behind_ms": behind_ms, "samples": samples}, open(json_out, "w"))
sys.exit(0 if enough else 1)
PY
cat "$out/e2e_latency.md"
exit $status

#!/usr/bin/env bash
# harness_dds.sh BUILD OUT — the zeus link against ddsperf (cyclonedds-tools) in one run, on the
# same loopback Cyclone XML (the one zeus_interface applies by default: lo only, no multicast,
# same socket buffers), payload by payload and back to back so both see the same load:
#   command   ddsperf ping/pong 16 B reliable @100 Hz (round trip) and pub -> sub -l (one way)
#             vs bench_dds_link Command round trip and one way (zeus type + command QoS), and
#             bench_command_latency: client send -> the command's CAN frame on the bus through a
#             real zeusd on vbus (a 100 Hz client, the headline, and an irregular one)
#   cloud     2.1 MB best-effort @10 Hz      image  6.9 MB best-effort @30 Hz (round trips)
# Both sides are reduced the same way: 1 s windows, p50 = median of the windows' medians,
# p99 = the largest window p99 (how ddsperf prints them). ddsperf ping prints half the round
# trip (docs/link.md): round-trip rows compare with twice it; one-way rows with ddsperf's own
# one way (pub -> sub -l). Commands and large samples each run in three interleaved rounds.
# Bounded: about 3.5 minutes. Writes OUT/dds_vs_ddsperf.md. As root it raises
# net.core.rmem_max/wmem_max for the run (restored at exit); otherwise it says what the kernel
# caps the buffers at.
set -euo pipefail
build="$1"
out="$(mkdir -p "$2" && cd "$2" && pwd)"
bench="$build/bench/bench_dds_link"
e2e="$build/bench/bench_command_latency"
if [[ ! -x "$bench" ]] || ! command -v ddsperf >/dev/null; then
  echo "harness_dds: needs $bench and ddsperf (cyclonedds-tools); skipped"
  exit 0
fi

# Socket buffers: the XML asks for 32 MB receive / 8 MB send as a wish (max=); the kernel grants
# at most net.core.rmem_max / wmem_max.
want=33554432
old_r="$(sysctl -n net.core.rmem_max)"
old_w="$(sysctl -n net.core.wmem_max)"
restore() {
  if [[ -n "${raised:-}" ]]; then
    sysctl -q -w net.core.rmem_max="$old_r" net.core.wmem_max="$old_w" || true
    echo "harness_dds: restored net.core.rmem_max=$old_r wmem_max=$old_w"
  fi
}
trap restore EXIT
if ((old_r < want || old_w < want)); then
  if [[ "$(id -u)" == 0 ]] && sysctl -q -w net.core.rmem_max=$((old_r > want ? old_r : want)) \
    net.core.wmem_max=$((old_w > want ? old_w : want)) 2>/dev/null; then
    raised=1
    echo "harness_dds: raised net.core.rmem_max $old_r -> $(sysctl -n net.core.rmem_max)," \
      "wmem_max $old_w -> $(sysctl -n net.core.wmem_max) for this run"
  else
    echo "harness_dds: not root: net.core.rmem_max=$old_r wmem_max=$old_w stay; Cyclone runs" \
      "with buffers capped there and large samples may be lost (as root:" \
      "sysctl -w net.core.rmem_max=$want net.core.wmem_max=$want)"
  fi
fi

"$bench" --print-config >"$out/cyclone-loopback.xml"
export CYCLONEDDS_URI="file://$out/cyclone-loopback.xml"
export ZEUS_BENCH_SAMPLES_DIR="$out"
source "$(dirname "${BASH_SOURCE[0]}")/dds_domain_lock.sh"
lock_dds_domain harness_dds 4
# What zeus_interface sets with mallopt, for the "same heap" ddsperf rows.
heap_tunables="glibc.malloc.mmap_threshold=33554432:glibc.malloc.trim_threshold=268435456"
# ddsperf_oneway, ddsperf_stats, windows and zeus_run: what harness_security.sh shares.
source "$(dirname "${BASH_SOURCE[0]}")/ddsperf_lib.sh"

# ddsperf_run LOG RATE SIZE SECONDS [FLAGS] [GLIBC_TUNABLES]: one ddsperf ping/pong run.
ddsperf_run() {
  local log="$1" rate="$2" size="$3" secs="$4" flags="${5:-}" tunables="${6:-}"
  env ${tunables:+GLIBC_TUNABLES=$tunables} ddsperf $flags -D $((secs + 3)) -i "$domain" pong \
    >/dev/null 2>&1 &
  local pong=$!
  sleep 0.5
  env ${tunables:+GLIBC_TUNABLES=$tunables} timeout $((secs + 10)) ddsperf $flags -D "$secs" \
    -i "$domain" ping "${rate}Hz" size "$size" >"$log" 2>&1 || true
  kill "$pong" 2>/dev/null || true
  wait "$pong" 2>/dev/null || true
}

table="$out/dds_vs_ddsperf.md"
{
  echo "## dds link vs ddsperf ($(date -u +%FT%TZ))"
  echo "machine: $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs)," \
    "load $(cut -d' ' -f1-3 /proc/loadavg) at start, net.core.rmem_max" \
    "$(sysctl -n net.core.rmem_max) wmem_max $(sysctl -n net.core.wmem_max)"
  echo
  echo "| zeus | ddsperf | ddsperf p50 / p99 µs | zeus p50 / p99 µs | ratio p50 / p99 |" \
    "ratio median-window p99 | ddsperf recv/exp | zeus recv/sent |"
  echo "|---|---|---|---|---|---|---|---|"
} >"$table"

# row ZEUS_LABEL DDSPERF_LABEL "d50 d99 drx dexp dmed99" "z50 z99 zrx zsent zmed99" [FACTOR on
# ddsperf's figure]. p99 is the worst 1 s window's (one stall decides it); the median window p99
# beside it is the steadier figure.
row() {
  python3 - "$1" "$2" $3 $4 "${5:-1}" >>"$table" <<'PY'
import sys
zl, dl, d50, d99, drx, dexp, dm99, z50, z99, zrx, zsent, zm99, factor = sys.argv[1:]
d50, d99, dm99 = (float(x) * float(factor) for x in (d50, d99, dm99))
f = lambda x: "%.0f" % float(x)
r = lambda a, b: ("%.2f" % (float(a) / b)) if b > 0 else "-"
print(f"| {zl} | {dl} | {f(d50)} / {f(d99)} | {f(z50)} / {f(z99)} | {r(z50, d50)} / {r(z99, d99)} "
      f"| {r(zm99, dm99)} | {drx}/{dexp} | {zrx}/{zsent} |")
PY
}

# Commands: three rounds of ddsperf ping/pong (round trip), ddsperf pub -> sub -l (one way:
# ddsperf's own, one cold leg, stamped on one clock), zeus's command round trip and zeus's send
# -> CAN frame with a 100 Hz client, so a load change hits all of them alike.
: >"$out/command_rounds.txt"
: >"$out/command_e2e_steady_rounds.txt"
pings=() subs=() cmd_sent=0 e2e_sent=0
for ((r = 1; r <= 3; r++)); do
  ddsperf_run "$out/ddsperf_command_$r.log" 100 16 4
  pings+=("$out/ddsperf_command_$r.log")
  ddsperf_oneway "$out/ddsperf_oneway_$r.log" 4
  subs+=("$out/ddsperf_oneway_$r.log")
  rm -f "$out/command.txt"
  cmd_sent=$((cmd_sent + $(zeus_run "$bench" CommandRoundTrip 0.34)))
  [[ -f "$out/command.txt" ]] && awk -v r="$r" '{ $1 = $1 + 1000 * r; print }' \
    "$out/command.txt" >>"$out/command_rounds.txt"
  if [[ -x "$e2e" ]]; then
    rm -f "$out/command_e2e_steady.txt"
    e2e_sent=$((e2e_sent + $(zeus_run "$e2e" CommandToCanFrameSteady 0.34)))
    [[ -f "$out/command_e2e_steady.txt" ]] && awk -v r="$r" '{ $1 = $1 + 1000 * r; print }' \
      "$out/command_e2e_steady.txt" >>"$out/command_e2e_steady_rounds.txt"
  fi
done
d_rtt="$(ddsperf_stats 16 100 4 "${pings[@]}")"
d_oneway="$(ddsperf_stats 16 100 4 "${subs[@]}")"
row "Command round trip, command QoS" "16 B ping/pong, printed × 2 (round trip)" "$d_rtt" \
  "$(windows "$out/command_rounds.txt" 1 "$cmd_sent")" 2
row "Command one way (client → reader process)" "16 B pub → sub (one way)" "$d_oneway" \
  "$(windows "$out/command_rounds.txt" 2 "$cmd_sent")"
e2e_failed() {
  echo "| $2 | failed: $(grep -m1 -o 'ERROR OCCURRED.*' \
    "$out/bench_command_latency_$1.log" || echo 'see its log') | | | | | | |" >>"$table"
}
if [[ -x "$e2e" ]]; then
  label="Command send → CAN frame, client at 100 Hz (zeusd steps on arrival)"
  if ((e2e_sent > 0)); then
    z="$(windows "$out/command_e2e_steady_rounds.txt" 1 "$e2e_sent")"
    row "$label" "16 B pub → sub (one way)" "$d_oneway" "$z"
    row "$label" "16 B ping/pong, printed × 2 (round trip)" "$d_rtt" "$z" 2
  else
    e2e_failed CommandToCanFrameSteady "$label"
  fi
  label="Command send → CAN frame, irregular ~33 Hz client (first frame moved toward it)"
  rm -f "$out/command_e2e_irregular.txt"
  sent="$(zeus_run "$e2e" CommandToCanFrameIrregular)"
  if ((sent > 0)); then
    row "$label" "16 B pub → sub (one way)" "$d_oneway" \
      "$(windows "$out/command_e2e_irregular.txt" 1 "$sent")"
  else
    e2e_failed CommandToCanFrameIrregular "$label"
  fi
fi

# Large samples: three rounds of ddsperf (glibc's default heap), ddsperf with the heap settings
# zeus applies, and zeus, so a load change on the shared machine hits all three alike.
rounds=3
interleaved() {
  local name="$1" label="$2" filter="$3" rate="$4" size="$5" secs="$6" sent total=0 r
  local plain=() heap=()
  : >"$out/${name}_rounds.txt"
  for ((r = 1; r <= rounds; r++)); do
    ddsperf_run "$out/ddsperf_${name}_$r.log" "$rate" "$size" "$secs" -u
    plain+=("$out/ddsperf_${name}_$r.log")
    ddsperf_run "$out/ddsperf_${name}_heap_$r.log" "$rate" "$size" "$secs" -u "$heap_tunables"
    heap+=("$out/ddsperf_${name}_heap_$r.log")
    rm -f "$out/$name.txt"
    sent="$(zeus_run "$bench" "$filter" 0.34)"
    total=$((total + sent))
    [[ -f "$out/$name.txt" ]] && awk -v r="$r" '{ $1 = $1 + 1000 * r; print }' "$out/$name.txt" \
      >>"$out/${name}_rounds.txt"
  done
  local z
  z="$(windows "$out/${name}_rounds.txt" 1 "$total")"
  row "$label" "$size B -u, printed × 2" "$(ddsperf_stats "$size" "$rate" "$secs" "${plain[@]}")" \
    "$z" 2
  row "$label" "$size B -u, same heap, printed × 2" \
    "$(ddsperf_stats "$size" "$rate" "$secs" "${heap[@]}")" "$z" 2
}
interleaved cloud "HDL-64 cloud 2.1 MB @10 Hz round trip" CloudRoundTrip 10 2128000 4
interleaved image "1920×1200 rgb8 6.9 MB @30 Hz round trip" ImageRoundTrip 30 6912000 3
echo >>"$table"
python3 - "$out" >>"$table" <<'PY'
import json, sys
def bench(name):
    try:
        return json.load(open(f"{sys.argv[1]}/{name}.json"))["benchmarks"][0]
    except Exception:
        return None
for name in ("CommandToCanFrameSteady", "CommandToCanFrameIrregular"):
    e = bench(f"bench_command_latency_{name}")
    if e and "frame_rate_hz" in e:
        print(f"{name}: {int(e['superseded'])} of {int(e['sent'])} commands superseded before "
              f"reaching the bus, {int(e['attempts'])} attempt(s), DBW_SteeringCmd at "
              f"{e['frame_rate_hz']:.1f} Hz on the bus; to the frame carrying all of the 5 mrad "
              f"step (the rate limit spreads it over short steps): p50 {e['full_p50_us']:.0f} / "
              f"p99 {e['full_p99_us']:.0f} µs.")
for name in ("CommandRoundTrip", "CloudRoundTrip", "ImageRoundTrip"):
    b = bench(f"bench_dds_link_{name}")
    if b and "write_p50_us" in b:
        print(f"{name}: p50 time inside dds_write {b['write_p50_us']:.0f} µs.")
PY
echo "load $(cut -d' ' -f1-3 /proc/loadavg) at end" >>"$table"
cat "$table"

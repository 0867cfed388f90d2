#!/usr/bin/env bash
# harness_dds.sh BUILD OUT — zeus link round trips (bench_dds_link) against ddsperf ping/pong
# on the same loopback Cyclone configuration, payload by payload and back to back, so both see
# the same machine load. Writes OUT/dds_vs_ddsperf.md. Bounded: about 70 s in all.
set -euo pipefail
build="$1"
out="$2"
mkdir -p "$out"
bench="$build/bench/bench_dds_link"
if [[ ! -x "$bench" ]] || ! command -v ddsperf >/dev/null; then
  echo "harness_dds: needs $bench and ddsperf (cyclonedds-tools); skipped"
  exit 0
fi
# Same XML the zeus library applies by default (lo only, no multicast, big messages/buffers).
"$bench" --print-config >"$out/cyclone-loopback.xml"
export CYCLONEDDS_URI="file://$out/cyclone-loopback.xml"
domain=$((100 + $$ % 100))

# ddsperf_rtt NAME RATE SIZE SECONDS [-u]: "p50_us p99_us received expected"
ddsperf_rtt() {
  local name="$1" rate="$2" size="$3" secs="$4" flags="${5:-}"
  ddsperf $flags -D $((secs + 3)) -i "$domain" pong >/dev/null 2>&1 &
  local pong=$!
  sleep 0.5
  ddsperf $flags -D "$secs" -i "$domain" ping "${rate}Hz" size "$size" >"$out/ddsperf_$name.log" 2>&1 || true
  kill "$pong" 2>/dev/null || true
  wait "$pong" 2>/dev/null || true
  # Per-second lines: take the median of the 50% column and the max of the 99% column;
  # skip the first second (discovery).
  python3 - "$out/ddsperf_$name.log" "$size" "$rate" "$secs" <<'PY'
import re, statistics, sys
log, size, rate, secs = sys.argv[1], sys.argv[2], float(sys.argv[3]), int(sys.argv[4])
p50, p99, cnt = [], [], 0
for line in open(log):
    m = re.search(r"size %s .* 50%% ([0-9.]+)us .* 99%% ([0-9.]+)us .* cnt (\d+)" % size, line)
    if m:
        p50.append(float(m.group(1))); p99.append(float(m.group(2))); cnt += int(m.group(3))
if not p50:
    print("nan nan 0 0"); sys.exit()
print(statistics.median(p50[1:] or p50), max(p99[1:] or p99), cnt, int(rate * (secs - 1)))
PY
}

# zeus_rtt FILTER: "p50_us p99_us received sent"
zeus_rtt() {
  ZEUS_DDS_DOMAIN="$domain" "$bench" --benchmark_filter="$1" \
    --benchmark_out="$out/bench_dds_link_$1.json" --benchmark_out_format=json >/dev/null 2>&1 || true
  python3 - "$out/bench_dds_link_$1.json" <<'PY'
import json, sys
try:
    b = json.load(open(sys.argv[1]))["benchmarks"][0]
    print(b["p50_us"], b["p99_us"], int(b["sent"] - b["lost"]), int(b["sent"]))
except Exception:
    print("nan nan 0 0")
PY
}

{
  echo "## dds link vs ddsperf ($(date -u +%FT%TZ))"
  echo "machine: $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs), load $(cut -d' ' -f1-3 /proc/loadavg), net.core.rmem_max $(sysctl -n net.core.rmem_max)"
  echo
  echo "| payload | QoS | ddsperf p50 / p99 us | zeus p50 / p99 us | ratio p50 / p99 | ddsperf recv/exp | zeus recv/sent |"
  echo "|---|---|---|---|---|---|---|"
} >"$out/dds_vs_ddsperf.md"

row() {
  local label="$1" qos="$2" d z
  d=($3)
  z=($4)
  python3 - "$label" "$qos" "${d[@]}" "${z[@]}" >>"$out/dds_vs_ddsperf.md" <<'PY'
import sys
label, qos, d50, d99, drx, dexp, z50, z99, zrx, zsent = sys.argv[1:]
f = lambda x: "%.0f" % float(x)
r = lambda a, b: ("%.2f" % (float(a) / float(b))) if float(b) > 0 else "-"
print(f"| {label} | {qos} | {f(d50)} / {f(d99)} | {f(z50)} / {f(z99)} | {r(z50, d50)} / {r(z99, d99)} | {drx}/{dexp} | {zrx}/{zsent} |")
PY
}

row "command (16 B ddsperf, zeus Command)" "reliable" "$(ddsperf_rtt command 100 16 6)" "$(zeus_rtt Command)"
row "HDL-64 cloud 2.1 MB @10 Hz" "best-effort" "$(ddsperf_rtt cloud 10 2128000 11 -u)" "$(zeus_rtt Cloud)"
row "1920x1200 rgb8 6.9 MB @30 Hz" "best-effort" "$(ddsperf_rtt image 30 6912000 6 -u)" "$(zeus_rtt Image)"
cat "$out/dds_vs_ddsperf.md"

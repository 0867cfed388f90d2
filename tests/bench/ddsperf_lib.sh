# ddsperf_lib.sh — sourced by harness_dds.sh and harness_security.sh: ddsperf's one-way run and
# the one reduction both sides of a comparison get (1 s windows; p50 = median of the windows'
# medians, p99 = the largest window p99, as ddsperf prints them), and one zeus benchmark's run.
# Needs $domain and $out set.
# ddsperf_oneway LOG SECONDS [PUB_XML SUB_XML]: ddsperf pub 100 Hz 16 B -> sub with latency
# (-l) on domain $domain; the sub's "sublat" lines, one way on one clock, go to LOG in the
# ping/pong line format ddsperf_stats reads. PUB_XML and SUB_XML: each side's Cyclone XML (its
# own identity when secured); without them both take CYCLONEDDS_URI.
ddsperf_oneway() {
  local log="$1" secs="$2" pub_xml="${3:-}" sub_xml="${4:-}"
  env ${sub_xml:+CYCLONEDDS_URI=file://$sub_xml} ddsperf -l -D $((secs + 3)) -i "$domain" sub \
    >"$log.raw" 2>&1 &
  local sub=$!
  sleep 0.5
  env ${pub_xml:+CYCLONEDDS_URI=file://$pub_xml} timeout $((secs + 10)) ddsperf -D "$secs" \
    -i "$domain" pub 100Hz size 16 >"$log.pub" 2>&1 || true
  sleep 1.2  # the sub prints a second's line at the end of it
  kill "$sub" 2>/dev/null || true
  wait "$sub" 2>/dev/null || true
  grep sublat "$log.raw" >"$log" || true
}

# ddsperf_stats SIZE RATE SECONDS LOG...: "p50_us p99_us received expected median_p99_us" over
# the per-second lines of all logs; each log's first second (discovery) is left out of the percentiles.
ddsperf_stats() {
  python3 - "$@" <<'PY'
import re, statistics, sys
size, rate, secs, logs = sys.argv[1], float(sys.argv[2]), int(sys.argv[3]), sys.argv[4:]
p50, p99, cnt = [], [], 0
for log in logs:
    first = True
    for line in open(log):
        m = re.search(r"size %s .* 50%% ([0-9.]+)us .* 99%% ([0-9.]+)us .* cnt (\d+)" % size, line)
        if not m:
            continue
        cnt += int(m.group(3))
        if not first:
            p50.append(float(m.group(1))); p99.append(float(m.group(2)))
        first = False
if not p50:
    print("nan nan", cnt, int(rate * secs * len(logs)), "nan"); sys.exit()
print(statistics.median(p50), max(p99), cnt, int(rate * secs * len(logs)), statistics.median(p99))
PY
}

# windows FILE COLUMN SENT: the same reduction over a zeus samples file ("send_s rtt_us oneway_us"):
# "p50_us p99_us received sent median_p99_us"
windows() {
  python3 - "$1" "$2" "$3" <<'PY'
import statistics, sys
path, col, sent = sys.argv[1], int(sys.argv[2]), sys.argv[3]
try:
    rows = [l.split() for l in open(path) if l.strip()]
except OSError:
    rows = []
if not rows:
    print("nan nan 0", sent, "nan"); sys.exit()
def pct(v, p):
    v = sorted(v); return v[min(len(v) - 1, int(p * len(v)))]
win = {}
for r in rows:
    win.setdefault(int(float(r[0])), []).append(float(r[col]))
print(statistics.median(pct(v, 0.5) for v in win.values()),
      max(pct(v, 0.99) for v in win.values()), len(rows), sent,
      statistics.median(pct(v, 0.99) for v in win.values()))
PY
}

# zeus_run BINARY FILTER [SCALE]: runs one benchmark (SCALE: fraction of its samples); prints
# "sent" from its JSON (0 if it failed).
zeus_run() {
  local bin="$1" filter="$2" scale="${3:-1}"
  local tag="$(basename "$bin")_${filter//[^A-Za-z0-9_]/_}"  # BM_X/arg, X$: a plain file name
  ZEUS_BENCH_COUNT_SCALE="$scale" ZEUS_DDS_DOMAIN="$domain" timeout 90 "$bin" --benchmark_filter="$filter" \
    --benchmark_out="$out/$tag.json" --benchmark_out_format=json >"$out/$tag.log" 2>&1 || true
  python3 - "$out/$tag.json" <<'PY'
import json, sys
try:
    b = json.load(open(sys.argv[1]))["benchmarks"][0]
    print(int(b["sent"]))
except Exception:
    print(0)
PY
}

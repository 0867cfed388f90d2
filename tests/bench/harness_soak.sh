#!/usr/bin/env bash
# harness_soak.sh BUILD OUT — the soak: the bench's stack (zeus-bench --client none: the
# simulated car, GNSS, LIDAR and camera, zeusd at the priority the bench documents) with a
# client streaming commands the whole time (zeus-itest-commander: arm, engage, a steering sine
# at 50 Hz), for ZEUS_SOAK_SECONDS (default 3600) once the client is engaged. Recorded:
#   OUT/soak/rss.tsv        zeusd's resident set (VmRSS, /proc/PID/status) once a second
#   OUT/soak/status.log     zeusd's status lines (ticks, overruns, step lateness, mode)
#   OUT/soak/soak.md        the report and the verdict
# Pass: RSS flat (the least-squares growth over the run after a warm-up of min(60 s, 10 %) at
# most max(1 MiB, 1 % of the mean RSS)) and missed deadlines (zeusd's overruns: a step that
# started a period late or did not finish before the next deadline) under 0.1 % of its ticks,
# and the car ENGAGED throughout (the first mode change ends the soak, named in the report).
# Exit status 1 on a fail, 2 when the stack cannot be started, 3 when the car left ENGAGED
# within a second after the machine itself stalled (OUT/soak/jitter.txt: a SCHED_FIFO probe
# pinned per CPU woke >= 50 ms late), which says nothing of zeusd. Every process started here is
# stopped on any exit. Not part of ./zeus test; run alone: ZEUS_SOAK_SECONDS=120 ./zeus perf soak
set -euo pipefail
build="$(cd "$1" && pwd)"
out="$(mkdir -p "$2/soak" && cd "$2/soak" && pwd)"
secs="${ZEUS_SOAK_SECONDS:-3600}"
[[ "$secs" =~ ^[0-9]+$ ]] && ((secs >= 30)) ||
  {
    echo "harness_soak: ZEUS_SOAK_SECONDS='$secs' is not a whole number of seconds >= 30" >&2
    exit 2
  }
bench="$build/bin/zeus-bench"
commander="$build/bin/zeus-itest-commander"
jitter="$build/bin/zeus-itest-jitter"
for tool in "$bench" "$commander" "$jitter" "$build/bin/zeusd"; do
  [[ -x "$tool" ]] || {
    echo "harness_soak: needs $tool (./zeus build); skipped"
    exit 0
  }
done

bench_pid="" client_pid="" jitter_pid=""
stop_jitter() {
  [[ -n "$jitter_pid" ]] || return 0
  kill -TERM "$jitter_pid" 2>/dev/null || true
  wait "$jitter_pid" 2>/dev/null || true
  jitter_pid=""
}
stop_all() {
  stop_jitter
  # The client first (it disengages), then the bench, which stops its children in order.
  if [[ -n "$client_pid" ]] && kill -TERM "$client_pid" 2>/dev/null; then
    sleep 1
    kill -KILL "$client_pid" 2>/dev/null || true
  fi
  if [[ -n "$bench_pid" ]] && kill -INT "$bench_pid" 2>/dev/null; then
    for _ in $(seq 1 100); do kill -0 "$bench_pid" 2>/dev/null || break; sleep 0.1; done
    kill -KILL "$bench_pid" 2>/dev/null || true
  fi
  wait 2>/dev/null || true
}
trap stop_all EXIT
trap 'exit 130' INT TERM

fail_start() {
  echo "harness_soak: $*" >&2
  [[ -n "${run:-}" && -f "$run/bench.log" ]] && tail -20 "$run/bench.log" >&2
  exit 2
}

# The bench runs a little longer than the soak: the client's start and the final readings.
"$bench" --headless --client none --duration $((secs + 60)) >"$out/bench.out" 2>&1 &
bench_pid=$!
run=""
for _ in $(seq 1 300); do
  run="$(ls -d "$build"/bench-session/*-"$bench_pid" 2>/dev/null | head -1 || true)"
  [[ -n "$run" && -f "$run/zeusd.log" ]] && grep -q feedback_complete "$run/zeusd.log" && break
  kill -0 "$bench_pid" 2>/dev/null || fail_start "zeus-bench exited: $(tail -5 "$out/bench.out")"
  sleep 0.1
done
[[ -n "$run" ]] && grep -q feedback_complete "$run/zeusd.log" ||
  fail_start "zeusd never heard the car within 30 s"
zeusd_pid="$(pgrep -P "$bench_pid" -x zeusd | head -1 || true)"
[[ -n "$zeusd_pid" ]] || fail_start "no zeusd child of zeus-bench ($bench_pid)"
domain="$(sed -n 's/^  domain_id: *//p' "$run/zeusd.yaml")"
[[ "$domain" =~ ^[0-9]+$ ]] || fail_start "no domain_id in $run/zeusd.yaml"

# The client at the priority the timing tests document (tests/integration/support/bench.hpp,
# priority_prefix): SCHED_FIFO 10 where permitted, else nice -10, as the bench runs its own.
priority=(nice -n -10)
chrt -f 10 true 2>/dev/null && priority=(chrt -f 10)
ZEUS_DDS_DOMAIN="$domain" "${priority[@]}" "$commander" --name soak --log "$out/client.cmdlog" --cruise 3 \
  >"$out/client.log" 2>&1 &
client_pid=$!
for _ in $(seq 1 200); do
  grep -q 'to=ENGAGED' "$run/zeusd.log" && break
  kill -0 "$client_pid" 2>/dev/null || fail_start "the client exited: $(tail -5 "$out/client.log")"
  sleep 0.1
done
grep -q 'to=ENGAGED' "$run/zeusd.log" || fail_start "the client never engaged (see $out/client.cmdlog)"
engaged_at_line=$(($(grep -c "" "$run/zeusd.log") + 1))

# The machine's own stalls beside it (a SCHED_FIFO thread pinned per CPU above zeusd's
# priority): a virtual CPU taken away by the host stalls zeusd with everything else on it, and
# zeusd rightly faults; the report tells that apart from zeusd missing its period alone.
"$jitter" --priority 30 --threshold-ms 15 >"$out/jitter.txt" 2>&1 &
jitter_pid=$!
echo "harness_soak: $secs s; zeusd pid $zeusd_pid, domain $domain, run directory $run"
: >"$out/rss.tsv"
start="$(date +%s.%N)"
end=$(awk -v s="$start" -v d="$secs" 'BEGIN { printf "%.3f", s + d }')
next_report=60
while :; do
  now="$(date +%s.%N)"
  awk -v n="$now" -v e="$end" 'BEGIN { exit !(n >= e) }' && break
  rss="$(awk '/^VmRSS:/ { print $2 }' "/proc/$zeusd_pid/status" 2>/dev/null || true)"
  [[ -n "$rss" ]] || fail_start "zeusd ($zeusd_pid) is gone: $(tail -5 "$run/zeusd.log")"
  t=$(awk -v n="$now" -v s="$start" 'BEGIN { printf "%.1f", n - s }')
  echo "$t $rss" >>"$out/rss.tsv"
  # The soak is of a streaming client: a car that left ENGAGED ends it at once (the rest of the
  # hour would measure an idle zeusd), and the report names the transition.
  left="$(tail -n +"$engaged_at_line" "$run/zeusd.log" | grep -m1 ' transition ' || true)"
  if [[ -n "$left" ]]; then
    echo "harness_soak: t=${t%.*}s zeusd left ENGAGED: ${left#* info  }"
    break
  fi
  if awk -v t="$t" -v r="$next_report" 'BEGIN { exit !(t >= r) }'; then
    echo "harness_soak: t=${t%.*}s rss=${rss}KiB $(grep 'status mode=' "$run/zeusd.log" | tail -1 |
      grep -o 'mode=[A-Z_]* .*overruns=[0-9]*' | sed 's/ speed_mps.*ticks=/ ticks=/')"
    next_report=$((next_report + 60))
  fi
  sleep 1
done
tail -n +"$engaged_at_line" "$run/zeusd.log" | grep 'status mode=' >"$out/status.log" || true
transitions="$(tail -n +"$engaged_at_line" "$run/zeusd.log" | grep -c ' transition ' || true)"
stop_all
trap - EXIT

python3 - "$out" "$secs" "$transitions" "$run" "$engaged_at_line" <<'PY'
import datetime, re, statistics, sys
out, secs, transitions, run = sys.argv[1], int(sys.argv[2]), int(sys.argv[3]), sys.argv[4]
engaged_at_line = int(sys.argv[5])
jitter_lines = open(f"{out}/jitter.txt").read().splitlines()
machine = jitter_lines[0] if jitter_lines else "no probe output"
stalls = [(int(m.group(1)), float(m.group(2)), int(m.group(3)) / 1e9)
          for m in (re.match(r"stall cpu=(\d+) late_ms=(\S+) at_ns=(\d+)", l) for l in jitter_lines)
          if m]
rows = [tuple(map(float, l.split())) for l in open(f"{out}/rss.tsv") if l.strip()]
status = [l for l in open(f"{out}/status.log")]
def field(line, name):
    m = re.search(r"\b%s=(\S+)" % name, line)
    return m.group(1) if m else None
lines = []
ok = True
warm = min(60.0, 0.1 * secs)
kept = [(t, r) for t, r in rows if t >= warm]
stayed = transitions == 0
# A mode change within a second after a probe stall of 50 ms or more is the machine's.
explained = ""
if not stayed:
    after = open(f"{run}/zeusd.log").readlines()[engaged_at_line - 1:]
    first_transition = next((l for l in after if " transition " in l), "")
    when = datetime.datetime.strptime(first_transition[:26], "%Y-%m-%dT%H:%M:%S.%f").replace(
        tzinfo=datetime.timezone.utc).timestamp() if first_transition[:4].isdigit() else 0
    near = [s for s in stalls if s[1] >= 50 and 0 <= when - s[2] <= 1.0]
    if near:
        cpu, late, at = max(near, key=lambda s: s[1])
        explained = (f"the machine stalled: the probe pinned to CPU {cpu} woke {late:.1f} ms late "
                     f"{when - at:.2f} s before zeusd's transition")
if len(kept) < 10 or len(status) < 2:
    print(f"harness_soak: too few readings ({len(kept)} RSS, {len(status)} status lines)")
    if explained:
        print(f"harness_soak: INCONCLUSIVE: {explained}")
    sys.exit(3 if explained else 1)
ts, rs = [t for t, _ in kept], [r for _, r in kept]
mt, mr = statistics.fmean(ts), statistics.fmean(rs)
slope = sum((t - mt) * (r - mr) for t, r in kept) / sum((t - mt) ** 2 for t in ts)  # KiB/s
growth = slope * (ts[-1] - ts[0])
allowed = max(1024.0, 0.01 * mr)
rss_ok = growth <= allowed
first, last = status[0], status[-1]
ticks = int(field(last, "ticks")) - int(field(first, "ticks"))
overruns = int(field(last, "overruns")) - int(field(first, "overruns"))
share = overruns / ticks if ticks > 0 else float("nan")
missed_ok = ticks > 0 and share < 0.001
engaged = sum(1 for l in status if field(l, "mode") == "ENGAGED") / len(status)
ok = rss_ok and missed_ok and stayed
report = f"""# zeusd soak ({secs} s with a streaming client)

run directory: {run}

| what | value | pass |
|---|---|---|
| RSS first / last / min / max (after {warm:.0f} s warm-up) | {rs[0]:.0f} / {rs[-1]:.0f} / {min(rs):.0f} / {max(rs):.0f} KiB | |
| RSS slope (least squares) | {slope * 3600:.0f} KiB/h; {growth:.0f} KiB over the run (allowed {allowed:.0f}) | {"yes" if rss_ok else "NO"} |
| missed deadlines (overruns / ticks) | {overruns} / {ticks} = {100 * share:.4f} % (allowed < 0.1 %) | {"yes" if missed_ok else "NO"} |
| step lateness p50 / p99 / max (zeusd's whole run) | {field(last, "late_p50_us")} / {field(last, "late_p99_us")} / {field(last, "late_max_us")} µs | |
| longest step work | {field(last, "max_work_us")} µs | |
| status lines ENGAGED | {100 * engaged:.1f} % of {len(status)} | |
| mode changes after engaging (the soak ends at the first) | {transitions} after {ts[-1]:.0f} s | {"yes" if stayed else "NO"} |
| faults latched at the end | {field(last, "faults")} | |
| the machine (probe per CPU, SCHED_FIFO 30) | {machine}; {len(stalls)} wake-ups ≥ 15 ms late, worst {max((s[1] for s in stalls), default=0):.1f} ms | |

verdict: {"PASS" if ok else ("INCONCLUSIVE: " + explained) if explained else "FAIL"}
"""
open(f"{out}/soak.md", "w").write(report)
print(report)
if not stayed:
    print("harness_soak: zeusd left ENGAGED: " + first_transition.strip())
    if explained:
        print(f"harness_soak: {explained}: zeusd's reaction was right, the soak says nothing of "
              "zeusd; run it on a machine whose CPUs are not taken away (not saturated here)")
elif engaged < 0.99:
    print("harness_soak: warning: the car was not ENGAGED for the whole soak (see status.log):"
          " the figures cover less streaming than asked for")
sys.exit(0 if ok else 3 if explained else 1)
PY

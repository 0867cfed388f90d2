#!/usr/bin/env bash
# harness_bench_cpu.sh BUILD OUT [SECONDS] — what the bench's own processes cost: a headless
# bench (zeus-sim, zeusd and the default client, each in its process) is started, and after
# 10 s of start-up each process's and each thread's CPU time (user + system, /proc/PID/stat and
# /proc/PID/task/TID/stat, clock ticks) is taken twice, SECONDS (30) apart. CPU seconds, not
# wall time: the count is valid on a loaded machine too (a process that waits for a core is
# not charged for it), where a wall-clock figure is not. With zeusd's resident and locked
# memory (VmRSS, VmLck) at the end. Writes OUT/bench_cpu.md; the bench's own run directory is
# under BUILD/bench-session as usual.
set -euo pipefail
build="$(cd "$1" && pwd)"
out="$(mkdir -p "$2" && cd "$2" && pwd)"
secs="${3:-30}"
bench="$build/bin/zeus-bench"
[[ -x "$bench" ]] || { echo "harness_bench_cpu: $bench is not built"; exit 1; }
source "$(dirname "${BASH_SOURCE[0]}")/dds_domain_lock.sh"
lock_dds_domain harness_bench_cpu
hz="$(getconf CLK_TCK)"

"$bench" --headless --duration $((secs + 20)) --domain "$domain" >"$out/bench.out" 2>&1 &
bench_pid=$!
trap 'kill -INT "$bench_pid" 2>/dev/null || true; wait "$bench_pid" 2>/dev/null || true' EXIT

# The bench and every process below it.
descendants() {
  local queue=("$bench_pid") p c
  while ((${#queue[@]})); do
    p="${queue[0]}"
    queue=("${queue[@]:1}")
    echo "$p"
    for c in $(pgrep -P "$p" || true); do queue+=("$c"); done
  done
}

# "KIND NAME ID TICKS" for every process (KIND p) and thread (KIND t) below the bench.
snapshot() {
  local p t
  for p in $(descendants); do
    [[ -r /proc/$p/stat ]] || continue
    awk -v id="$p" -v kind=p -v name="$(cat /proc/$p/comm 2>/dev/null)" \
      '{ sub(/^.*\) /, ""); split($0, f, " "); print kind, name, id, f[12] + f[13] }' \
      "/proc/$p/stat" 2>/dev/null || true
    for t in /proc/$p/task/*; do
      awk -v id="$p/${t##*/}" -v kind=t -v name="$(cat "$t/comm" 2>/dev/null)" \
        '{ sub(/^.*\) /, ""); split($0, f, " "); print kind, name, id, f[12] + f[13] }' \
        "$t/stat" 2>/dev/null || true
    done
  done
}

sleep 10
kill -0 "$bench_pid" 2>/dev/null || { cat "$out/bench.out"; echo "harness_bench_cpu: the bench ended early"; exit 1; }
snapshot >"$out/cpu_start.txt"
sleep "$secs"
snapshot >"$out/cpu_end.txt"
zeusd_pid="$(awk '$1 == "p" && $2 == "zeusd" { print $3; exit }' "$out/cpu_end.txt")"
memory=""
if [[ -n "$zeusd_pid" ]]; then
  memory="$(grep -E '^(VmRSS|VmLck|RssAnon|RssFile|Threads):' "/proc/$zeusd_pid/status" | tr -s ' \t' ' ' | paste -sd, -)"
fi
wait "$bench_pid" || true
trap - EXIT

python3 - "$out/cpu_start.txt" "$out/cpu_end.txt" "$hz" "$secs" "$memory" "$out/bench_cpu.md" <<'PY'
import sys
start, end, hz, secs, memory, report = sys.argv[1], sys.argv[2], float(sys.argv[3]), float(sys.argv[4]), sys.argv[5], sys.argv[6]
def read(path):
    rows = {}
    for line in open(path):
        kind, name, ident, ticks = line.split()
        rows[(kind, ident)] = (name, int(float(ticks)))
    return rows
a, b = read(start), read(end)
lines = [f"## CPU seconds of the bench's processes over {secs:.0f} s (user + system)", "",
         "| process | thread | CPU s | share of a core |", "|---|---|---|---|"]
for (kind, ident), (name, ticks) in sorted(b.items(), key=lambda kv: kv[0][1]):
    if (kind, ident) not in a:
        continue
    cpu = (ticks - a[(kind, ident)][1]) / hz
    if kind == "p":
        lines.append(f"| **{name}** ({ident}) | all | **{cpu:.2f}** | {cpu / secs:.1%} |")
    elif cpu >= 0.05:
        lines.append(f"| | {name} ({ident.split('/')[1]}) | {cpu:.2f} | {cpu / secs:.1%} |")
if memory:
    lines += ["", f"zeusd at the end: {memory}"]
open(report, "w").write("\n".join(lines) + "\n")
print("\n".join(lines))
PY

# guest_lib.sh — sourced by the scenarios that run INSIDE the guest (zeusd_scenario.sh,
# zeusd_bus_scenario.sh): background processes with one log each, bounded waits, and a failure
# that shows the logs' tails, stops everything and leaves the logs for the host to judge.
# The scenario sets before sourcing:
#   tag   prefix of every message (the ctest name)
#   out   folder under $ZEUS_VM_OUT the logs are copied to
#   logs  names of the logs whose tails a failure shows
#   poll  seconds between checks in wait_count (optional, 0.2)
#   needs executables under $build/bin the scenario runs
set -u
build="$1"
here="$(cd "$(dirname "$0")" && pwd)"
src="$(cd "$here/../.." && pwd)"
dbc="$src/dbc/zeus_dbw.dbc"
work="$(mktemp -d "/tmp/$out-vm.XXXXXX")"  # tmpfs: the sim's UNIX socket cannot live on 9p
pids=""
poll="${poll:-0.2}"

say() { echo "[$tag $(date -u +%T)] $*"; }
now_ns() { date +%s%N; }
start() { # start NAME NICE CMD...: background process, output in $work/NAME.log
  name="$1" nice="$2"
  shift 2
  nice -n "$nice" "$@" >"$work/$name.log" 2>&1 &
  eval "pid_$name=$!"
  pids="$! $pids"
}
stop_all() {
  for p in $pids; do kill -KILL "$p" 2>/dev/null; done
  for p in $pids; do wait "$p" 2>/dev/null; done
  pids=""
  rm -rf "${ZEUS_VM_OUT:?}/$out" && mkdir -p "$ZEUS_VM_OUT/$out"
  for f in "$work"/*; do
    [ -f "$f" ] && cp "$f" "$ZEUS_VM_OUT/$out/" # not the sim's socket
  done
}
fail() {
  say "FAIL: $*"
  for f in $logs; do
    [ -f "$work/$f.log" ] && {
      echo "--- $f.log (tail)"
      tail -n 15 "$work/$f.log"
    }
  done
  stop_all
  exit 1
}
count() { grep -c -- "$2" "$1" 2>/dev/null; }
# wait_count FILE PATTERN N SECONDS: until FILE has N lines matching PATTERN.
wait_count() {
  deadline=$(($(date +%s) + $4))
  while [ "$(count "$1" "$2")" -lt "$3" ]; do
    [ "$(date +%s)" -ge "$deadline" ] && return 1
    sleep "$poll"
  done
}
# stop_zeusd: SIGINT, up to 10 s for its own shutdown, then the bus recorder, then the rest.
stop_zeusd() {
  kill -INT "$pid_zeusd"
  n=0
  while kill -0 "$pid_zeusd" 2>/dev/null && [ $n -lt 50 ]; do
    sleep 0.2
    n=$((n + 1))
  done
  kill -TERM "$pid_bus"
  sleep 0.3
  stop_all
}

[ -n "${ZEUS_VM_OUT:-}" ] || {
  echo "$tag: runs inside run_in_vm.sh (needs ZEUS_VM_OUT)"
  exit 1
}
for exe in $needs; do
  [ -x "$build/bin/$exe" ] || {
    echo "$tag: $build/bin/$exe not built"
    exit 1
  }
done
command -v candump >/dev/null && command -v cansend >/dev/null || {
  echo "$tag: can-utils missing"
  exit 1
}

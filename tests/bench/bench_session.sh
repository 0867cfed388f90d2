#!/usr/bin/env bash
# bench_session.sh BUILD_DIR — what `./zeus bench` runs: a whole bench on this machine.
# On a fresh vbus it starts the by-wire vehicle simulator, the sensor simulators that are
# built, zeusd (running a GNSS, LIDAR and camera driver against each simulator it started),
# an autonomy client (zeus-example-sine: arms, engages, steers a sine wave for 20 s, then
# disengages and exits; the car is then free for zeusctl), and a live status view
# (zeusctl watch, else zeusd's status log). Anything not built is
# named, never faked. Ctrl-C stops zeusd first (so an engaged car is brought to a stop while
# the simulated car still answers), then the simulators, and exits 0.
# Environment: ZEUS_BENCH_BUS (default bench-<pid>), ZEUS_DDS_DOMAIN (default 0),
#   ZEUS_BENCH_PROFILE (zeus_dbw), ZEUS_BENCH_SECONDS (stop by itself after N s; for CI),
#   ZEUS_BENCH_CLIENT (sine, the default, or none: no autonomy client, drive by hand only),
#   ZEUS_BENCH_PORT_BASE (sensor ports base..base+3 on 127.0.0.1 instead of the simulators'
#   defaults 5017, 2368, 8308, 8090; for two benches on one machine),
#   ZEUS_BENCH_RECORD (zeusd records the bus from start-up into this file; default: only on
#   SIGUSR1, into the logs directory).
# `--secure` (after BUILD_DIR; `./zeus bench --secure`) runs the bench with DDS Security
# (docs/security.md): keys made for the session in its run directory, zeusd with a zeusd
# identity, the autonomy client and your zeusctl with commander identities (ZEUS_IDENTITY),
# the live view with an observer identity. Without it the bench is unsecured on loopback.
# `bench_session.sh --check-args [ARGS...]` only validates ARGS (what would follow BUILD_DIR)
# and exits: ./zeus bench calls it before installing or building anything.
set -uo pipefail

usage="usage: bench_session.sh BUILD_DIR [--secure] (settings are ZEUS_BENCH_* environment variables, see the header)"
secure=0
# check_args ARGS...: whatever follows BUILD_DIR: --secure at most once, nothing else.
check_args() {
  while (($# > 0)); do
    if [[ "$1" == --secure && $secure == 0 ]]; then
      secure=1
      shift
      continue
    fi
    echo "bench_session.sh: unknown argument '$1'; $usage" >&2
    exit 2
  done
  case "${ZEUS_BENCH_CLIENT:-sine}" in
    sine | none) ;;
    *)
      echo "bench_session.sh: ZEUS_BENCH_CLIENT=${ZEUS_BENCH_CLIENT} is not known (sine or none)" >&2
      exit 2
      ;;
  esac
}
if [[ "${1:-}" == --check-args ]]; then
  shift
  check_args "$@"
  exit 0
fi
if (($# == 0)); then
  echo "bench_session.sh: $usage" >&2
  exit 2
fi
[[ "$1" != -* ]] || check_args "$@"
build="$1"
shift
check_args "$@"
[[ -d "$build" ]] || { echo "bench_session.sh: BUILD_DIR '$build' is not a directory" >&2; exit 2; }
build="$(cd "$build" && pwd)"
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
bin="$build/bin"
bus="${ZEUS_BENCH_BUS:-bench-$$}"
domain="${ZEUS_DDS_DOMAIN:-0}"
profile="${ZEUS_BENCH_PROFILE:-zeus_dbw}"
run_dir="$build/bench-session/$(date -u +%Y%m%dT%H%M%SZ)-$$"
mkdir -p "$run_dir"
export ZEUS_DDS_DOMAIN="$domain"

say() { printf '\033[1m[bench]\033[0m %s\n' "$*"; }
warn() { printf '\033[1;33m[bench]\033[0m %s\n' "$*"; }

declare -a names=() pids=()
# start NAME CMD...: own session (setsid) so Ctrl-C reaches only this script, which then
# stops the children in the right order.
start() {
  local name="$1"
  shift
  setsid "$@" >"$run_dir/$name.log" 2>&1 </dev/null &
  names+=("$name")
  pids+=("$!")
  say "started $name (pid $!): $*  [log: $run_dir/$name.log]"
}

stop_one() {
  local name="$1" pid="$2" grace="$3"
  kill -0 "$pid" 2>/dev/null || { say "$name already exited"; return; }
  kill -TERM "$pid" 2>/dev/null
  local waited=0
  while kill -0 "$pid" 2>/dev/null && ((waited < grace * 10)); do
    sleep 0.1
    waited=$((waited + 1))
  done
  if kill -0 "$pid" 2>/dev/null; then
    warn "$name did not stop within ${grace}s; killing it"
    kill -KILL "$pid" 2>/dev/null
  fi
  wait "$pid" 2>/dev/null
  say "stopped $name (exit $?)"
}

stopping=0
cleanup() {
  ((stopping)) && return
  stopping=1
  echo
  say "stopping the bench"
  [[ -n "${view_pid:-}" ]] && kill -TERM "$view_pid" 2>/dev/null && wait "$view_pid" 2>/dev/null
  # zeusd first: while engaged it safe-stops against the still-running vehicle simulator.
  local i
  for i in "${!names[@]}"; do
    [[ "${names[$i]}" == zeusd ]] && stop_one zeusd "${pids[$i]}" 20
  done
  for i in "${!names[@]}"; do
    [[ "${names[$i]}" != zeusd ]] && stop_one "${names[$i]}" "${pids[$i]}" 5
  done
  say "logs kept in $run_dir"
  exit 0
}
trap cleanup INT TERM

say "bus vbus:$bus, DDS domain $domain, profile $profile, logs in $run_dir"

if [[ -x "$bin/zeus-vehicle-sim" ]]; then
  start vehicle-sim "$bin/zeus-vehicle-sim" --bus "vbus:$bus" --profile "$profile"
else
  warn "zeus-vehicle-sim is not built: no simulated car on the bus (zeusd will report feedback missing)"
fi

base="${ZEUS_BENCH_PORT_BASE:-}"
gnss_port="${base:-5017}" lidar_port="${base:+$((base + 1))}" position_port="${base:+$((base + 2))}"
camera_port="${base:+$((base + 3))}"
lidar_port="${lidar_port:-2368}" position_port="${position_port:-8308}" camera_port="${camera_port:-8090}"
# zeusd runs one driver per simulator started; reactions: losing the LIDAR while engaged stops
# the car, a lost GNSS caps the speed, a lost camera is reported.
drivers=""
if [[ -x "$bin/zeus-gnss-sim" ]]; then
  start gnss-sim "$bin/zeus-gnss-sim" --output "tcp-listen:127.0.0.1:$gnss_port"
  drivers+="  - {name: gnss, kind: gnss, uri: \"tcp:127.0.0.1:$gnss_port\", expected_rate_hz: 10, reaction: slow}
"
else
  warn "zeus-gnss-sim is not built: no simulated GNSS, no GNSS driver"
fi
if [[ -x "$bin/zeus-lidar-sim" ]]; then
  start lidar-sim "$bin/zeus-lidar-sim" --model vlp16 --data "127.0.0.1:$lidar_port" \
    --position "127.0.0.1:$position_port"
  drivers+="  - {name: lidar, kind: lidar, uri: \"udp:127.0.0.1:$lidar_port?position=$position_port\", expected_rate_hz: 10, model: vlp16, reaction: safe_stop}
"
else
  warn "zeus-lidar-sim is not built: no simulated LIDAR, no LIDAR driver"
fi
if [[ -x "$bin/zeus-camera-sim" ]]; then
  start camera-sim "$bin/zeus-camera-sim" --port "$camera_port"
  drivers+="  - {name: front, kind: camera, uri: \"mjpeg:http://127.0.0.1:$camera_port/stream.mjpg\", expected_rate_hz: 20, jpeg: true, reaction: warn}
"
else
  warn "zeus-camera-sim is not built: no simulated camera, no camera driver"
fi

link_security="  unsecured_anyone_may_command: true"
view_identity=()
if ((secure)); then
  keys="$run_dir/keys"
  if ! "$bin/zeusctl" keys init "$keys" >/dev/null ||
    ! "$bin/zeusctl" keys issue car --ca "$keys" --role zeusd >/dev/null ||
    ! "$bin/zeusctl" keys issue autonomy --ca "$keys" --role commander >/dev/null ||
    ! "$bin/zeusctl" keys issue operator --ca "$keys" --role commander >/dev/null ||
    ! "$bin/zeusctl" keys issue view --ca "$keys" --role observer >/dev/null; then
    warn "zeusctl keys failed: cannot run --secure"
    exit 1
  fi
  link_security="  identity: $keys/identities/car"
  view_identity=(--identity "$keys/identities/view")
  say "secured: DDS Security identities in $keys/identities (car, autonomy, operator, view)"
fi
# What a user types to drive by hand.
shell_hint="ZEUS_DDS_DOMAIN=$domain $bin/zeusctl${keys:+ --identity $keys/identities/operator} shell"

if [[ -x "$bin/zeusd" ]]; then
  config="$run_dir/zeusd.yaml"
  cat >"$config" <<EOF
# Generated by bench_session.sh; defaults documented in daemon/config/zeusd.yaml.
vehicle:
  profile: $root/daemon/profiles/$profile.yaml
can:
  bus: vbus:$bus
link:
  domain_id: $domain
  stop_socket: $run_dir/zeusd.sock
$link_security
recording:
  directory: $run_dir
${ZEUS_BENCH_RECORD:+  path: $ZEUS_BENCH_RECORD}
drivers:
${drivers:-  []}
EOF
  start zeusd "$bin/zeusd" --config "$config"
else
  warn "zeusd is not built: nothing owns the bus"
fi

if [[ -n "${ZEUS_BENCH_SECONDS:-}" ]]; then
  (sleep "$ZEUS_BENCH_SECONDS" && kill -TERM $$) &  # TERM: a backgrounded script ignores INT
fi

sleep 1
for i in "${!names[@]}"; do
  kill -0 "${pids[$i]}" 2>/dev/null || warn "${names[$i]} exited at start-up; see $run_dir/${names[$i]}.log"
done

client="${ZEUS_BENCH_CLIENT:-sine}"
if [[ "$client" == sine && -x "$bin/zeus-example-sine" && -x "$bin/zeusd" ]]; then
  start autonomy env ${keys:+ZEUS_IDENTITY=$keys/identities/autonomy} "$bin/zeus-example-sine"
  say "autonomy client: zeus-example-sine arms, engages, steers a 0.2 Hz sine for 20 s, disengages"
elif [[ "$client" == sine ]]; then
  warn "zeus-example-sine or zeusd is not built: no autonomy client"
fi

if [[ -x "$bin/zeusctl" && -t 1 ]]; then
  say "live view: zeusctl watch (Ctrl-C ends the bench; drive from another terminal with"
  say "  $shell_hint   then: arm, engage, steer 5, gear D, accel 0.5, estop;"
  say "  stop without DDS: $bin/zeusctl estop --local --socket $run_dir/zeusd.sock)"
  "$bin/zeusctl" "${view_identity[@]}" --socket "$run_dir/zeusd.sock" watch &
  view_pid=$!
else
  if [[ -x "$bin/zeusctl" ]]; then
    say "no terminal: showing zeusd's status log instead of zeusctl watch"
  else
    warn "zeusctl is not built: showing zeusd's status log (Ctrl-C ends the bench)"
  fi
  tail -n +1 -F "$run_dir/zeusd.log" 2>/dev/null &
  view_pid=$!
fi

# Wait for Ctrl-C (or ZEUS_BENCH_SECONDS); report a child that dies meanwhile.
while true; do
  sleep 1 &
  wait $! 2>/dev/null
  for i in "${!names[@]}"; do
    if [[ -n "${pids[$i]}" ]] && ! kill -0 "${pids[$i]}" 2>/dev/null; then
      if [[ "${names[$i]}" == autonomy ]]; then
        wait "${pids[$i]}"
        say "autonomy client finished (exit $?; its output: $run_dir/autonomy.log); drive by hand:"
        say "  $shell_hint   (arm, engage, steer 5, gear D, accel 0.5, estop)"
        say "  stop without DDS: $bin/zeusctl estop --local --socket $run_dir/zeusd.sock"
      else
        warn "${names[$i]} exited unexpectedly; see $run_dir/${names[$i]}.log"
      fi
      pids[$i]=""
    fi
  done
done

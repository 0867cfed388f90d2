#!/bin/sh
# can_suite.sh BUILD_DIR — runs INSIDE the guest (see run_in_vm.sh): the socketcan gtest batch,
# then zeus-can against can-utils on vcan0 (each side's frames and logs read by the other).
set -u
build="$1"
zc="$build/bin/zeus-can"
tmp="$(mktemp -d)"
failures=0
probe='7E0#00'

# listen OUTPUT CMD...: starts a listener in the background and returns once it has heard a
# probe frame in OUTPUT (a loaded guest may take seconds to start a program).
listen() {
  out="$1"; shift
  "$@" >"$tmp/listener.stdout" 2>&1 &
  listener=$!
  [ "$out" = - ] && out="$tmp/listener.stdout"
  n=0
  until grep -q "$probe" "$out" 2>/dev/null; do
    cansend vcan0 "$probe"; sleep 0.2; n=$((n + 1))
    [ $n -gt 150 ] && { echo "listener '$*' never started"; break; }
  done
}
# finish OUTPUT N RESULT: waits until OUTPUT holds N frames besides probes, stops the listener.
finish() {
  n=0
  while [ "$(grep -vc "$probe" "$1" 2>/dev/null)" -lt "$2" ] && [ $n -lt 100 ]; do sleep 0.1; n=$((n + 1)); done
  kill -TERM "$listener" 2>/dev/null; wait "$listener" 2>/dev/null
  grep -v "$probe" "$1" >"$3"
}
check() { # check NAME EXPECTED ACTUAL: compares frames, ignoring timestamps
  cut -d' ' -f2- "$2" >"$tmp/want"
  cut -d' ' -f2- "$3" >"$tmp/got"
  if [ -s "$tmp/want" ] && cmp -s "$tmp/want" "$tmp/got"; then
    echo "[  OK  ] $1"
  else
    echo "[ FAIL ] $1"; echo "--- expected"; cat "$tmp/want"; echo "--- got"; cat "$tmp/got"
    failures=$((failures + 1))
  fi
}
frames="123#DEADBEEF 1F334455#0011223344556677 7FF##1AABBCCDDEEFF0011 321#R"
printf '(0.0) vcan0 %s\n' $frames | sed 's/##1/##5/' >"$tmp/expected"  # candump adds FDF (4)
sed 's/##5/##1/' "$tmp/expected" >"$tmp/expected_ours"

"$build/tests/zeus_socketcan_vm_tests" --gtest_color=no || failures=$((failures + 1))

listen - candump -L vcan0
"$zc" send socketcan:vcan0 $frames
finish "$tmp/listener.stdout" 4 "$tmp/candump.log"
check "zeus-can send seen by candump" "$tmp/expected" "$tmp/candump.log"

listen - "$zc" dump socketcan:vcan0
for f in $frames; do cansend vcan0 "$f"; done
finish "$tmp/listener.stdout" 4 "$tmp/dump.log"
check "cansend seen by zeus-can dump" "$tmp/expected_ours" "$tmp/dump.log"

listen "$tmp/ours_raw.log" "$zc" record socketcan:vcan0 "$tmp/ours_raw.log"
for f in $frames; do cansend vcan0 "$f"; done
finish "$tmp/ours_raw.log" 4 "$tmp/ours.log"
listen - candump -L vcan0
canplayer -I "$tmp/ours.log"
finish "$tmp/listener.stdout" 4 "$tmp/by_canplayer.log"
check "zeus-can record log replayed by canplayer" "$tmp/expected" "$tmp/by_canplayer.log"

listen - candump -L vcan0
for f in $frames; do cansend vcan0 "$f"; done
finish "$tmp/listener.stdout" 4 "$tmp/theirs.log"
listen - candump -L vcan0
"$zc" replay socketcan:vcan0 "$tmp/theirs.log" --speed 0
finish "$tmp/listener.stdout" 4 "$tmp/by_us.log"
check "candump log replayed by zeus-can" "$tmp/expected" "$tmp/by_us.log"

rm -rf "$tmp"
echo "can_suite: $failures failure(s)"
[ "$failures" -eq 0 ]

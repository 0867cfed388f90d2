#!/usr/bin/env bash
# harness_security.sh BUILD OUT [SECONDS] — what DDS Security costs, in one run:
#   bench_command_latency: client send -> the command's CAN frame through a real zeusd, a
#     steady 100 Hz client, unsecured and secured (identities made for the run), back to back;
#   ddsperf ping/pong (16 B, 100 Hz) and pub -> sub -l (one way) on the same loopback XML,
#     unsecured and with the same plugins and governance zeusd uses (governance-sign: every
#     non-sensor topic encrypted, discovery and liveliness encrypted), when ddsperf is installed
#     (cyclonedds-tools). ddsperf's topics are not zeus's, so its two identities get
#     permissions granting every topic in every partition (ddsperf uses partitions), signed
#     like zeus's (openssl smime -sign -text).
#   then the goal, in ZEUS_SECURITY_ROUNDS (default 3) interleaved rounds so a load change hits
#     both sides alike: secured send -> CAN frame (BM_CommandToCanFrameSteadySecured) against
#     ddsperf's secured one way (pub -> sub -l, 16 B at 100 Hz, the same governance, each side
#     its own identity), reduced the same way (ddsperf_lib.sh); pass: p99 <= 1.5x ddsperf's.
# SECONDS (default 10) is each ddsperf run; ZEUS_BENCH_COUNT_SCALE (0..1] shortens the zeusd
# runs. Writes OUT/security.md with the raw lines and the verdict (exit status 1 on a fail);
# the figures are for a quiet machine.
set -euo pipefail
build="$1"
out="$(mkdir -p "$2" && cd "$2" && pwd)"
secs="${3:-10}"
e2e="$build/bench/bench_command_latency"
zeusctl="$build/bin/zeusctl"
bench_dds="$build/bench/bench_dds_link"
report="$out/security.md"
for tool in "$e2e" "$zeusctl" "$bench_dds"; do
  if [[ ! -x "$tool" ]]; then
    echo "harness_security: needs $tool (build with ZEUS_BENCHMARKS=ON); skipped"
    exit 0
  fi
done
plugins="$(grep -o 'ZEUS_DDS_SECURITY_PLUGIN_DIR:PATH=.*' "$build/CMakeCache.txt" | cut -d= -f2)"
echo "# DDS Security cost ($(date -u +%FT%TZ), load $(cut -d' ' -f1 /proc/loadavg))" >"$report"

echo "## send -> CAN frame through zeusd (bench_command_latency)" >>"$report"
"$e2e" --benchmark_filter='BM_CommandToCanFrameSteady' --benchmark_format=console \
  2>&1 | grep -E 'BM_CommandToCanFrame|error|not built' | tee -a "$report"

if ! command -v ddsperf >/dev/null; then
  echo "ddsperf not installed (cyclonedds-tools): no ddsperf rows" | tee -a "$report"
  exit 0
fi

keys="$out/keys"
rm -rf "$keys"
"$zeusctl" keys init "$keys" >/dev/null
for who in ping pong; do
  "$zeusctl" keys issue "ddsperf_$who" --ca "$keys" --role commander >/dev/null
  dir="$keys/identities/ddsperf_$who"
  cat >"$dir/permissions.xml" <<EOF
<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_permissions.xsd">
  <permissions>
    <grant name="ddsperf_$who">
      <subject_name>CN=ddsperf_$who,O=zeus</subject_name>
      <validity><not_before>2020-01-01T00:00:00</not_before><not_after>2099-01-01T00:00:00</not_after></validity>
      <allow_rule>
        <domains><id_range><min>0</min><max>230</max></id_range></domains>
        <publish><topics><topic>*</topic></topics></publish>
        <subscribe><topics><topic>*</topic></topics></subscribe>
        <publish><topics><topic>*</topic></topics><partitions><partition>*</partition></partitions></publish>
        <subscribe><topics><topic>*</topic></topics><partitions><partition>*</partition></partitions></subscribe>
      </allow_rule>
      <default>DENY</default>
    </grant>
  </permissions>
</dds>
EOF
  openssl smime -sign -text -in "$dir/permissions.xml" -signer "$keys/permissions_ca.pem" \
    -inkey "$keys/permissions_ca_key.pem" -out "$dir/permissions.p7s"
done

# The loopback XML zeus applies, plus a <Security> section for one identity.
"$bench_dds" --print-config >"$out/plain.xml"
secured_xml() {
  local dir="$keys/identities/ddsperf_$1"
  sed "s#</Domain>#<Security><Authentication><Library path=\"$plugins/libdds_security_auth.so\" initFunction=\"init_authentication\" finalizeFunction=\"finalize_authentication\"/><IdentityCA>file:$dir/identity_ca.pem</IdentityCA><IdentityCertificate>file:$dir/identity.pem</IdentityCertificate><PrivateKey>file:$dir/identity_key.pem</PrivateKey></Authentication><AccessControl><Library path=\"$plugins/libdds_security_ac.so\" initFunction=\"init_access_control\" finalizeFunction=\"finalize_access_control\"/><PermissionsCA>file:$dir/permissions_ca.pem</PermissionsCA><Governance>file:$dir/governance.p7s</Governance><Permissions>file:$dir/permissions.p7s</Permissions></AccessControl><Cryptographic><Library path=\"$plugins/libdds_security_crypto.so\" initFunction=\"init_crypto\" finalizeFunction=\"finalize_crypto\"/></Cryptographic></Security></Domain>#" \
    "$out/plain.xml" >"$out/secured-$1.xml"
}
secured_xml ping
secured_xml pong
domain=$((100 + $$ % 100))

# run MODE: ddsperf ping/pong, MODE plain|secured; the ping side's lines go to the report.
run() {
  local mode="$1" ping_xml="$out/plain.xml" pong_xml="$out/plain.xml"
  if [[ "$mode" == secured ]]; then
    ping_xml="$out/secured-ping.xml"
    pong_xml="$out/secured-pong.xml"
  fi
  CYCLONEDDS_URI="file://$pong_xml" ddsperf -D $((secs + 3)) -i "$domain" pong \
    >"$out/pong-$mode.log" 2>&1 &
  local pong=$!
  sleep 1
  CYCLONEDDS_URI="file://$ping_xml" timeout $((secs + 15)) ddsperf -D "$secs" -i "$domain" \
    ping 100Hz size 16 >"$out/ping-$mode.log" 2>&1 || true
  kill "$pong" 2>/dev/null || true
  wait "$pong" 2>/dev/null || true
  echo "## ddsperf ping/pong 16 B @100 Hz, $mode (half the round trip)" >>"$report"
  grep -E "size 16 " "$out/ping-$mode.log" | tail -3 | tee -a "$report" || true
  if ! grep -q "size 16 " "$out/ping-$mode.log"; then
    echo "no ping lines ($mode): see $out/ping-$mode.log" | tee -a "$report"
  fi
}
run plain
run secured

# The goal: zeus's secured send -> CAN frame p99 within 1.5x ddsperf's secured one way.
source "$(dirname "${BASH_SOURCE[0]}")/ddsperf_lib.sh"
export ZEUS_BENCH_SAMPLES_DIR="$out"
rounds="${ZEUS_SECURITY_ROUNDS:-3}"
scale="${ZEUS_BENCH_COUNT_SCALE:-0.34}"
subs=() sent=0
: >"$out/command_e2e_secured_rounds.txt"
for ((r = 1; r <= rounds; r++)); do
  ddsperf_oneway "$out/ddsperf_oneway_secured_$r.log" "$secs" "$out/secured-ping.xml" \
    "$out/secured-pong.xml"
  subs+=("$out/ddsperf_oneway_secured_$r.log")
  rm -f "$out/command_e2e_steady_secured.txt"
  sent=$((sent + $(zeus_run "$e2e" CommandToCanFrameSteadySecured "$scale")))
  [[ -f "$out/command_e2e_steady_secured.txt" ]] && awk -v r="$r" '{ $1 = $1 + 1000 * r; print }' \
    "$out/command_e2e_steady_secured.txt" >>"$out/command_e2e_secured_rounds.txt"
done
ddsperf_secured="$(ddsperf_stats 16 100 "$secs" "${subs[@]}")"
zeus_secured="$(windows "$out/command_e2e_secured_rounds.txt" 1 "$sent")"
echo "## goal: secured send -> CAN frame p99 <= 1.5x ddsperf's secured one way ($rounds rounds)" \
  >>"$report"
verdict=0
python3 - $ddsperf_secured $zeus_secured <<'PY' | tee -a "$report" || verdict=1
import math, sys
d50, d99, drx, dexp, dm99, z50, z99, zrx, zsent, zm99 = sys.argv[1:]
d99, z99 = float(d99), float(z99)
print(f"ddsperf secured one way: p50 {float(d50):.0f} us, p99 {d99:.0f} us ({drx}/{dexp} received)")
print(f"zeus secured send -> CAN frame: p50 {float(z50):.0f} us, p99 {z99:.0f} us ({zrx}/{zsent} frames)")
if math.isnan(d99) or math.isnan(z99) or d99 <= 0:
    print("verdict: no figures (see the logs beside this report)")
    sys.exit(1)
ratio = z99 / d99
print(f"p99 ratio {ratio:.2f} (goal <= 1.50): {'pass' if ratio <= 1.5 else 'FAIL'}")
sys.exit(0 if ratio <= 1.5 else 1)
PY
echo "harness_security: wrote $report"
exit "$verdict"

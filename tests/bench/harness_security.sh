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
#   clouds (2.1 MB @10 Hz) and images (6.9 MB @30 Hz), best-effort round trips, unsecured and
#     under each sensor protection the governance offers (none / sign / encrypt: `zeusctl keys
#     issue --sensors`): bench_dds_link's BM_{Cloud,Image}RoundTrip[Secured/<protection>] (zeus
#     types and sensor QoS on the sensor topics, identities made for the run) against ddsperf
#     ping/pong -u of the same size and rate, its ping and pong topics given that protection in
#     a copy of the same governance, with the heap settings zeus applies; interleaved rounds as
#     above, reduced the same way, ddsperf's printed half round trip doubled. Measured, no verdict.
# SECONDS (default 10) is each ddsperf run (ZEUS_SECURITY_SENSOR_SECONDS, default 4, each
# large-sample one); ZEUS_BENCH_COUNT_SCALE (0..1] shortens the zeus runs. Writes OUT/security.md with the raw lines and the verdict (exit status 1 on a fail);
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
# secured_xml WHO [GOVERNANCE OUT]: WHO's identity (its own governance unless another is named).
secured_xml() {
  local dir="$keys/identities/ddsperf_$1"
  local governance="${2:-$dir/governance.p7s}" xml="${3:-$out/secured-$1.xml}"
  sed "s#</Domain>#<Security><Authentication><Library path=\"$plugins/libdds_security_auth.so\" initFunction=\"init_authentication\" finalizeFunction=\"finalize_authentication\"/><IdentityCA>file:$dir/identity_ca.pem</IdentityCA><IdentityCertificate>file:$dir/identity.pem</IdentityCertificate><PrivateKey>file:$dir/identity_key.pem</PrivateKey></Authentication><AccessControl><Library path=\"$plugins/libdds_security_ac.so\" initFunction=\"init_access_control\" finalizeFunction=\"finalize_access_control\"/><PermissionsCA>file:$dir/permissions_ca.pem</PermissionsCA><Governance>file:$governance</Governance><Permissions>file:$dir/permissions.p7s</Permissions></AccessControl><Cryptographic><Library path=\"$plugins/libdds_security_crypto.so\" initFunction=\"init_crypto\" finalizeFunction=\"finalize_crypto\"/></Cryptographic></Security></Domain>#" \
    "$out/plain.xml" >"$xml"
}
secured_xml ping
secured_xml pong
source "$(dirname "${BASH_SOURCE[0]}")/dds_domain_lock.sh"
lock_dds_domain harness_security 4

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
# Clouds and images under each sensor protection. ddsperf's topics are not zeus's sensor
# topics, so its governance is a copy of the one zeus uses for PROTECTION with ddsperf's ping,
# pong and data topics under the sensor rule (everything else stays encrypted, as in zeus's).
sensor_governance() {
  python3 - "$keys/governance-$1.xml" "$keys/ddsperf-governance-$1.xml" <<'PY'
import re, sys
src, dst = sys.argv[1:]
text = open(src).read()
rules = re.findall(r"[ ]*<topic_rule>.*?</topic_rule>\n", text, re.S)
sensor = [r for r in rules if "<topic_expression>rt/zeus/lidar/*</topic_expression>" in r]
catch_all = [r for r in rules if "<topic_expression>*</topic_expression>" in r]
if len(sensor) != 1 or len(catch_all) != 1:
    sys.exit(f"{src}: expected one rt/zeus/lidar/* rule and one * rule")
extra = "".join(sensor[0].replace("rt/zeus/lidar/*", t)
                for t in ("DDSPerf*Ping*", "DDSPerf*Pong*", "DDSPerf*Data*"))
open(dst, "w").write(text.replace(catch_all[0], extra + catch_all[0]))
PY
  openssl smime -sign -text -in "$keys/ddsperf-governance-$1.xml" \
    -signer "$keys/permissions_ca.pem" -inkey "$keys/permissions_ca_key.pem" \
    -out "$keys/ddsperf-governance-$1.p7s"
  for who in ping pong; do
    secured_xml "$who" "$keys/ddsperf-governance-$1.p7s" "$out/sensors-$1-$who.xml"
  done
}
# What zeus_interface sets with mallopt, so both sides page-fault their buffers alike.
heap_tunables="glibc.malloc.mmap_threshold=33554432:glibc.malloc.trim_threshold=268435456"
# ddsperf_pingpong LOG RATE SIZE SECONDS PING_XML PONG_XML: one best-effort ping/pong run.
ddsperf_pingpong() {
  local log="$1" rate="$2" size="$3" secs="$4"
  GLIBC_TUNABLES="$heap_tunables" CYCLONEDDS_URI="file://$6" ddsperf -u -D $((secs + 3)) \
    -i "$domain" pong >"$log.pong" 2>&1 &
  local pong=$!
  sleep 1
  GLIBC_TUNABLES="$heap_tunables" CYCLONEDDS_URI="file://$5" timeout $((secs + 15)) ddsperf -u \
    -D "$secs" -i "$domain" ping "${rate}Hz" size "$size" >"$log" 2>&1 || true
  kill "$pong" 2>/dev/null || true
  wait "$pong" 2>/dev/null || true
}
sensor_secs="${ZEUS_SECURITY_SENSOR_SECONDS:-4}"
{
  echo "## clouds and images by sensor protection ($rounds rounds, load $(cut -d' ' -f1 /proc/loadavg))"
  echo
  echo "| payload | sensor protection | ddsperf p50 / p99 µs (×2) | zeus p50 / p99 µs |" \
    "ratio p50 / p99 | zeus p50 vs its unsecured | ddsperf recv/exp | zeus recv/sent |"
  echo "|---|---|---|---|---|---|---|---|"
} >>"$report"
# sensor_row PAYLOAD PROTECTION "d50 d99 drx dexp dm99" "z50 z99 zrx zsent zm99" PLAIN_Z50
sensor_row() {
  python3 - "$1" "$2" $3 $4 "$5" <<'PY' | tee -a "$report"
import sys
payload, prot, d50, d99, drx, dexp, dm99, z50, z99, zrx, zsent, zm99, plain = sys.argv[1:]
d50, d99 = 2 * float(d50), 2 * float(d99)  # ddsperf prints half the round trip
z50, z99, plain = float(z50), float(z99), float(plain)
f = lambda x: "%.0f" % x
r = lambda a, b: ("%.2f" % (a / b)) if b > 0 and a == a else "-"
print(f"| {payload} | {prot} | {f(d50)} / {f(d99)} | {f(z50)} / {f(z99)} | {r(z50, d50)} / "
      f"{r(z99, d99)} | {r(z50, plain) if prot != 'unsecured' else '1.00'} | {drx}/{dexp} | "
      f"{zrx}/{zsent} |")
PY
}
# sensors NAME PAYLOAD FILTER RATE SIZE: the unsecured round trip and one per protection.
sensors() {
  local name="$1" payload="$2" filter="$3" rate="$4" size="$5" plain_z50="nan"
  local prot r sent total ping_xml pong_xml tag filt logs z
  for prot in unsecured none sign encrypt; do
    if [[ "$prot" == unsecured ]]; then
      ping_xml="$out/plain.xml" pong_xml="$out/plain.xml" filt="BM_${filter}/" tag="$name"
    else
      ping_xml="$out/sensors-$prot-ping.xml" pong_xml="$out/sensors-$prot-pong.xml"
      filt="${filter}Secured/$prot" tag="${name}_secured_$prot"
    fi
    logs=() total=0
    : >"$out/${tag}_rounds.txt"
    for ((r = 1; r <= rounds; r++)); do
      ddsperf_pingpong "$out/ddsperf_${tag}_$r.log" "$rate" "$size" "$sensor_secs" \
        "$ping_xml" "$pong_xml"
      logs+=("$out/ddsperf_${tag}_$r.log")
      rm -f "$out/$tag.txt"
      sent="$(zeus_run "$bench_dds" "$filt" "$scale")"
      total=$((total + sent))
      [[ -f "$out/$tag.txt" ]] && awk -v r="$r" '{ $1 = $1 + 1000 * r; print }' "$out/$tag.txt" \
        >>"$out/${tag}_rounds.txt"
    done
    z="$(windows "$out/${tag}_rounds.txt" 1 "$total")"
    [[ "$prot" == unsecured ]] && plain_z50="${z%% *}"
    sensor_row "$payload" "$prot" "$(ddsperf_stats "$size" "$rate" "$sensor_secs" "${logs[@]}")" \
      "$z" "$plain_z50"
    ((total > 0)) || echo "zeus $filt: no samples (see $out/bench_dds_link_${filt//[^A-Za-z0-9_]/_}.log)" |
      tee -a "$report"
  done
}
for prot in none sign encrypt; do sensor_governance "$prot"; done
sensors cloud "HDL-64 cloud 2.1 MB @10 Hz" CloudRoundTrip 10 2128000
sensors image "1920×1200 rgb8 6.9 MB @30 Hz" ImageRoundTrip 30 6912000

echo "harness_security: wrote $report"
exit "$verdict"

#!/usr/bin/env bash
# harness_sim_rtf.sh BUILD OUT — zeus-sim's real-time factor with the whole stack beside it, and
# the ray caster against the brute-force one, in one run:
#   1. a lockstep bench (`zeus-bench --lockstep`): the default scenario with the HDL-64E S2 rig
#      (sztaki calibration, 600 rpm = 10 Hz; one 1280x720 camera at 15 Hz), zeusd with its GNSS,
#      LIDAR and camera drivers and the route follower driving; the bench steps zeus-sim at the
#      wall clock's pace and zeus-sim times each step's work (car and GNSS, then LIDAR and camera
#      side by side on two threads): real-time factor = simulated s / s of that work; LIDAR rays
#      per s of casting;
#   2. bench_sim_world's HDL-64E sweep through the town with GridCaster and BruteForceCaster.
# Needs the shared corpus (the sztaki calibration) beside the clone. ZEUS_RTF_SECONDS sets the
# bench's length (60). Writes OUT/sim_rtf.md and OUT/sim_rtf_summary.json.
set -euo pipefail
build="$1"
out="$(mkdir -p "$2" && cd "$2" && pwd)"
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
root="$(cd "$here/../.." && pwd)"
seconds="${ZEUS_RTF_SECONDS:-60}"
rig="$root/hal/sim/world/data/rigs/hdl64e_s2.yaml"
bench="$build/bin/zeus-bench"
sweeps="$build/bench/bench_sim_world"
calibration="$root/../shared/data/velodyne/calibration/64e_s2.1-sztaki.xml"
for need in "$bench" "$sweeps" "$build/bin/zeus-sim" "$build/bin/zeusd"; do
  if [[ ! -x "$need" ]]; then
    echo "harness_sim_rtf: needs $need; skipped"
    exit 0
  fi
done
if [[ ! -f "$calibration" ]]; then
  echo "harness_sim_rtf: needs the shared corpus ($calibration); skipped"
  exit 0
fi

log="$out/sim_rtf_bench.log"
# A machine too slow for the rig shows as a factor below 1 and, with it, a bench that stops
# (late LIDAR sweeps are a safe stop): the figures are reported either way.
bench_status=0
"$bench" --headless --lockstep --rig "$rig" --duration "$seconds" >"$log" 2>&1 || bench_status=$?
run_dir="$(sed -n 's/.*logs in \([^ ]*\)$/\1/p' "$log" | head -1)"
if [[ -z "$run_dir" || ! -f "$run_dir/summary.json" ]]; then
  echo "harness_sim_rtf: the bench wrote no summary (exit $bench_status); its output:"
  tail -40 "$log"
  exit 1
fi
cp "$run_dir/summary.json" "$out/sim_rtf_summary.json"
"$sweeps" --benchmark_filter='Hdl64Sweep' --benchmark_min_time=1 \
  --benchmark_out="$out/sim_rtf_sweeps.json" --benchmark_out_format=json >/dev/null

python3 - "$out/sim_rtf_summary.json" "$out/sim_rtf_sweeps.json" "$seconds" >"$out/sim_rtf.md" <<'PY'
import json, sys
summary = json.load(open(sys.argv[1]))
sweeps = {b["name"]: b for b in json.load(open(sys.argv[2]))["benchmarks"]}
l = summary["lockstep"]
print(f"# zeus-sim real-time factor (HDL-64E S2 at 10 Hz, 1280x720 camera at 15 Hz, zeusd and "
      f"the route follower running; {sys.argv[3]} s bench)\n")
print("| figure | value |\n|---|---|")
print(f"| real-time factor (simulated s per s of zeus-sim's work) | {l['real_time_factor']:.2f} |")
print(f"| simulated / work s | {l['sim_s']:.1f} / {l['work_s']:.1f} |")
print(f"| LIDAR / camera / car / GNSS work s | {l['lidar_s']:.1f} / {l['camera_s']:.1f} / "
      f"{l['vehicle_s']:.1f} / {l['gnss_s']:.1f} |")
print(f"| slowest step, most behind the wall clock | {1e3 * l['slowest_step_s']:.0f} ms, "
      f"{l['behind_s']:.2f} s |")
print(f"| rays/s in the stack (grid caster) | {l['lidar_rays_per_s'] / 1e6:.2f} M |")
for name, b in sweeps.items():
    print(f"| rays/s alone, {name} | {b['rays_per_s'] / 1e6:.2f} M |")
grid = [b for n, b in sweeps.items() if "Grid" in n]
brute = [b for n, b in sweeps.items() if "Brute" in n]
if grid and brute:
    print(f"| grid / brute force | {grid[0]['rays_per_s'] / brute[0]['rays_per_s']:.1f}x |")
print(f"\nzeusd ENGAGED {summary['engaged_s']:.0f} of {summary['observed_s']:.0f} s, "
      f"faults: {', '.join(summary['faults']) or 'none'}; the bench ended: {summary['stop_cause']}; "
      f"client: {summary['client']}")
PY
cat "$out/sim_rtf.md"

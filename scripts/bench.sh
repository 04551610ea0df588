#!/usr/bin/env bash
# Runs every Google Benchmark program of a Release build and records the
# results as JSON in docs/benchmarks/ (one file per program), then checks
# the figures against the issues' targets (exit 1 when one is missed).
#   bash scripts/bench.sh [BUILD_DIR]
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build=${1:-$root/build}
grep -q "CMAKE_BUILD_TYPE:STRING=Release" "$build/CMakeCache.txt" ||
  { echo "bench.sh: $build is not a Release build" >&2; exit 1; }
mkdir -p "$root/docs/benchmarks"
# One core each (taskset), but for replay's speed-up on two cores, which
# runs apart on all of them.
for b in "$build"/bench/*_bench; do
  name=$(basename "$b")
  [ "$name" = live_bench ] && continue
  echo "==> $name"
  taskset -c 0 "$b" --benchmark_filter=-BM_ReplayBodyWalk \
    --benchmark_out="$root/docs/benchmarks/$name.json" --benchmark_out_format=json
done
echo "==> tracking_bench, replay on 1 and 2 threads (all cores)"
"$build/bench/tracking_bench" --benchmark_filter=BM_ReplayBodyWalk \
  --benchmark_out="$root/docs/benchmarks/tracking_threads_bench.json" --benchmark_out_format=json
echo "==> live_bench, the four services end to end (processes, all cores; an otherwise idle machine)"
"$build/bench/live_bench" --benchmark_out="$root/docs/benchmarks/live_bench.json" --benchmark_out_format=json

# The targets of the issues; a missed one fails this script.
value() {  # value FILE BENCHMARK FIELD
  awk -v name="\"$2\"," -v field="\"$3\":" '
    $1 == "\"name\":" { inside = ($2 == name) }
    inside && $1 == field { gsub(/,/, "", $2); print $2; exit }' "$root/docs/benchmarks/$1.json"
}
status=0
check() {  # check LABEL VALUE OP LIMIT UNIT
  if awk -v v="$2" -v l="$4" -v op="$3" 'BEGIN { exit !((op == "<=" && v <= l) || (op == ">=" && v >= l)) }'; then
    printf '  ok    %-52s %12.4g %s (target %s %s)\n' "$1" "$2" "$5" "$3" "$4"
  else
    printf '  MISS  %-52s %12.4g %s (target %s %s)\n' "$1" "$2" "$5" "$3" "$4"
    status=1
  fi
}
g() { printf '%.4g' "$1"; }
echo "==> targets"
check "body, 10 min at 100 Hz (issue 3)" "$(value simulator_bench BM_SimulateBodyWalk10min100Hz/iterations:1/real_time real_time)" "<=" 30 s
check "crlb over the elbow sweep (issue 3)" "$(value simulator_bench BM_CrlbElbowSweep real_time)" "<=" 5000 ms
check "warm-started localisation, median over frames (issue 4)" "$(value tracking_bench BM_WarmStartedLocalisation/0/repeats:5_median per_frame_median_us)" "<=" 30 us
check "replay throughput (issue 4)" "$(value tracking_bench BM_ReplayKneeGait/iterations:3 unit_frames_per_s)" ">=" 20000 "unit frames/s"
check "warm-started localisation, median over frames (issue 16)" "$(value tracking_bench BM_WarmStartedLocalisation/0/repeats:5_median per_frame_median_us)" "<=" 8 us
check "warm joint solve, one frame pair (issue 16)" "$(value tracking_bench BM_JointSolveWarm/0 real_time)" "<=" 6 us
check "replay throughput on one core (issue 16)" "$(value tracking_bench BM_ReplayKneeGait/iterations:3 unit_frames_per_s)" ">=" 100000 "unit frames/s"
one=$(value tracking_threads_bench BM_ReplayBodyWalk/1/iterations:3/real_time unit_frames_per_s)
two=$(value tracking_threads_bench BM_ReplayBodyWalk/2/iterations:3/real_time unit_frames_per_s)
check "replay --threads 2 over one thread, body walk (issue 16)" "$(awk -v a="$two" -v b="$one" 'BEGIN { print a / b }')" ">=" 1.7 x
live=BM_LiveBody/iterations:1/real_time
check "live body at 200 Hz: frame to angle, p99 (issue 16)" "$(value live_bench $live frame_to_angle_p99_us)" "<=" 2000 us
check "live body at 200 Hz: frame to skeleton, p99 (issue 16)" "$(value live_bench $live frame_to_skeleton_p99_us)" "<=" 5000 us
# The least CPU: the services on one CPU (docs/performance.md, "Live, end
# to end"); where the kernel spreads them, recorded below.
one=BM_LiveBodyOneCpu/iterations:1/real_time
check "live body at 200 Hz, services on one CPU: their CPU (issue 16)" "$(value live_bench $one cpu_all_services_pct)" "<=" 25 "% of a core"
echo "==> recorded (no target)"
printf '  %-58s %12.4g %s\n' "warm constrained solve (--model joint), one frame pair" \
  "$(value tracking_bench BM_JointSolveWarm/1 real_time)" "us (on Ceres: $(g "$(value tracking_bench BM_JointSolveWarm/2 real_time)") us)"
for hop in calibration tracking body_model delivery; do
  printf '  %-58s %s / %s / %s us\n' "live body, hop $hop: p50 / p99 / max" "$(g "$(value live_bench $live hop_${hop}_p50_us)")" \
    "$(g "$(value live_bench $live hop_${hop}_p99_us)")" "$(g "$(value live_bench $live hop_${hop}_max_us)")"
done
for s in acquisition calibration tracking body_model all_services; do
  printf '  %-58s %12.4g %s\n' "live body, CPU of $s" "$(value live_bench $live cpu_${s}_pct)" "% of a core"
done
udp=BM_LiveBodyUdp/iterations:1/real_time
printf '  %-58s %s / %s us, services %s %% of a core\n' "live body over UDP alone: frame to angle / skeleton p99" \
  "$(g "$(value live_bench $udp frame_to_angle_p99_us)")" "$(g "$(value live_bench $udp frame_to_skeleton_p99_us)")" \
  "$(g "$(value live_bench $udp cpu_all_services_pct)")"
printf '  %-58s %s / %s us, services %s %% of a core\n' "live body, services on one CPU: frame to angle / skeleton p99" \
  "$(g "$(value live_bench $one frame_to_angle_p99_us)")" "$(g "$(value live_bench $one frame_to_skeleton_p99_us)")" \
  "$(g "$(value live_bench $one cpu_all_services_pct)")"
for speed in 5 10 20 40; do
  e=BM_LiveElbow/$speed/iterations:1/real_time
  printf '  %-58s %s / %s us, services %s %% of a core\n' "live elbow at $((200 * speed)) Hz: frame to angle p50 / p99" \
    "$(g "$(value live_bench $e frame_to_angle_p50_us)")" "$(g "$(value live_bench $e frame_to_angle_p99_us)")" \
    "$(g "$(value live_bench $e cpu_all_services_pct)")"
done
for mode in 0:open 1:secured; do
  printf '  %-58s %12.4g %s\n' "DDS unit-frame stream between participants, ${mode#*:}" \
    "$(value dds_bench "BM_UnitFrameStream/${mode%%:*}/iterations:5/real_time" frames_per_s)" "frames/s"
  printf '  %-58s %12.4g %s\n' "DDS unit-frame latency, write to pop, median, ${mode#*:}" \
    "$(value dds_bench "BM_UnitFrameLatency/${mode%%:*}/iterations:2000/real_time" median_us)" "us"
done
exit $status

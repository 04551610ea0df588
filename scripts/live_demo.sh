#!/usr/bin/env bash
# The live demo on a built tree: simulate a body, calibrate it, then run the
# DDS services on this host as in deployment, acquisition -> calibration ->
# tracking -> body model, record what they publish with `magdot echo`, and
# print the live accuracy against the simulator's truth.
#
#   scripts/live_demo.sh [BUILD]     (default build/)
# Environment:
#   MAGDOT_RIG, MAGDOT_SCENARIO   rig and scenario (default: the body demo)
#   MAGDOT_OUT                    output directory (default BUILD/demo)
#   MAGDOT_SPEED                  1 real time (default), 0 as fast as the services take
#   MAGDOT_DOMAIN                 DDS domain (default: one picked from the process id)
#   MAGDOT_EXTRA_READERS          readers of the angles and the skeleton started by the
#                                 caller, for the services to wait for too (default 0)
#   MAGDOT_ROS2                   1: also run magdot-ros2-bridge, the body on ROS 2's
#                                 topics (docs/ros2.md; default 0)
#   MAGDOT_ROS2_READERS           ROS 2 readers of rt/joint_states and rt/tf for the
#                                 bridge to wait for (default 0)
#   MAGDOT_MCAP                   1: also record magdot/raw, magdot/joint_angles and
#                                 magdot/skeleton (with /joint_states and /tf) into
#                                 live.mcap (docs/formats.md; default 0)
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build=${1:-$root/build}
bin="$build/bin"
magdot="$bin/magdot"
rig=${MAGDOT_RIG:-$root/config/rigs/body.yaml}
scenario=${MAGDOT_SCENARIO:-$root/config/scenarios/body_demo.yaml}
out=${MAGDOT_OUT:-$build/demo}/live_$(basename "$scenario" .yaml)
speed=${MAGDOT_SPEED:-1}
# Faster than real time, frames come further out of order in frame time.
if [ "$speed" = 1 ]; then window=0.25; else window=5; fi
export MAGDOT_DOMAIN=${MAGDOT_DOMAIN:-$((1 + $$ % 200))}
mkdir -p "$out"

echo "== simulate and calibrate $(basename "$scenario")"
"$magdot" simulate --rig "$rig" --scenario "$scenario" --out "$out"
"$magdot" calibrate thermal --rig "$rig" --input "$out/thermal.csv" --out "$out/cal.yaml"
"$magdot" calibrate iron --rig "$rig" --input "$out/iron.csv" --cal "$out/cal.yaml" --out "$out/cal.yaml"
"$magdot" calibrate bias --rig "$rig" --input "$out/bias.csv" --cal "$out/cal.yaml" --out "$out/cal.yaml"

echo "== services on DDS domain $MAGDOT_DOMAIN (speed $speed)"
pids=() names=()
cleanup() { for p in "${pids[@]}"; do kill -TERM "$p" 2>/dev/null || true; done; }
trap cleanup EXIT
start() {  # start NAME LOG COMMAND...: in the background, remembered for the stop
  local name=$1 log=$2
  shift 2
  "$@" 2>"$log" &
  pids+=($!) names+=("$name")
}
# Every stage waits for its readers downstream before it takes input, so
# nothing is published before someone listens.
# The recorders stop 3 s after the last sample, or after 10 minutes in all.
start echo_angles "$out/echo_angles.log" "$magdot" echo magdot/joint_angles --idle 3 --timeout 600 --out "$out/live_angles.csv"
start echo_skeleton "$out/echo_skeleton.log" "$magdot" echo magdot/skeleton --idle 3 --timeout 600 --out "$out/skeleton.csv"
raw_readers=1 extra=${MAGDOT_EXTRA_READERS:-0}
if [ "${MAGDOT_MCAP:-0}" = 1 ]; then
  start echo_mcap "$out/echo_mcap.log" "$magdot" echo --format mcap --rig "$rig" --idle 3 --timeout 600 \
    --out "$out/live.mcap" magdot/raw magdot/joint_angles magdot/skeleton
  raw_readers=2 extra=$((extra + 1))
fi
recorders=("${pids[@]}")
services=(acquisition calibration tracking body_model)
skeleton_readers=$((1 + extra))
if [ "${MAGDOT_ROS2:-0}" = 1 ]; then
  start ros2_bridge "$out/ros2_bridge.log" "$bin/magdot-ros2-bridge" --rig "$rig" \
    --wait-subscribers "${MAGDOT_ROS2_READERS:-0}"
  services+=(ros2_bridge)
  skeleton_readers=$((skeleton_readers + 1))
fi
start body_model "$out/body_model.log" "$bin/magdot-body-model" --rig "$rig" --wait-subscribers $skeleton_readers
start tracking "$out/tracking.log" "$bin/magdot-tracking" --rig "$rig" --reorder-window "$window" \
  --wait-subscribers $((2 + extra))
start calibration "$out/calibration.log" "$bin/magdot-calibration" --rig "$rig" --cal "$out/cal.yaml" --wait-subscribers 1
failed=0
"$bin/magdot-acquisition" --rig "$rig" --input "$out/session.csv" --speed "$speed" --wait-subscribers $raw_readers \
  2>"$out/acquisition.log" || { echo "acquisition: exit $?"; failed=1; }
for p in "${recorders[@]}"; do wait "$p" || { echo "a recorder: exit $?"; failed=1; }; done

# The stop: every service must exit 0 within 5 s of its SIGTERM.
now() { date +%s.%N; }
trap - EXIT
for i in "${!pids[@]}"; do kill -TERM "${pids[$i]}" 2>/dev/null || true; done
t0=$(now)
for i in "${!pids[@]}"; do
  p=${pids[$i]} name=${names[$i]}
  case "$name" in echo_*) continue ;; esac
  while kill -0 "$p" 2>/dev/null && awk -v a="$(now)" -v b="$t0" 'BEGIN { exit !(a - b < 5) }'; do sleep 0.05; done
  if kill -0 "$p" 2>/dev/null; then
    kill -KILL "$p"
    echo "stopped: $name still running 5 s after SIGTERM: killed"
    failed=1
  fi
  rc=0
  wait "$p" || rc=$?
  printf 'stopped: %s exit %d within %.2f s\n' "$name" "$rc" "$(awk -v a="$(now)" -v b="$t0" 'BEGIN { print a - b }')"
  [ "$rc" = 0 ] || failed=1
done
for s in "${services[@]}"; do grep "^$s: received=" "$out/$s.log" | tail -n 1; done
grep -h "samples from" "$out/echo_angles.log" "$out/echo_skeleton.log"

echo "== accounting (every sample in one bucket at every stage, docs/services.md)"
# count SERVICE KEY: a number from the service's last line (0 when absent).
count() {
  grep "^$1: received=" "$out/$1.log" | tail -n 1 | tr ' ' '\n' | awk -F= -v k="$2" '$1 == k { print $2; f = 1 } END { if (!f) print 0 }'
}
# Arrived at SERVICE: what it received, and what it found missing in
# transit (sequence gaps, samples the middleware lost or rejected).
arrived() { echo $(( $(count "$1" received) + $(count "$1" lost.gap) + $(count "$1" lost.middleware) + $(count "$1" lost.rejected) )); }
# Sent by SERVICE: what it published and its readers acknowledged; for
# calibration, which keeps the acquisition's numbers, also what it could
# not send (the next stage counts those in its gaps).
sent() {
  local extra=0
  [ "$1" = calibration ] && extra=$(count "$1" lost.unsent)
  echo $(( $(count "$1" published) - $(count "$1" lost.unacknowledged) + extra ))
}
unaccounted=0
printf '%-12s %9s %9s %9s %9s %9s %9s %12s\n' stage received published consumed refused dropped lost unaccounted
for s in "${services[@]}"; do
  u=$(count $s unaccounted)
  unaccounted=$(( unaccounted + ${u#-} ))
  printf '%-12s %9s %9s %9s %9s %9s %9s %12s\n' $s "$(count $s received)" "$(count $s published)" \
    "$(count $s consumed)" "$(count $s refused)" "$(count $s dropped)" "$(count $s lost)" "$u"
done
# Between the stages: what one published and its readers acknowledged
# arrived at the next, or is counted missing there.
hops=(acquisition:calibration calibration:tracking tracking:body_model)
[ "${MAGDOT_ROS2:-0}" = 1 ] && hops+=(body_model:ros2_bridge)
for hop in "${hops[@]}"; do
  from=${hop%%:*} to=${hop##*:}
  d=$(( $(sent "$from") - $(arrived "$to") ))
  unaccounted=$(( unaccounted + ${d#-} ))
  printf '%-12s %s -> %s: %s sent, %s arrived or counted missing\n' hop "$from" "$to" "$(sent "$from")" "$(arrived "$to")"
done
lost=0 dropped=0 refused=0
for s in "${services[@]}"; do
  lost=$(( lost + $(count $s lost) )) dropped=$(( dropped + $(count $s dropped) )) refused=$(( refused + $(count $s refused) ))
done
echo "accounting: $(count acquisition published) frames published, $(count tracking published) angles," \
  "$(count body_model published) skeletons; lost $lost, dropped $dropped, refused $refused; unaccounted $unaccounted"

echo "== live accuracy ($out/live_angles.csv against the truth)"
"$magdot" eval --truth "$out/truth.csv" --angles "$out/live_angles.csv"
echo "== Cramer-Rao bound of this placement"
"$magdot" crlb --rig "$rig" --scenario "$scenario"
echo "== last skeleton ($out/skeleton.csv)"
last=$(tail -n 1 "$out/skeleton.csv" | cut -d, -f1)
grep "^$last," "$out/skeleton.csv"
[ "$unaccounted" = 0 ] || failed=1
exit "$failed"

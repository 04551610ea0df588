#!/usr/bin/env bash
# The README's main job on a built tree: simulate the elbow sweep, calibrate
# (thermal, iron, then bias), replay, and print the accuracy against the truth and
# against the Cramér-Rao bound.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build=${1:-$root/build}
magdot="$build/bin/magdot"
out=${MAGDOT_OUT:-$build/demo}/elbow
rig="$root/config/rigs/elbow.yaml"
scenario="$root/config/scenarios/elbow_sweep.yaml"
"$magdot" rig check "$rig"
"$magdot" simulate --rig "$rig" --scenario "$scenario" --out "$out"
"$magdot" recording info "$out/session.csv"
"$magdot" calibrate thermal --rig "$rig" --input "$out/thermal.csv" --out "$out/cal.yaml"
"$magdot" calibrate iron --rig "$rig" --input "$out/iron.csv" --cal "$out/cal.yaml" --out "$out/cal.yaml"
"$magdot" calibrate bias --rig "$rig" --input "$out/bias.csv" --cal "$out/cal.yaml" --out "$out/cal.yaml"
for method in joint paper; do
  "$magdot" replay --method "$method" --rig "$rig" --cal "$out/cal.yaml" --input "$out/session.csv" \
    --out "$out/angles_$method.csv"
  echo "== accuracy, method $method"
  "$magdot" eval --truth "$out/truth.csv" --angles "$out/angles_$method.csv"
done
echo "== Cramer-Rao bound"
"$magdot" crlb --rig "$rig" --scenario "$scenario" --out "$out/crlb.csv"
echo "== live: the simulated body through the DDS services"
bash "$root/scripts/live_demo.sh" "$build"

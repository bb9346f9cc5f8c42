#!/bin/bash
# Every acceptance figure of the 3-D reconstruction (issue 3), measured through the replay outputs
# of FORMATS.md on the landed build: KITTI D1-all, KITTI odometry drift, trajectory error on
# simulated walks, fused-depth deviation and dynamics on simulated walks with people, and the
# benchmark. Needs ../shared/data for the KITTI figures (skipped with a message without it).
# Usage: scripts/reconstruction-figures.sh [WORKDIR]   (default: a temporary folder, removed after)
set -euo pipefail
cd "$(dirname "$0")/.."
B=build/release/bin
DATA=${SOV_SHARED_DATA_DIR:-../shared/data}
if [[ $# -gt 0 ]]; then W=$1; mkdir -p "$W"; else W=$(mktemp -d); trap 'rm -rf "$W"' EXIT; fi
cmake --preset release >/dev/null && cmake --build build/release >/dev/null

echo "== KITTI stereo: D1-all of each frame with ground truth (one-frame recordings)"
if [[ -d $DATA ]]; then
  rm -rf "$W/ds" && $B/sov-dataset --all "$DATA" --out "$W/ds" >/dev/null
  for r in "$W"/ds/kitti20*; do
    n=$(basename "$r"); rm -rf "$W/disp_$n"
    $B/sovd replay "$r" --disparity-dir "$W/disp_$n" 2>/dev/null
    echo "$n: $($B/sov-eval-disparity "$r" "$W/disp_$n" | tail -1)"
  done
  echo "== KITTI odometry clip: end-point drift (vision only: no IMU in the clip)"
  rm -f "$W/kitti_traj.txt"
  $B/sovd replay "$W/ds/kitti_odometry_06" --trajectory "$W/kitti_traj.txt" 2>/dev/null
  $B/sov-eval-trajectory --trajectory "$W/kitti_traj.txt" --recording "$W/ds/kitti_odometry_06" |
    grep -E 'path_length|end_drift|max_position'
else
  echo "no $DATA: KITTI figures skipped"
fi

echo "== simulated walks, 30 frames 1280x720: trajectory error (max over the walk)"
for sc in street:1 street:7 people_crossing:2 wall_shoreline:3 cluttered:4 stairs_down:5 head_height:6; do
  s=${sc%%:*}; seed=${sc##*:}; rec="$W/sim_${s}_$seed"
  [[ -d $rec ]] || $B/sov-sim --scenario "$s" --seed "$seed" --frames 30 --out "$rec" >/dev/null
  rm -f "$W/traj_${s}_$seed.txt"
  $B/sovd replay "$rec" --trajectory "$W/traj_${s}_$seed.txt" 2>/dev/null
  echo "$s seed $seed: $($B/sov-eval-trajectory --trajectory "$W/traj_${s}_$seed.txt" --recording "$rec" |
    grep -E 'max_position_error_m' | tr '\n' ' ')"
done

echo "== simulated walks with people crossing: fused vs single-frame depth, dynamics (pipeline, VO motion)"
for seed in 1 2 3; do
  rec="$W/sim_people_crossing_$seed"
  [[ -d $rec ]] || $B/sov-sim --scenario people_crossing --seed "$seed" --frames 30 --out "$rec" >/dev/null
  echo "seed $seed:"
  $B/sov-eval-fusion --recording "$rec" --scenario people_crossing --seed "$seed" | grep -E '^\[current\] (depth|dynamics over|max model|dynamics \+ fusion)'
done

echo "== benchmark: 150-frame street walk at 1280x720"
$B/sov-bench --frames 150 --window 50

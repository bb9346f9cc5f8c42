#!/usr/bin/env bash
# Every acceptance figure of the scene segmentation (issue 4), on the built tree: each simulator
# scenario with seeds the tests do not use, replayed and scored by sov-eval-scene; the KITTI
# footprints by sov-eval-footprint when ../shared/data is there.
# Usage: scripts/segmentation-figures.sh [OUT_DIR (default out/segmentation)] [SEEDS (default "101 102")]
# (FRAMES=N frames a recording, default 60; REC_DIR=DIR reuses recordings DIR/<scenario>_s<seed>)
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
out=${1:-out/segmentation}
seeds=${2:-101 102}
bin=build/release/bin
frames=${FRAMES:-60}
mkdir -p "$out"
summary="$out/summary.txt"
: >"$summary"
keys='ground.frames_with_plane|ground.angle_error_deg|ground.height_error_m|ground.pixel_iou:|obstacles.precision|obstacles.recall|obstacles.merged|obstacles.wall_class|obstacles.head_height_recall|obstacles.dynamic|identity.switches_per_100|negatives.precision|negatives.recall|negatives.strict_recall|negatives.detection_distance_m|free_space.success|stage_ms.segmentation'
for seed in $seeds; do
  for scenario in $("$bin/sov-sim" --list | awk '{print $1}'); do
    rec="${REC_DIR:-$out/rec}/${scenario}_s${seed}"  # REC_DIR: recordings made before, reused
    run="$out/run/${scenario}_s${seed}"
    [ -f "$rec/cam0/data.csv" ] || "$bin/sov-sim" --scenario "$scenario" --seed "$seed" --frames "$frames" --out "$rec" >/dev/null
    rm -rf "$run" && mkdir -p "$run"
    "$bin/sovd" replay "$rec" --scene-log "$run/scene.jsonl" --labels-dir "$run/labels" 2>"$run/replay.txt"
    "$bin/sov-eval-scene" --recording "$rec" --scene-log "$run/scene.jsonl" --labels-dir "$run/labels" \
      --scenario "$scenario" --seed "$seed" >"$run/eval.txt"
    {
      echo "== $scenario seed $seed"
      grep -E "^($keys)" "$run/eval.txt"
    } | tee -a "$summary"
  done
done
data=../shared/data
if [ -d "$data/kitti2015" ]; then
  "$bin/sov-dataset" --all "$data" --out "$out/kitti" >/dev/null
  for rec in "$out"/kitti/kitti20*; do
    echo "== $(basename "$rec") footprints" | tee -a "$summary"
    "$bin/sov-eval-footprint" --recording "$rec" | grep -E "^(our_|all_our_|gt_cells|precision|recall)" | tee -a "$summary"
  done
else
  echo "(no ../shared/data: KITTI footprints skipped)" | tee -a "$summary"
fi
echo "segmentation figures: $summary"

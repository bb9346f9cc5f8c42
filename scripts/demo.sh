#!/usr/bin/env bash
# The main job on the embedded default input: simulates the default street scenario, replays it
# through the pipeline and draws what it found. Usage: scripts/demo.sh [OUT_DIR]  (default out/demo)
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
out=${1:-out/demo}
scripts/setup.sh
cmake --preset release >/dev/null
cmake --build --preset release -j "$(nproc)" --target sovd sov-sim sov-view sov-eval-trajectory sov-eval-scene
bin=build/release/bin
rm -rf "$out"
mkdir -p "$out"
"$bin/sov-sim" --scenario street --seed 1 --frames 30 --out "$out/recording"
"$bin/sovd" replay "$out/recording" --scene-log "$out/scene.jsonl" --disparity-dir "$out/disparity" \
  --fused-depth-dir "$out/fused_depth" --trajectory "$out/trajectory.txt" --labels-dir "$out/labels"
"$bin/sov-eval-trajectory" --trajectory "$out/trajectory.txt" --recording "$out/recording" \
  >"$out/trajectory_errors.txt"
"$bin/sov-eval-scene" --recording "$out/recording" --scene-log "$out/scene.jsonl" --labels-dir "$out/labels" \
  --scenario street --seed 1 >"$out/segmentation_scores.txt"
"$bin/sov-view" "$out/recording" --scene-log "$out/scene.jsonl" --disparity-dir "$out/disparity" \
  --out "$out/view" >/dev/null
cat <<MSG

demo: done. In $out:
  recording/         the simulated street (a FORMATS.md recording, ground truth in gt/)
  scene.jsonl        the scene log, one line a frame
  disparity/         one disparity map a frame (uint16 PNG, disparity * 256)
  fused_depth/       one fused depth map a frame (uint16 PNG, millimetres; empty until points are
                     confident, after 5 frames)
  trajectory.txt     the camera's trajectory (TUM), and trajectory_errors.txt its error against the truth
  labels/            one scene-label image a frame (uint16 PNG: 65535 ground, else the object id)
  segmentation_scores.txt  the scene log scored against the truth (ground, obstacles, holes, free space)
  view/<t>.png       one picture a frame: the left image with detections above the disparity map
  view/overview.png  six frames on one sheet
MSG

#!/usr/bin/env bash
# The segmentation stage's time a frame (issue 4: at most 10 ms at 1280x720 on 2 cores), measured by
# sov-bench on every simulator scenario for each seed: a line a run (sov-bench's summary line of the
# stage), then the median and p95 over all their frames together.
# Usage: scripts/segmentation-bench.sh [OUT_DIR (default out/segmentation-bench)] [SEEDS (default "31 32 33")]
# (FRAMES=N frames a recording, default 40; REC_DIR=DIR reuses recordings DIR/<scenario>_s<seed>;
# WIDTH/HEIGHT the size, default 1280x720). Times depend on the machine's load: compare binaries
# in one run, side by side, and the instructions with scripts/instruction-count.sh.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
out=${1:-out/segmentation-bench}
seeds=${2:-31 32 33}
bin=build/release/bin
frames=${FRAMES:-40} width=${WIDTH:-1280} height=${HEIGHT:-720}
mkdir -p "$out"
times="$out/times.txt"
: >"$times"
for seed in $seeds; do
  for scenario in $("$bin/sov-sim" --list | awk '{print $1}'); do
    rec="${REC_DIR:-$out/rec}/${scenario}_s${seed}"
    [ -f "$rec/cam0/data.csv" ] || "$bin/sov-sim" --scenario "$scenario" --seed "$seed" --frames "$frames" \
      --width "$width" --height "$height" --out "$rec" >/dev/null
    : >"$out/run.txt"
    "$bin/sov-bench" "$rec" --stage segmentation --times "$out/run.txt" >"$out/bench_${scenario}_s${seed}.txt"
    awk '$2 == "segmentation" {print $3, $1}' "$out/run.txt" >>"$times"
    echo "$scenario seed $seed: $(grep '^segmentation at' "$out/bench_${scenario}_s${seed}.txt")"
  done
done
# Nearest rank as sov::eval::percentile: index round(p * (n - 1)) of the sorted times, from 0. Then
# the same over each run's first 5 frames (the cold start: the segmentation set is the whole
# disparity until the fused model has confident points, SegmentationConfig::cold_start_frames) and
# over the others: 5 frames of a run's 40-60 are 8-12 % of them, so the slowest ones set the p95.
summary() {
  sort -g | awk -v what="$1" '{v[NR - 1] = $1; if ($1 > 10) over++} END {
    if (NR == 0) exit 1
    m = v[int(0.50 * (NR - 1) + 0.5)]; p = v[int(0.95 * (NR - 1) + 0.5)]
    printf "%s: %d frames, segmentation median %.2f ms, p95 %.2f ms (budget 10 ms), %d over\n", what, NR, m, p, over }'
}
summary "all runs" <"$times"
awk '$2 < 5' "$times" | summary "  first 5 frames of each run (cold start)"
awk '$2 >= 5' "$times" | summary "  the other frames"

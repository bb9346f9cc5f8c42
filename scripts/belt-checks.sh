#!/usr/bin/env bash
# The belt protocol library as the firmware sees it: cross-compiled for the belt's Cortex-M4 (no heap,
# no exceptions, no OS), and fuzzed with libFuzzer for SECONDS (default 60) over the committed corpus.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
scripts/setup.sh scripts/debian-packages-belt.txt
belt-protocol/cortex-m4/build.sh
belt-protocol/fuzz/run.sh "${1:-60}"

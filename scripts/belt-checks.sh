#!/usr/bin/env bash
# The belt protocol library and firmware core as the belt sees them: cross-compiled for the belt's
# Cortex-M4 (no heap, no exceptions, no OS); the protocol decoders fuzzed with libFuzzer for SECONDS
# (default 60) over the committed corpus, and the firmware core for FW_SECONDS (default 30).
#   scripts/belt-checks.sh [SECONDS] [FW_SECONDS]
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
scripts/setup.sh scripts/debian-packages-belt.txt
belt-protocol/cortex-m4/build.sh
belt-protocol/fuzz/run.sh "${1:-60}"
belt-protocol/fuzz/run.sh "${2:-30}" "" firmware

#!/usr/bin/env bash
# Builds the belt protocol fuzzer with clang (libFuzzer + ASan + UBSan) and runs it over a copy of the
# committed seed corpus.   belt-protocol/fuzz/run.sh [SECONDS] [BUILD_DIR]
# Defaults: 60 s, build/fuzz in the repo root. Exits non-zero on any crash, leak, UB or timeout.
set -euo pipefail

seconds="${1:-60}"
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
lib="$(dirname "$here")"
out="${2:-$(cd "$lib/.." && pwd)/build/fuzz}"
CXX="${CXX_FUZZ:-clang++}"
if ! command -v "$CXX" >/dev/null 2>&1; then
  echo "error: $CXX not found; install: apt-get install -y clang libclang-rt-14-dev" >&2
  exit 2
fi

mkdir -p "$out"
"$CXX" -std=c++20 -g -O1 -fno-omit-frame-pointer -fsanitize=fuzzer,address,undefined \
  -fno-sanitize-recover=undefined -Wall -Wextra -Werror -I"$lib/include" -I"$lib/src" \
  "$here/fuzz_decoder.cpp" "$lib"/src/*.cpp -o "$out/fuzz_decoder"

# Work on a copy so new inputs never land in the committed corpus.
rm -rf "$out/corpus" "$out/artifacts"
mkdir -p "$out/corpus" "$out/artifacts"
cp "$here"/corpus/* "$out/corpus/"
cd "$out"
UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1 ASAN_OPTIONS=detect_leaks=1 \
  ./fuzz_decoder -max_total_time="$seconds" -max_len=4096 -timeout=10 -print_final_stats=1 \
  -artifact_prefix="$out/artifacts/" corpus
echo "ok: no findings in ${seconds} s"

#!/usr/bin/env bash
# Builds a belt fuzzer with clang (libFuzzer + ASan + UBSan) and runs it over a copy of the committed
# seed corpus.   belt-protocol/fuzz/run.sh [SECONDS] [BUILD_DIR] [TARGET]
# TARGET: decoder (the protocol's deframers and decoder, fuzz_decoder.cpp; the default) or firmware
# (the belt firmware core, ../firmware/fuzz/fuzz_firmware.cpp, fed the same corpus).
# Defaults: 60 s, build/fuzz in the repo root. Exits non-zero on any crash, leak, UB or timeout.
set -euo pipefail

seconds="${1:-60}"
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
lib="$(dirname "$here")"
out="${2:-$(cd "$lib/.." && pwd)/build/fuzz}"
target="${3:-decoder}"
case "$target" in
  decoder) sources=("$here/fuzz_decoder.cpp" "$lib"/src/*.cpp) ;;
  firmware) sources=("$lib/firmware/fuzz/fuzz_firmware.cpp" "$lib"/firmware/src/*.cpp "$lib"/src/*.cpp) ;;
  *) echo "error: unknown fuzz target '$target' (decoder, firmware)" >&2; exit 2 ;;
esac
CXX="${CXX_FUZZ:-clang++}"
if ! command -v "$CXX" >/dev/null 2>&1; then
  echo "error: $CXX not found; install: apt-get install -y clang libclang-rt-14-dev" >&2
  exit 2
fi

mkdir -p "$out"
"$CXX" -std=c++20 -g -O1 -fno-omit-frame-pointer -fsanitize=fuzzer,address,undefined \
  -fno-sanitize-recover=undefined -Wall -Wextra -Werror -I"$lib/include" -I"$lib/src" \
  -I"$lib/firmware/include" "${sources[@]}" -o "$out/fuzz_$target"

# Work on a copy so new inputs never land in the committed corpus.
work="$out/$target"
rm -rf "$work/corpus" "$work/artifacts"
mkdir -p "$work/corpus" "$work/artifacts"
cp "$here"/corpus/* "$work/corpus/"
cd "$work"
UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1 ASAN_OPTIONS=detect_leaks=1 \
  "$out/fuzz_$target" -max_total_time="$seconds" -max_len=4096 -timeout=10 -print_final_stats=1 \
  -artifact_prefix="$work/artifacts/" corpus
echo "ok: $target: no findings in ${seconds} s"

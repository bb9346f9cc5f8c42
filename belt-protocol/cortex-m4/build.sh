#!/usr/bin/env bash
# Cross-builds the belt protocol library for the belt's Cortex-M4F, links a bare-metal test image and
# proves that neither needs the heap, exceptions or an OS.
#   belt-protocol/cortex-m4/build.sh [BUILD_DIR]      (default: build/cortex-m4 in the repo root)
# Needs Debian's gcc-arm-none-eabi and libnewlib-arm-none-eabi; installs nothing itself.
set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
lib="$(dirname "$here")"
out="${1:-$(cd "$lib/.." && pwd)/build/cortex-m4}"
CXX=arm-none-eabi-g++
for tool in "$CXX" arm-none-eabi-ar arm-none-eabi-nm arm-none-eabi-size; do
  if ! command -v "$tool" >/dev/null 2>&1; then
    echo "error: $tool not found; install: apt-get install -y gcc-arm-none-eabi libnewlib-arm-none-eabi" >&2
    exit 2
  fi
done

flags=(-mcpu=cortex-m4 -mthumb -mfloat-abi=hard -mfpu=fpv4-sp-d16 -std=c++20 -fno-exceptions -fno-rtti
       -ffreestanding -Os -Wall -Wextra -Wshadow -Werror -ffunction-sections -fdata-sections
       -I"$lib/include" -I"$lib/src")
mkdir -p "$out"
objs=()
for src in "$lib"/src/*.cpp; do
  obj="$out/$(basename "${src%.cpp}").o"
  "$CXX" "${flags[@]}" -c "$src" -o "$obj"
  objs+=("$obj")
done
rm -f "$out/libsov_belt_protocol.a"
arm-none-eabi-ar rcs "$out/libsov_belt_protocol.a" "${objs[@]}"

"$CXX" "${flags[@]}" -c "$here/image.cpp" -o "$out/image.o"
"$CXX" "${flags[@]}" --specs=nosys.specs --specs=nano.specs -Wl,--gc-sections -Wl,-Map="$out/image.map" \
  "$out/image.o" "$out/libsov_belt_protocol.a" -o "$out/image.elf"

# The library itself must not reference any of these; the image must not pull them in.
forbidden='malloc|calloc|realloc|free|_Znwj|_Znaj|_Znw|_Zna|_ZdlPv|_ZdaPv|__cxa_throw|__cxa_allocate_exception|__cxa_begin_catch|__gxx_personality|_Unwind_|_sbrk|printf|abort'
if arm-none-eabi-nm -u "$out/libsov_belt_protocol.a" | grep -Ew "$forbidden"; then
  echo "error: the library references heap/exception/libc symbols (above)" >&2
  exit 1
fi
if arm-none-eabi-nm "$out/image.elf" | awk '{print $NF}' | grep -Ew "$forbidden"; then
  echo "error: the test image pulled in heap/exception/libc symbols (above)" >&2
  exit 1
fi
echo "external symbols the library needs (only compiler-emitted memory primitives are acceptable):"
comm -23 <(arm-none-eabi-nm -u "$out/libsov_belt_protocol.a" | awk 'NF == 2 {print $2}' | sort -u) \
         <(arm-none-eabi-nm --defined-only "$out/libsov_belt_protocol.a" | awk 'NF == 3 {print $3}' | sort -u) |
  sed 's/^/  /'
echo "library code size (text data bss per object):"
arm-none-eabi-size -t "$out/libsov_belt_protocol.a" | sed 's/^/  /'
echo "test image:"
arm-none-eabi-size "$out/image.elf" | sed 's/^/  /'
echo "ok: cortex-m4 build in $out"

#!/usr/bin/env bash
# Cross-builds the belt protocol library and the firmware core (firmware/) for the belt's Cortex-M4F,
# links a bare-metal test image and proves that none of them needs the heap, exceptions or an OS.
#   belt-protocol/cortex-m4/build.sh [BUILD_DIR]      (default: build/cortex-m4 in the repo root)
# Needs Debian's gcc-arm-none-eabi and libnewlib-arm-none-eabi; installs nothing itself.
set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
lib="$(dirname "$here")"
out="${1:-$(cd "$lib/.." && pwd)/build/cortex-m4}"
CXX=arm-none-eabi-g++
for tool in "$CXX" arm-none-eabi-ar arm-none-eabi-nm arm-none-eabi-size; do
  if ! command -v "$tool" >/dev/null 2>&1; then
    echo "error: $tool not found; install: apt-get install -y gcc-arm-none-eabi libnewlib-arm-none-eabi libstdc++-arm-none-eabi-newlib" >&2
    exit 2
  fi
done

flags=(-mcpu=cortex-m4 -mthumb -mfloat-abi=hard -mfpu=fpv4-sp-d16 -std=c++20 -fno-exceptions -fno-rtti
       -ffreestanding -Os -Wall -Wextra -Wshadow -Werror -ffunction-sections -fdata-sections
       -I"$lib/include" -I"$lib/src" -I"$lib/firmware/include")
mkdir -p "$out"

# build_lib NAME SRC_DIR: every .cpp of SRC_DIR into $out/libNAME.a
build_lib() {
  local name="$1" dir="$2" objs=() src obj
  for src in "$dir"/*.cpp; do
    obj="$out/$name-$(basename "${src%.cpp}").o"
    "$CXX" "${flags[@]}" -I"$dir" -c "$src" -o "$obj"
    objs+=("$obj")
  done
  rm -f "$out/lib$name.a"
  arm-none-eabi-ar rcs "$out/lib$name.a" "${objs[@]}"
}
build_lib sov_belt_protocol "$lib/src"
build_lib sov_belt_firmware "$lib/firmware/src"
libs=("$out/libsov_belt_firmware.a" "$out/libsov_belt_protocol.a")

"$CXX" "${flags[@]}" -c "$here/image.cpp" -o "$out/image.o"
"$CXX" "${flags[@]}" --specs=nosys.specs --specs=nano.specs -Wl,--gc-sections -Wl,-Map="$out/image.map" \
  "$out/image.o" "${libs[@]}" -o "$out/image.elf"

# The libraries themselves must not reference any of these; the image must not pull them in.
forbidden='malloc|calloc|realloc|free|_Znwj|_Znaj|_Znw|_Zna|_ZdlPv|_ZdaPv|__cxa_throw|__cxa_allocate_exception|__cxa_begin_catch|__gxx_personality|_Unwind_|_sbrk|printf|abort'
for a in "${libs[@]}"; do
  if arm-none-eabi-nm -u "$a" | grep -Ew "$forbidden"; then
    echo "error: $(basename "$a") references heap/exception/libc symbols (above)" >&2
    exit 1
  fi
done
if arm-none-eabi-nm "$out/image.elf" | awk '{print $NF}' | grep -Ew "$forbidden"; then
  echo "error: the test image pulled in heap/exception/libc symbols (above)" >&2
  exit 1
fi
echo "external symbols the libraries need (only compiler-emitted memory primitives are acceptable):"
comm -23 <(arm-none-eabi-nm -u "${libs[@]}" | awk 'NF == 2 {print $2}' | sort -u) \
         <(arm-none-eabi-nm --defined-only "${libs[@]}" | awk 'NF == 3 {print $3}' | sort -u) |
  sed 's/^/  /'
for a in "${libs[@]}"; do
  echo "$(basename "$a") code size (text data bss per object):"
  arm-none-eabi-size -t "$a" | sed 's/^/  /'
done
echo "test image:"
arm-none-eabi-size "$out/image.elf" | sed 's/^/  /'
echo "ok: cortex-m4 build in $out"

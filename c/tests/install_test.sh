#!/bin/sh
# Install libdjir into a scratch prefix and use it the three documented ways:
# find_package(djir), pkg-config, and copying the sources; then the same as a shared library. Each prints the document's
# sample packet. Run by python/tests/c/test_install.py; docs/c.md quotes these commands.
set -eu
C_DIR=$(cd "$(dirname "$0")/.." && pwd)
WORK=${1:-$(mktemp -d)}
SAMPLE="AA 1A 00 03 00 00 00 00 22 11 A2 42 0E 00 20 00 30 00 40 00 01 14 7B 40 97 BE"
cd "$C_DIR"

# 1. build and install (library, headers, CMake config, pkg-config file, djir-decode)
cmake -S . -B "$WORK/build" -DCMAKE_BUILD_TYPE=Release -DDJIR_BUILD_TESTS=OFF -DDJIR_BUILD_EXAMPLES=OFF
cmake --build "$WORK/build" -j2
cmake --install "$WORK/build" --prefix "$WORK/prefix"

# 2. find_package(djir) from another CMake project
cmake -S tests/consumer -B "$WORK/consumer" -DCMAKE_PREFIX_PATH="$WORK/prefix"
cmake --build "$WORK/consumer"
test "$("$WORK/consumer/consumer")" = "$SAMPLE"

# 3. pkg-config
PKG_CONFIG_PATH=$(dirname "$(find "$WORK/prefix" -name djir.pc)")
export PKG_CONFIG_PATH
cc -std=c99 tests/consumer/main.c $(pkg-config --cflags --libs djir) -o "$WORK/consumer-pc"
test "$("$WORK/consumer-pc")" = "$SAMPLE"

# 4. copy the sources into your tree: no build system needed
mkdir -p "$WORK/vendored"
cp include/*.h src/*.c "$WORK/vendored/"
cc -std=c99 -Os -I"$WORK/vendored" "$WORK"/vendored/*.c tests/consumer/main.c -o "$WORK/consumer-copy"
test "$("$WORK/consumer-copy")" = "$SAMPLE"

# 5. the headers also as <djir/djir.h> (installed include/djir/), through CMake and pkg-config
sed 's|#include "djir.h"|#include <djir/djir.h>|' tests/consumer/main.c >"$WORK/main_angle.c"
grep -q '#include <djir/djir.h>' "$WORK/main_angle.c"
cc -std=c99 "$WORK/main_angle.c" $(pkg-config --cflags --libs djir) -o "$WORK/consumer-angle"
test "$("$WORK/consumer-angle")" = "$SAMPLE"
test -f "$WORK/prefix/share/licenses/djir/LICENSE"

# 6. BUILD_SHARED_LIBS=ON: libdjir.so with a versioned soname, exporting the djir_* API only
cmake -S . -B "$WORK/build-so" -DCMAKE_BUILD_TYPE=Release -DBUILD_SHARED_LIBS=ON -DDJIR_BUILD_TESTS=OFF \
  -DDJIR_BUILD_EXAMPLES=OFF
cmake --build "$WORK/build-so" -j2
cmake --install "$WORK/build-so" --prefix "$WORK/prefix-so"
SO=$(find "$WORK/prefix-so" -name 'libdjir.so.*.*.*' | head -1)
test -n "$SO"
SONAME=$(objdump -p "$SO" | awk '$1 == "SONAME" {print $2}')
echo "shared library: $(basename "$SO"), soname $SONAME"
case $SONAME in libdjir.so.[0-9]*) ;; *) echo "bad soname: $SONAME" >&2; exit 1 ;; esac
test -L "$(dirname "$SO")/$SONAME"
nm -D --defined-only "$SO" | awk '$2 ~ /^[TDRB]$/ {print $3}' | sed 's/@.*//' | sort -u >"$WORK/exported.txt"
grep -ohE '\<djir_[a-z0-9_]+ *\(' include/*.h | sed 's/ *(//' | sort -u >"$WORK/declared.txt"
comm -23 "$WORK/exported.txt" "$WORK/declared.txt" >"$WORK/extra.txt"
if [ -s "$WORK/extra.txt" ]; then echo "exported but not public API:" >&2; cat "$WORK/extra.txt" >&2; exit 1; fi
test "$(wc -l <"$WORK/exported.txt")" -gt 50
cmake -S tests/consumer -B "$WORK/consumer-so" -DCMAKE_PREFIX_PATH="$WORK/prefix-so"
cmake --build "$WORK/consumer-so"
objdump -p "$WORK/consumer-so/consumer" | grep -q "NEEDED *$SONAME"
test "$("$WORK/consumer-so/consumer")" = "$SAMPLE"
PKG_CONFIG_PATH=$(dirname "$(find "$WORK/prefix-so" -name djir.pc)")
cc -std=c99 "$WORK/main_angle.c" $(PKG_CONFIG_PATH=$PKG_CONFIG_PATH pkg-config --cflags --libs djir) -o "$WORK/consumer-so-pc"
test "$(LD_LIBRARY_PATH=$(dirname "$SO") "$WORK/consumer-so-pc")" = "$SAMPLE"

echo "install test: find_package, pkg-config and copied sources all print the sample packet"
echo "install test: <djir/djir.h>, the installed LICENSE and the shared library ($SONAME, $(wc -l <"$WORK/exported.txt") djir_* symbols exported, nothing else) work too"

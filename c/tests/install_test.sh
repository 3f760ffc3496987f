#!/bin/sh
# Install libdjir into a scratch prefix and use it the three documented ways:
# find_package(djir), pkg-config, and copying the sources. Each prints the document's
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

echo "install test: find_package, pkg-config and copied sources all print the sample packet"

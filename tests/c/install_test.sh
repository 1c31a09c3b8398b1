#!/bin/sh
# install_test.sh BUILD_DIR SCRATCH CONSUMER_SRC CC CMAKE
# Installs the weft build into SCRATCH/prefix, then builds and runs a consumer against it
# with CMake (find_package(Weft 0.1 CONFIG), shared and static) and with pkg-config.
set -eu
build=$1 scratch=$2 consumer=$3 cc=$4 cmake=$5
rm -rf "$scratch"
prefix=$scratch/prefix
"$cmake" --install "$build" --prefix "$prefix"
libdir=$(dirname "$(find "$prefix" -name 'libweft.so' | head -n 1)")
test -f "$prefix/include/weft.h" && test -f "$prefix/include/weft.hpp"
test -f "$libdir/libweft.a" && test -L "$libdir/libweft.so"
test -f "$libdir/cmake/Weft/WeftConfig.cmake" && test -f "$libdir/cmake/Weft/WeftConfigVersion.cmake"

echo "== CMake consumer"
"$cmake" -S "$consumer" -B "$scratch/cmake-build" -DCMAKE_PREFIX_PATH="$prefix" -DCMAKE_C_COMPILER="$cc" \
  -DCMAKE_BUILD_TYPE=Release >/dev/null
"$cmake" --build "$scratch/cmake-build" >/dev/null
"$scratch/cmake-build/consumer"
"$scratch/cmake-build/consumer_static"
# The shared consumer really uses the installed libweft (by soname, through its rpath).
ldd "$scratch/cmake-build/consumer" | grep -q "$libdir/libweft.so"

echo "== pkg-config consumer"
export PKG_CONFIG_PATH="$libdir/pkgconfig"
pkg-config --exists --print-errors "weft >= 0.1"
# shellcheck disable=SC2046
"$cc" -std=c99 -Wall -Wextra -Werror -pedantic "$consumer/consumer.c" -o "$scratch/pc-consumer" \
  $(pkg-config --cflags --libs weft) -Wl,-rpath,"$(pkg-config --variable=libdir weft)"
"$scratch/pc-consumer"
# shellcheck disable=SC2046
"$cc" -std=c99 "$consumer/consumer.c" -o "$scratch/pc-consumer-static" $(pkg-config --cflags weft) \
  "$(pkg-config --variable=libdir weft)/libweft.a" $(pkg-config --libs-only-l --static weft | sed 's/-lweft//')
"$scratch/pc-consumer-static"
echo "install test: ok"

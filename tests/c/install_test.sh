#!/bin/sh
# install_test.sh BUILD_DIR SCRATCH CONSUMER_SRC CC CMAKE
# Installs the weft build into SCRATCH/prefix (stripped: `cmake --install --strip`), then
# builds and runs a consumer against it with CMake (find_package(Weft 0.1 CONFIG), shared and
# static) and with pkg-config (weft: shared, and fully static with --static; weft-static:
# libweft.a into a dynamic program).
set -eu
build=$1 scratch=$2 consumer=$3 cc=$4 cmake=$5
rm -rf "$scratch"
prefix=$scratch/prefix
"$cmake" --install "$build" --prefix "$prefix" --strip
libdir=$(dirname "$(find "$prefix" -name 'libweft.so' | head -n 1)")
# --strip strips the libraries cargo built (no symbol table left in the shared one, no
# debug sections in either); the exported API stays (dynamic symbols).
real=$(readlink -f "$libdir/libweft.so")
if readelf -S "$real" | grep -q -e '\.symtab' -e '\.debug_'; then
  echo "install --strip left symbols or debug info in $real" >&2
  exit 1
fi
if readelf -S "$libdir/libweft.a" 2>/dev/null | grep -q '\.debug_'; then
  echo "install --strip left debug info in libweft.a" >&2
  exit 1
fi
readelf --dyn-syms "$real" | grep -q ' weft_solver_flatten$'
test -f "$prefix/share/weft/valgrind.supp" && test -f "$prefix/share/weft/tsan.supp"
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
# libweft.a into a dynamically linked program: weft-static.pc.
# shellcheck disable=SC2046
"$cc" -std=c99 "$consumer/consumer.c" -o "$scratch/pc-consumer-static" $(pkg-config --cflags --libs weft-static)
"$scratch/pc-consumer-static"
if ldd "$scratch/pc-consumer-static" | grep -q libweft; then
  echo "weft-static.pc linked the shared library" >&2
  exit 1
fi
# A fully static program: -static makes -lweft pick libweft.a, and --static adds what it
# needs (gcc_eh, the static unwinder, instead of gcc_s). glibc warns about the name-service
# functions std links in; the program does not use them.
if [ -f "$("$cc" -print-file-name=libc.a)" ]; then
  # shellcheck disable=SC2046
  "$cc" -std=c99 "$consumer/consumer.c" -o "$scratch/pc-consumer-full-static" -static \
    $(pkg-config --static --cflags --libs weft) 2>/dev/null
  "$scratch/pc-consumer-full-static"
  if readelf -l "$scratch/pc-consumer-full-static" | grep -q INTERP; then
    echo "the --static link is dynamic" >&2
    exit 1
  fi
else
  echo "no static libc (libc.a): the fully static link is not tried"
fi
echo "install test: ok"

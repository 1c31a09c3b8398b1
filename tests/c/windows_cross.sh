#!/bin/sh
# windows_cross.sh [SCRATCH]: the Windows branch of the CMake package, cross-built here.
# Builds libweft for x86_64-pc-windows-gnu through cmake/ with Debian's MinGW-w64 toolchain
# (examples/c linked statically), installs it (bin/weft.dll, lib/libweft.dll.a, lib/libweft.a,
# the CMake package and .pc files), builds tests/c/consumer against the installed package
# (shared through the import library, and static) and, when Wine is installed, runs both.
# Needs: rustup target add x86_64-pc-windows-gnu; apt-get install gcc-mingw-w64-x86-64
# g++-mingw-w64-x86-64 (optional: wine). Not part of the test command: a cold cross build of
# every dependency takes several minutes on 2 cores.
set -eu
root=$(cd "$(dirname "$0")/../.." && pwd)
scratch=${1:-$root/build-windows}
toolchain=$root/cmake/toolchains/mingw-w64-x86_64.cmake
command -v x86_64-w64-mingw32-gcc >/dev/null || { echo "windows_cross: no MinGW-w64 gcc" >&2; exit 2; }
rustup target list --installed 2>/dev/null | grep -qx x86_64-pc-windows-gnu ||
  { echo "windows_cross: rustup target add x86_64-pc-windows-gnu first" >&2; exit 2; }
cmake -S "$root/cmake" -B "$scratch/build" -DCMAKE_TOOLCHAIN_FILE="$toolchain" \
  -DWEFT_RUST_TARGET=x86_64-pc-windows-gnu -DWEFT_BUILD_TESTS=OFF >/dev/null
cmake --build "$scratch/build"
rm -rf "$scratch/prefix"
cmake --install "$scratch/build" --prefix "$scratch/prefix" --strip >/dev/null
for f in bin/weft.dll lib/libweft.dll.a lib/libweft.a lib/cmake/Weft/WeftConfig.cmake \
         lib/pkgconfig/weft.pc include/weft.h share/weft/valgrind.supp; do
  test -f "$scratch/prefix/$f" || { echo "windows_cross: $f not installed" >&2; exit 1; }
done
cmake -S "$root/tests/c/consumer" -B "$scratch/consumer" -DCMAKE_TOOLCHAIN_FILE="$toolchain" \
  -DCMAKE_PREFIX_PATH="$scratch/prefix" -DCMAKE_FIND_ROOT_PATH="$scratch/prefix" >/dev/null
cmake --build "$scratch/consumer"
x86_64-w64-mingw32-objdump -p "$scratch/consumer/consumer.exe" | grep -q "DLL Name: weft.dll"
if command -v wine >/dev/null; then
  cp "$scratch/prefix/bin/weft.dll" "$scratch/consumer/"
  wine "$scratch/consumer/consumer.exe" && wine "$scratch/consumer/consumer_static.exe"
  echo "windows_cross: built, installed, linked and ran under Wine"
else
  echo "windows_cross: built, installed and linked (no wine: not run)"
fi

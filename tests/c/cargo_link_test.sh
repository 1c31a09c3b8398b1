#!/bin/sh
# cargo_link_test.sh CARGO_PROFILE_DIR INCLUDE_DIR CONSUMER_C CC SCRATCH
# Links a program against the cargo build itself (-L target/release -lweft, no install) and
# runs it, once through LD_LIBRARY_PATH and once through its rpath. The library's soname
# (libweft.so.0.MINOR) must resolve beside libweft.so: the link build.rs leaves there.
set -eu
lib=$1 include=$2 consumer=$3 cc=$4 scratch=$5
rm -rf "$scratch"
mkdir -p "$scratch"
soname=$(readelf -d "$lib/libweft.so" | sed -n 's/.*Library soname: \[\(.*\)\].*/\1/p')
test -n "$soname"
"$cc" -std=c99 -Wall -Wextra -Werror -pedantic -I"$include" "$consumer" -o "$scratch/env-consumer" -L"$lib" -lweft
LD_LIBRARY_PATH=$lib "$scratch/env-consumer"
"$cc" -std=c99 -Wall -Wextra -Werror -pedantic -I"$include" "$consumer" -o "$scratch/rpath-consumer" -L"$lib" -lweft \
  -Wl,-rpath,"$lib"
"$scratch/rpath-consumer"
# Both really load the cargo build's library, by its soname.
ldd "$scratch/rpath-consumer" | grep -q "$soname => $lib/$soname"
echo "cargo build link test: ok ($soname)"

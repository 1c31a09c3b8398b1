#!/usr/bin/env bash
# The self-contained FreeCAD addon:
#
#   bash scripts/freecad-addon.sh OUTDIR
#
# writes OUTDIR/WeftFabric/ (Init.py, InitGui.py, weft_fabric.py + flatten_fabric_core.py,
# the weft Python package with libweft inside it, the icon and package.xml for the Addon
# Manager). Copy that folder into FreeCAD's Mod folder (FreeCAD 0.20 on Linux:
# ~/.local/share/FreeCAD/Mod/; see Help > About > Copy to clipboard, "User data"): FreeCAD
# then finds weft_fabric and libweft with no environment variable and no pip.
# Builds libweft (cargo build --release --lib) when target/release/ has none; the copy is
# stripped of debug info when `strip` is installed (45 MB -> a few MB).
set -euo pipefail
if [ $# -ne 1 ] || [ -z "$1" ]; then
    echo "usage: bash scripts/freecad-addon.sh OUTDIR   (writes OUTDIR/WeftFabric/)" >&2
    exit 2
fi
root="$(cd "$(dirname "$0")/.." && pwd)"
out="$1/WeftFabric"
case "$(uname -s)" in
    Darwin) lib=libweft.dylib ;;
    MINGW*|MSYS*|CYGWIN*) lib=weft.dll ;;
    *) lib=libweft.so ;;
esac
src="${WEFT_LIBRARY:-$root/target/release/$lib}"
if [ ! -f "$src" ]; then
    (cd "$root" && cargo build --release --lib)
    src="$root/target/release/$lib"
fi
version=$(sed -n 's/^version *= *"\([^"]*\)".*/\1/p' "$root/Cargo.toml" | head -n 1)
rm -rf "$out"
mkdir -p "$out"
cp -R "$root/bindings/freecad/WeftFabric/." "$out/"
cp "$root/bindings/freecad/flatten_fabric_core.py" "$out/"
mkdir -p "$out/weft"
cp "$root"/bindings/python/weft/*.py "$root/bindings/python/weft/py.typed" "$out/weft/"
if command -v strip >/dev/null 2>&1 && [ "$lib" = libweft.so ]; then
    strip --strip-debug -o "$out/weft/$lib" "$src"
else
    cp "$src" "$out/weft/$lib"
fi
sed -i.bak -e "s/@VERSION@/$version/" -e "s/@DATE@/$(date -u +%Y-%m-%d)/" "$out/package.xml"
rm -f "$out/package.xml.bak"
find "$out" -name __pycache__ -prune -exec rm -rf {} +
echo "freecad-addon: wrote $out (copy it into FreeCAD's Mod folder)"

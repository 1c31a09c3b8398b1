"""Build hook of the weft wheel: puts libweft inside the package (``weft/libweft.so``).

The library comes from, in order: ``WEFT_LIBRARY`` (a built library file), one already copied
into ``weft/``, or the repository this folder belongs to: ``cargo build --release --lib`` when
cargo is on PATH (a no-op when target/ is up to date), else its ``target/release`` library.
The wheel is then platform-specific (``py3-none-<platform>``: ctypes, any Python 3).
Metadata lives in pyproject.toml.
"""

import os
import shutil
import subprocess
import sys

from setuptools import setup
from setuptools.command.build_py import build_py
from setuptools.dist import Distribution

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
if sys.platform.startswith("darwin"):
    LIB = "libweft.dylib"
elif sys.platform.startswith("win"):
    LIB = "weft.dll"
else:
    LIB = "libweft.so"


def find_library():
    env = os.environ.get("WEFT_LIBRARY")
    if env:
        if not os.path.isfile(env):
            raise SystemExit(f"weft: WEFT_LIBRARY={env} is not a file")
        return env
    beside = os.path.join(HERE, "weft", LIB)
    if os.path.isfile(beside):
        return beside
    built = os.path.join(ROOT, "target", "release", LIB)
    if os.path.isfile(os.path.join(ROOT, "Cargo.toml")):
        cargo = shutil.which("cargo")
        if cargo:
            subprocess.run([cargo, "build", "--release", "--lib"], cwd=ROOT, check=True)
        if os.path.isfile(built):
            return built
    raise SystemExit(
        "weft: libweft not found: install Rust (https://rustup.rs) so cargo can build it, run "
        "`cargo build --release --lib` in the weft repository, or set WEFT_LIBRARY to a built "
        f"{LIB}"
    )


class BuildPyWithLibrary(build_py):
    def run(self):
        super().run()
        src = find_library()
        dest = os.path.join(self.build_lib, "weft", LIB)
        os.makedirs(os.path.dirname(dest), exist_ok=True)
        strip = shutil.which("strip")
        if strip and LIB.endswith(".so"):  # the release build keeps debug info (tens of MB)
            subprocess.run([strip, "--strip-debug", "-o", dest, src], check=True)
        else:
            shutil.copyfile(src, dest)


class BinaryDistribution(Distribution):
    """A wheel with a native library: tagged for this platform, not ``any``."""

    def has_ext_modules(self):
        return True


cmdclass = {"build_py": BuildPyWithLibrary}
try:
    try:
        from setuptools.command.bdist_wheel import bdist_wheel
    except ImportError:  # setuptools < 70.1: the `wheel` package's command
        from wheel.bdist_wheel import bdist_wheel

    class PlatformWheel(bdist_wheel):
        def get_tag(self):
            _, _, plat = super().get_tag()
            return "py3", "none", plat

    cmdclass["bdist_wheel"] = PlatformWheel
except ImportError:  # no wheel support at all: pip reports it
    pass

setup(cmdclass=cmdclass, distclass=BinaryDistribution)

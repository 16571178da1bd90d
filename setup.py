"""Builds the compiled module granmod._granmod with CMake for `pip install --no-build-isolation .`
(pyproject.toml holds the metadata; docs/install.md). The layer libraries are static and linked
into the module, so the installed package needs nothing of the build tree."""
import os
import pathlib
import re
import subprocess
import sys

from setuptools import Extension, setup
from setuptools.command.build_ext import build_ext

ROOT = pathlib.Path(__file__).resolve().parent


def version():
    text = (ROOT / "CMakeLists.txt").read_text()
    return re.search(r"project\(granmod VERSION ([0-9.]+)", text).group(1)


class CMakeBuild(build_ext):
    def build_extension(self, ext):
        # GRANMOD_BUILD_DIR: an already configured build folder (e.g. build/ of the release
        # preset) to build the module in; else build-python/, configured here.
        given = os.environ.get("GRANMOD_BUILD_DIR")
        build = pathlib.Path(given).resolve() if given else ROOT / "build-python"
        jobs = os.environ.get("CMAKE_BUILD_PARALLEL_LEVEL", "2")
        if not given:
            subprocess.check_call([
                "cmake", "-S", str(ROOT), "-B", str(build), "-G", "Ninja",
                "-DCMAKE_BUILD_TYPE=Release", "-DGRANMOD_BUILD_TESTS=OFF",
                "-DGRANMOD_BUILD_BENCH=OFF", "-DGRANMOD_BUILD_PYTHON=ON",
                f"-DPython_EXECUTABLE={sys.executable}"])
        subprocess.check_call(["cmake", "--build", str(build), "--target", "_granmod",
                               "--parallel", jobs])
        built = next((build / "python" / "granmod").glob("_granmod*.so"))
        target = pathlib.Path(self.get_ext_fullpath(ext.name))
        target.parent.mkdir(parents=True, exist_ok=True)
        self.copy_file(str(built), str(target))


setup(version=version(), ext_modules=[Extension("granmod._granmod", sources=[])],
      cmdclass={"build_ext": CMakeBuild})

"""The gymsim Python package's build, an in-tree PEP 517 backend (pyproject.toml names it and has
the metadata): setuptools' own backend, whose setup script is the setup() call below instead of
a setup.py at the checkout's root. The extension _gymsim is built by CMake, as the rest of gymsim,
and the shipped models go into the package.

GYMSIM_BUILD_DIR names a CMake build tree to build the extension in (an existing one is reused:
nothing is built twice); otherwise a fresh one under the build folder, without the tests.
"""
import os
import pathlib
import re
import shutil
import subprocess
import sys

from setuptools import Extension, setup
from setuptools import build_meta
from setuptools.command.build_ext import build_ext
from setuptools.command.build_py import build_py

ROOT = pathlib.Path(__file__).resolve().parent.parent  # the checkout


def version() -> str:
    """project(gymsim VERSION ...) of CMakeLists.txt: gymsim's one version."""
    text = (ROOT / "CMakeLists.txt").read_text(encoding="utf-8")
    return re.search(r"project\(gymsim VERSION ([0-9.]+)", text).group(1)


class CMakeBuild(build_ext):
    def build_extension(self, ext):
        build = pathlib.Path(os.environ.get("GYMSIM_BUILD_DIR") or
                             pathlib.Path(self.build_temp).resolve() / "cmake")
        if not (build / "CMakeCache.txt").exists():
            subprocess.check_call(["cmake", "-S", str(ROOT), "-B", str(build),
                                   "-DCMAKE_BUILD_TYPE=Release", "-DGYMSIM_BUILD_TESTS=OFF",
                                   f"-DPython_EXECUTABLE={sys.executable}"])
        subprocess.check_call(["cmake", "--build", str(build), "--target", "_gymsim",
                               "-j", str(os.cpu_count() or 1)])
        built = sorted((build / "python" / "gymsim").glob("_gymsim*.so"))
        if not built:
            raise RuntimeError(f"CMake built no _gymsim module in {build}")
        target = pathlib.Path(self.get_ext_fullpath(ext.name))
        target.parent.mkdir(parents=True, exist_ok=True)
        shutil.copyfile(built[0], target)


class BuildPy(build_py):
    """The package's Python files, and the shipped models as gymsim/models."""

    def run(self):
        super().run()
        shutil.copytree(ROOT / "models", pathlib.Path(self.build_lib) / "gymsim" / "models",
                        dirs_exist_ok=True)


class Backend(build_meta._BuildMetaBackend):
    """setuptools' backend; each hook sets sys.argv and runs the setup script, here this call"""

    def run_setup(self, setup_script="setup.py"):
        setup(version=version(),
              ext_modules=[Extension("gymsim._gymsim", sources=[])],
              cmdclass={"build_ext": CMakeBuild, "build_py": BuildPy},
              options={"build": {"build_base": "build/python-package"},
                       "egg_info": {"egg_base": "build/python-package"}})


# wheels from a checkout only: no sdist hooks (an sdist would need the whole CMake tree listed)
_BACKEND = Backend()
get_requires_for_build_wheel = _BACKEND.get_requires_for_build_wheel
prepare_metadata_for_build_wheel = _BACKEND.prepare_metadata_for_build_wheel
build_wheel = _BACKEND.build_wheel

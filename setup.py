"""Builds the compiled half of the rectatlas Python package with the project's own CMake.

The module (rectatlas/_rectatlas*.so) and the `rectatlas` command line tool, which the batch
driver runs per mesh (rectatlas/bin/rectatlas), are built in a CMake folder of their own, or, when
RECTATLAS_BUILD_DIR names an existing build folder (scripts/test.sh passes build/release), taken
from there after bringing it up to date.
"""

import os
import re
import shutil
import subprocess
import sys
from pathlib import Path

from setuptools import Extension, setup
from setuptools.command.build_ext import build_ext

ROOT = Path(__file__).resolve().parent


def project_version() -> str:
    found = re.search(r"project\(rectatlas VERSION (\S+)", (ROOT / "CMakeLists.txt").read_text())
    if not found:
        raise RuntimeError("CMakeLists.txt: no project(rectatlas VERSION ...)")
    return found.group(1)


class CMakeBuild(build_ext):
    def build_extension(self, ext: Extension) -> None:
        given = os.environ.get("RECTATLAS_BUILD_DIR")
        build_dir = Path(given).resolve() if given else Path(self.build_temp).resolve() / "cmake"
        if not (build_dir / "CMakeCache.txt").exists():
            if given:
                raise RuntimeError(f"RECTATLAS_BUILD_DIR={given} is not a CMake build folder")
            subprocess.check_call([
                "cmake", "-S", str(ROOT), "-B", str(build_dir), "-DCMAKE_BUILD_TYPE=Release",
                "-DRECTATLAS_BUILD_TESTS=OFF", "-DRECTATLAS_BUILD_BENCH=OFF",
                "-DRECTATLAS_BUILD_PYTHON=ON", f"-DPython_EXECUTABLE={sys.executable}",
            ])
        subprocess.check_call([
            "cmake", "--build", str(build_dir), "--target", "rectatlas_python", "rectatlas_cli",
            "-j", str(os.cpu_count() or 2),
        ])
        target = Path(self.get_ext_fullpath(ext.name))
        built = build_dir / "python" / "rectatlas" / target.name
        if not built.exists():
            raise RuntimeError(
                f"{built} was not built: is {build_dir} configured with this Python "
                f"({sys.executable}, {sys.version.split()[0]}) and pybind11?")
        target.parent.mkdir(parents=True, exist_ok=True)
        shutil.copy2(built, target)
        bin_dir = target.parent / "bin"
        bin_dir.mkdir(exist_ok=True)
        shutil.copy2(build_dir / "apps" / "rectatlas" / "rectatlas", bin_dir / "rectatlas")


# setuptools' own build folders go beside the CMake ones in build/, not into the source tree.
(ROOT / "build" / "setuptools").mkdir(parents=True, exist_ok=True)
setup(
    version=project_version(),
    ext_modules=[Extension("rectatlas._rectatlas", sources=[])],
    cmdclass={"build_ext": CMakeBuild},
    options={"build": {"build_base": "build/setuptools"},
             "egg_info": {"egg_base": "build/setuptools"}},
)

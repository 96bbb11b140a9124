"""Builds the extension mcnn._mcnn with the project's CMake (target mcnn_python) for `pip install .`.

Everything comes from the machine: CMake, the compiler, pybind11 and the C++ dependencies (Debian
packages, scripts/install-deps); nothing is downloaded. The CMake build folder is build/pip.
"""
import os
import pathlib
import shutil
import subprocess
import sys

from setuptools import Extension, setup
from setuptools.command.build_ext import build_ext

ROOT = pathlib.Path(__file__).resolve().parent


class CMakeBuild(build_ext):
    def build_extension(self, ext):
        build = ROOT / "build" / "pip"
        package = build / "python"
        subprocess.check_call([
            "cmake", "-S", str(ROOT), "-B", str(build), "-DCMAKE_BUILD_TYPE=Release",
            "-DMCNN_BUILD_TESTS=OFF", "-DMCNN_BUILD_BENCH=OFF", "-DMCNN_BUILD_APPS=OFF", "-DMCNN_BUILD_PYTHON=ON",
            f"-DPython_EXECUTABLE={sys.executable}", f"-DMCNN_PYTHON_DIR={package}"])
        subprocess.check_call(["cmake", "--build", str(build), "--target", "mcnn_python", "mcnn_python_stubs", "-j",
                               str(os.cpu_count() or 1)])
        built = next((package / "mcnn").glob("_mcnn*.so"))
        target = pathlib.Path(self.get_ext_fullpath(ext.name))
        target.parent.mkdir(parents=True, exist_ok=True)
        shutil.copy2(built, target)
        for stub in (package / "mcnn").glob("*.pyi"):  # generated type stubs
            shutil.copy2(stub, target.parent / stub.name)


setup(ext_modules=[Extension("mcnn._mcnn", sources=[])], cmdclass={"build_ext": CMakeBuild})

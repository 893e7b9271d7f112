"""Builds the cffi extension crw_sym._kernel (build_ext.py) with the flags of the compiler in
use, as one abi3 wheel for every CPython >= 3.10; the metadata is in pyproject.toml."""
import runpy
from pathlib import Path

from setuptools import setup
from setuptools.command.build_ext import build_ext

KERNEL = runpy.run_path(str(Path(__file__).resolve().parent / "build_ext.py"))


class BuildKernel(build_ext):
    """build_ext with build_ext.py's COMPILER_OPTIONS for the compiler setuptools chose."""

    def build_extensions(self):
        options = KERNEL["COMPILER_OPTIONS"][self.compiler.compiler_type]
        for ext in self.extensions:
            ext.extra_compile_args = options["extra_compile_args"]
            ext.libraries = options["libraries"]
            ext.extra_link_args = options["extra_link_args"]
        super().build_extensions()


setup(cffi_modules=["build_ext.py:ffibuilder"], cmdclass={"build_ext": BuildKernel},
      # cffi's extension uses the limited API only: tag the wheel abi3 from CPython 3.10 on.
      options={"bdist_wheel": {"py_limited_api": "cp310"}})

"""Builds the cffi extension crw_sym._kernel (see build_ext.py); metadata is in pyproject.toml."""
from setuptools import setup

setup(cffi_modules=["build_ext.py:ffibuilder"])

"""Sphinx configuration of the crw-sym documentation site (`make docs`).

numpydoc renders the docstrings of the API reference (autosummary, one page a name of
``crw_sym.__all__``); sphinx-gallery runs the scripts of examples/ at build time and
shows their output and figures; myst-parser reads the markdown documents of docs/.
The build treats every warning as an error (``-W``).
"""
import re
import tempfile

import crw_sym

project = "crw-sym"
author = "the crw-sym authors"
copyright = f"{author}, BSD-3-Clause"
release = version = crw_sym.__version__
extensions = ["sphinx.ext.autodoc", "sphinx.ext.autosummary", "sphinx.ext.mathjax",
              "numpydoc", "myst_parser", "sphinx_gallery.gen_gallery"]
source_suffix = {".rst": "restructuredtext", ".md": "markdown"}
exclude_patterns = ["_build", "auto_examples/*.ipynb", "auto_examples/*.py",
                    "auto_examples/*.zip", "auto_examples/*.json", "auto_examples/*.md5"]
autosummary_generate = True
templates_path = ["_templates"]
numpydoc_show_class_members = False
#: The signatures without type hints: the docstrings give each type with its unit.
autodoc_typehints = "none"
numpydoc_class_members_toctree = False
html_theme = "alabaster"
html_title = f"crw-sym {release}"

#: The examples write their files into a folder given as their first argument.
_OUT = tempfile.mkdtemp(prefix="crw-sym-gallery-")


def _argv(gallery_conf, script_vars):
    return [_OUT]


sphinx_gallery_conf = {
    "examples_dirs": "../examples",
    "gallery_dirs": "auto_examples",
    "filename_pattern": r"(run_and_figure|gait_and_floquet|sweep_to_dataframe)\.py",
    "ignore_pattern": r"(basin|continuation|design)\.py",
    "reset_argv": _argv,
    "doc_module": ("crw_sym",),
    "backreferences_dir": "generated/backreferences",
    "download_all_examples": False,
    "remove_config_comments": True,
}

#: The gallery's argv function cannot be pickled into the environment's cache; the
#: environment is rebuilt whenever the configuration changes, so nothing is lost.
suppress_warnings = ["config.cache"]


def _absolute_values(app, what, name, obj, options, lines):
    """The docstrings write |x| for an absolute value, as plain text does; in
    reStructuredText that is a substitution, so escape it."""
    lines[:] = [re.sub(r"(?<![\\`])\|([^|\s`][^|`]*?)\|", r"\\|\1\\|", line) for line in lines]


def setup(app):
    app.connect("autodoc-process-docstring", _absolute_values, priority=100)

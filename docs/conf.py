"""Sphinx configuration of the thermobearing documentation.

Build with ``bash docs/build.sh`` (it runs ``docs/generate.py`` first, then
``sphinx-build -W --keep-going -b html docs docs/_build/html``).
"""
from __future__ import annotations

import os
import sys
from importlib.metadata import version as _version

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "src"))

project = "thermobearing"
author = "thermobearing contributors"
copyright = "2026, thermobearing contributors"
release = _version("thermobearing")
version = ".".join(release.split(".")[:2])

extensions = [
    "sphinx.ext.autodoc",
    "sphinx.ext.mathjax",
    "sphinx.ext.viewcode",
    "numpydoc",
]

# numpydoc: no autosummary member tables (autodoc lists the members itself), no xref guessing.
numpydoc_show_class_members = False
numpydoc_class_members_toctree = False
numpydoc_xref_param_type = False
numpydoc_validation_checks: set[str] = set()

autodoc_default_options = {
    "members": True,
    "undoc-members": False,
    "show-inheritance": True,
    "member-order": "bysource",
}
autodoc_typehints = "none"          # the numpydoc "Parameters" sections carry the types and units
autodoc_mock_imports: list[str] = []

templates_path: list[str] = []
exclude_patterns = ["_build", "_generated/*.json"]
# _generated/*.rst are included from other pages, never stand-alone documents
exclude_patterns += ["_generated/*.rst"]
source_suffix = {".rst": "restructuredtext"}
root_doc = "index"
language = "en"
nitpicky = False
suppress_warnings: list[str] = []

html_theme = "alabaster"
html_title = f"thermobearing {release}"
html_static_path: list[str] = []
html_theme_options = {"description": "Full-ceramic ball bearings with temperature-related fit clearance",
                      "fixed_sidebar": True}

# MathJax is loaded by the reader's browser; the build itself needs no network.
mathjax3_config = {"tex": {"macros": {"d": r"\mathrm{d}"}}}

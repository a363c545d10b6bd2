"""Sphinx configuration of freewing's API reference, built from the docstrings.

Build (warnings are errors, as in CI): ``python -m sphinx -W --keep-going -b html docs/api
docs/api/_build``.
"""

import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "src"))

import freewing  # noqa: E402

project = "freewing"
author = "the freewing developers"
release = version = freewing.__version__
extensions = ["sphinx.ext.autodoc", "sphinx.ext.napoleon"]
autodoc_default_options = {"members": True, "undoc-members": False, "show-inheritance": False}
autodoc_member_order = "bysource"
autodoc_typehints = "none"  # the docstrings say units and shapes; signatures stay short
napoleon_numpy_docstring = True
napoleon_google_docstring = False
exclude_patterns = ["_build"]
html_theme = "alabaster"
html_static_path = []
nitpicky = False
suppress_warnings = []

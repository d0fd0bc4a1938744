"""Sphinx configuration of the documentation site (``make docs``; the pages are the Markdown files beside this one,
the API reference is read from the package's numpydoc docstrings)."""

import re
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "src"))

project = "squeal-delay"
author = "The squeal-delay developers"
copyright = "2026, The squeal-delay developers"  # noqa: A001 - Sphinx's name
extensions = ["myst_parser", "sphinx.ext.autodoc", "sphinx.ext.napoleon"]
source_suffix = {".md": "markdown"}
root_doc = "index"
exclude_patterns = ["_build"]
myst_heading_anchors = 3
html_theme = "alabaster"
html_theme_options = {"nosidebar": False, "page_width": "1100px"}
html_last_updated_fmt = None  # no dates in the pages: two builds give the same site
html_show_sourcelink = False
napoleon_numpy_docstring = True
napoleon_google_docstring = False
autodoc_default_options = {"members": True, "member-order": "bysource"}
autodoc_typehints = "description"
autodoc_mock_imports = []
nitpicky = False

# The docstrings are written for people reading the code: |x| is an absolute value, *args a name, not reST
# substitutions or emphasis. Escape them before reST reads the text.
_ESCAPES = [(re.compile(r"(?<!\\)\|"), r"\\|"), (re.compile(r"(?<![\\`\w])\*(?=\w)"), r"\\*")]


def _escape(app, what, name, obj, options, lines):
    for i, line in enumerate(lines):
        if line.lstrip().startswith((".. ", ":")):
            continue
        for pattern, repl in _ESCAPES:
            line = pattern.sub(repl, line)
        lines[i] = line


def setup(app):
    app.connect("autodoc-process-docstring", _escape)

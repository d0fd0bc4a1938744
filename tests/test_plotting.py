"""The figures' module draws result data only: it imports no science module of the library."""

import ast
from pathlib import Path

import squeal_delay.plotting as plotting

SCIENCE = {"stability", "maps", "sensitivity", "simulations", "simulate", "timefreq", "spectrum", "modesheet", "model"}


def test_plotting_imports_no_science_module():
    tree = ast.parse(Path(plotting.__file__).read_text())
    imported = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.ImportFrom) and node.module and node.module.startswith("squeal_delay"):
            imported.add(node.module.split(".")[-1])
        elif isinstance(node, ast.Import):
            imported |= {a.name.split(".")[-1] for a in node.names if a.name.startswith("squeal_delay")}
    assert imported <= {"io"}, imported & SCIENCE

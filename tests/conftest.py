"""Shared by every test: the helpers beside this file (strategies, method_of_steps, golden_check, report_browser)
are importable from the subfolders, which mirror the package (tests/<subpackage>/test_<module>.py).

Tests marked ``slow`` (``@pytest.mark.slow``: more than about a second each; or every test of a module in
``SLOW_MODULES``, which start Snakemake or the command line as a process, build the package or drive a browser)
are left out of ``make test-fast``; ``make test`` runs all.
"""

import sys
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).resolve().parent))

#: Modules whose every test is slow.
SLOW_MODULES = {
    "test_workflow",
    "test_hostile_input",
    "test_package",
    "test_report_browser",
    "test_slurm",
    "test_cli",
    "test_noise_cli",
    "test_coupled_simulate_cli",
    "test_coupled_cli",
    "test_coupled_orbit_cli",
    "test_j2521",
}


def pytest_collection_modifyitems(config, items):
    for item in items:
        if item.path.stem in SLOW_MODULES:
            item.add_marker(pytest.mark.slow)

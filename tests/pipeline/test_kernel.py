"""The notebooks' kernel in a warm worker (squeal_delay.pipeline.kernel): papermill runs a notebook in it as in
ipykernel's own kernel, with the parameters injected, and the same notebook results either way."""

import sys

import nbformat
import pytest
from nbformat.v4 import new_code_cell, new_notebook

from squeal_delay.pipeline.notebooks import execute_notebook

pytestmark = pytest.mark.skipif(not sys.platform.startswith("linux"), reason="warm workers are Linux-only")


@pytest.fixture
def notebook(tmp_path):
    path = tmp_path / "probe.ipynb"
    nb = new_notebook(metadata={"kernelspec": {"name": "python3", "display_name": "Python 3", "language": "python"}})
    nb.cells = [
        new_code_cell("factor = 2", metadata={"tags": ["parameters"]}),
        new_code_cell("import squeal_delay.pipeline.warm as warm\nprint(factor * 21)\nprint('warm:', warm._in_worker)"),
        new_code_cell("import numpy as np\nnp.arange(4) * factor"),
    ]
    nbformat.write(nb, path)
    return path


def outputs(path):
    nb = nbformat.read(path, as_version=4)
    return [[{k: v for k, v in o.items()} for o in c.get("outputs", [])] for c in nb.cells]


def test_a_notebook_runs_in_a_warm_kernel_as_in_ipykernels_own(notebook, tmp_path, monkeypatch):
    warm = execute_notebook(notebook, tmp_path / "warm.ipynb", {"factor": 3})
    monkeypatch.setenv("SQUEAL_DELAY_WARM", "0")
    cold = execute_notebook(notebook, tmp_path / "cold.ipynb", {"factor": 3})
    got_warm, got_cold = outputs(warm), outputs(cold)
    assert got_warm[2][0]["text"] == "63\nwarm: True\n"
    assert got_cold[2][0]["text"] == "63\nwarm: False\n"
    assert got_warm[3] == got_cold[3]
    assert got_warm[3][0]["data"]["text/plain"] == "array([0, 3, 6, 9])"
    # apart from the one line that says where the kernel ran, the two notebooks are the same, byte for byte
    assert warm.read_text().replace("warm: True", "warm: False") == cold.read_text()


@pytest.mark.parametrize(
    ("argv", "module"),
    [
        (["python", "-m", "ipykernel_launcher", "-f", "{connection_file}"], "squeal_delay.pipeline.kernel"),
        (["/usr/bin/python3", "-m", "ipykernel_launcher", "-f", "{connection_file}"], "ipykernel_launcher"),
        (["python", "-m", "other_kernel", "-f", "{connection_file}"], "other_kernel"),
    ],
)
def test_only_this_interpreters_ipykernel_is_started_warm(argv, module):
    from jupyter_client.kernelspec import KernelSpec

    from squeal_delay.pipeline.kernel import warm_kernel_manager

    km = warm_kernel_manager()(kernel_name="python3")
    km._kernel_spec = KernelSpec(argv=argv, display_name="Python 3", language="python")
    cmd = km.format_kernel_cmd()
    assert cmd[1:3] == ["-m", module]
    assert cmd[0] == (sys.executable if argv[0] == "python" else argv[0])

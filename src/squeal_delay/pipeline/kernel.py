"""The notebooks' Jupyter kernel, started in a warm worker (:mod:`squeal_delay.pipeline.warm`).

Papermill starts a kernel for each notebook it runs: a fresh interpreter that imports IPython, ZeroMQ and
ipykernel, and then whatever the notebook's cells import (Matplotlib, pandas, the library). This module is
ipykernel's own kernel (``python -m ipykernel_launcher``) behind :func:`~squeal_delay.pipeline.warm.hand_over`:
run as ``python -m squeal_delay.pipeline.kernel -f <connection file>``, its kernel is a forked child of a warm
worker that has made those imports already. :func:`warm_kernel_manager` is the kernel manager that starts it;
:func:`squeal_delay.pipeline.notebooks.execute_notebook` hands it to papermill.

Jupyter tells a kernel its parent's process id (``JPY_PARENT_PID``) so that the kernel ends when its parent does;
a warm worker's child has the worker as its parent, so the child ends with the kernel's own process instead (the
warm worker's watch of the connection), and the kernel is told it has no parent to watch.
"""

from __future__ import annotations

import functools
import sys

__all__ = ["warm_kernel_manager"]


@functools.cache
def warm_kernel_manager() -> type:
    """The kernel manager (a jupyter_client ``AsyncKernelManager``) whose ``python3`` kernel this module starts;
    jupyter_client is imported when it is first asked for."""
    from jupyter_client.manager import AsyncKernelManager

    class WarmKernelManager(AsyncKernelManager):
        """ipykernel's ``python3`` kernel, started through this module (a warm worker's child)."""

        def format_kernel_cmd(self, extra_arguments=None):
            cmd = super().format_kernel_cmd(extra_arguments)
            # ipykernel's kernel of this interpreter (jupyter_client writes it for "python"), not another's
            if cmd[:3] == [sys.executable, "-m", "ipykernel_launcher"]:
                cmd = [cmd[0], "-m", "squeal_delay.pipeline.kernel", *cmd[3:]]
            return cmd

    return WarmKernelManager


def main() -> None:
    """Run ipykernel's kernel application, as ``python -m ipykernel_launcher`` does."""
    import os
    from pathlib import Path

    if sys.path and (sys.path[0] == "" or Path(sys.path[0]) == Path.cwd()):  # as ipykernel_launcher does
        del sys.path[0]
    os.environ["JPY_PARENT_PID"] = "1"  # no parent to poll (ipykernel polls none for 1); see the module's text
    from ipykernel import kernelapp

    kernelapp.launch_new_instance()


if __name__ == "__main__":
    from squeal_delay.pipeline.warm import hand_over

    hand_over()
    main()

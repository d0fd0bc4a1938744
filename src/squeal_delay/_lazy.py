"""A module stand-in that imports the module (and the named submodules) on its first attribute access."""

from __future__ import annotations

import importlib


class lazy_module:  # noqa: N801 - used like a module name
    """``lazy_module("scipy", submodules=("linalg",))`` behaves as ``import scipy.linalg`` once first used."""

    def __init__(self, name: str, submodules: tuple[str, ...] = ()):
        self._name = name
        self._submodules = submodules
        self._module = None

    def __getattr__(self, attr):
        if self._module is None:
            for sub in self._submodules:
                importlib.import_module(f"{self._name}.{sub}")
            self._module = importlib.import_module(self._name)
        return getattr(self._module, attr)

"""The JSON schemas (YAML) of the config and of the mode and recording sheets: the only source of defaults.

:func:`load_schema` reads one; the files beside this module are the schemas themselves.
"""

from __future__ import annotations

import copy
from functools import cache
from pathlib import Path

import yaml

__all__ = ["SCHEMA_DIR", "load_schema"]

#: The folder of the schema files.
SCHEMA_DIR = Path(__file__).resolve().parent


@cache
def _parsed_schema(name: str) -> dict:
    loader = getattr(yaml, "CSafeLoader", yaml.SafeLoader)  # libyaml's, where present: ten times faster
    return yaml.load((SCHEMA_DIR / f"{name}.schema.yaml").read_text(encoding="utf-8"), Loader=loader)


def load_schema(name: str = "config") -> dict:
    """The JSON schema ``schemas/<name>.schema.yaml`` (a fresh copy); ``name`` is config, modes or recordings."""
    return copy.deepcopy(_parsed_schema(name))

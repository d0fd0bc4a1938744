"""YAML files read strictly (config files, model files): what YAML would silently get wrong is refused, naming the
key and the line.

YAML (the 1.1 rules PyYAML and Snakemake follow) keeps the last of two equal keys of a mapping without a word, and
reads a zero-padded number as octal (``01500`` is 832, ``0800`` is 800). :func:`read_config_file` refuses both,
naming the key's dotted path and the lines, before the values are used; it also refuses a file that is not a
regular file, not UTF-8, or does not hold a mapping, naming the file.
"""

from __future__ import annotations

import re
import stat
from pathlib import Path

import yaml

from squeal_delay.errors import ConfigError

__all__ = ["MAX_CONFIG_BYTES", "check_config_text", "read_config_file"]

#: The largest config file read (a config of every key is about 5 kB).
MAX_CONFIG_BYTES = 1_000_000

#: libyaml's loader where PyYAML has it (twenty times faster than the pure-Python one on a config file), the same
#: nodes, lines and values; its plain scalars have style '' where the pure-Python parser gives None.
_LOADER = getattr(yaml, "CSafeLoader", yaml.SafeLoader)

_LEADING_ZERO = re.compile(r"^[-+]?0[0-9_]+$")  # 01500, 0700, -007 (YAML 1.1 octal, or decimal if it has an 8 or 9)

#: YAML 1.1's base-60 numbers: 15:00 is 900, 1:30.5 is 90.5 (what a clock or a ratio written by hand looks like).
_SEXAGESIMAL = re.compile(r"^[-+]?[0-9][0-9_]*(:[0-5]?[0-9])+(\.[0-9_]*)?$")


def _walk(node, path: tuple, problems: list, seen_nodes: set, noun: str = "config key") -> None:
    if id(node) in seen_nodes:  # an alias: its node is walked once (a "billion laughs" file is 10 nodes, not 9^10)
        return
    seen_nodes.add(id(node))
    if isinstance(node, yaml.MappingNode):
        seen: dict = {}
        for key, value in node.value:
            name = key.value if isinstance(key, yaml.ScalarNode) else "?"
            line = key.start_mark.line + 1
            dotted = ".".join((*path, str(name)))
            if name in seen:
                problems.append(
                    f"{noun} '{dotted}' is given twice, on lines {seen[name]} and {line}: YAML would keep the "
                    "second and drop the first without a word; give it once"
                )
            else:
                seen[name] = line
            _walk(value, (*path, str(name)), problems, seen_nodes, noun)
    elif isinstance(node, yaml.SequenceNode):
        for index, item in enumerate(node.value):
            _walk(item, (*path[:-1], f"{path[-1] if path else ''}[{index}]"), problems, seen_nodes, noun)
    elif isinstance(node, yaml.ScalarNode) and not node.style and _SEXAGESIMAL.match(node.value):
        problems.append(
            f"{noun} '{'.'.join(path)}' = {node.value} (line {node.start_mark.line + 1}) is a base-60 number "
            f"to YAML 1.1 ({node.value} would be read as {yaml.safe_load(node.value)!r}); write the number itself"
        )
    elif isinstance(node, yaml.ScalarNode) and not node.style and _LEADING_ZERO.match(node.value):
        dotted = ".".join(path)
        problems.append(
            f"{noun} '{dotted}' = {node.value} (line {node.start_mark.line + 1}) has a leading zero, which YAML "
            f"may read as an octal number (01500 is 832); write it without the zero "
            f"({node.value.lstrip('+-').lstrip('0') or '0'})"
        )


def check_config_text(text: str, name: str, kind: str = "config") -> dict:
    """The mapping a config file's ``text`` holds, refusing duplicate keys and zero-padded numbers.

    Parameters
    ----------
    text : str
        The file's content.
    name : str
        The file's name, for the messages.
    kind : str
        What the file is, for the messages: ``"config"`` (a config file of config keys) or ``"model"`` (a model
        file of keys, :mod:`squeal_delay.model.files`).

    Returns
    -------
    dict
        The config keys (an empty file, or one of comments only, is an empty mapping).

    Raises
    ------
    squeal_delay.errors.ConfigError
        Naming the file, and the key and lines where there are some.
    """
    loader = _LOADER(text)  # parsed once: the nodes are checked, then made into values
    try:
        try:
            node = loader.get_single_node()
        except yaml.YAMLError as err:
            raise ConfigError("", f"{name}: not valid YAML ({err})".replace("\n", " ")) from None
        if node is None:
            return {}
        key = "config key" if kind == "config" else "key"
        problems: list = []
        _walk(node, (), problems, set(), key)
        if problems:
            raise ConfigError("", f"{name}: " + "; ".join(problems[:5]))
        try:
            data = loader.construct_document(node)
        except yaml.YAMLError as err:
            raise ConfigError("", f"{name}: not valid YAML ({err})".replace("\n", " ")) from None
        except ValueError as err:  # a date YAML reads as one that does not exist: 2001-02-30
            raise ConfigError("", f"{name}: a value YAML cannot read ({err}); quote it to give it as text") from None
    finally:
        loader.dispose()
    if not isinstance(data, dict):
        held = "null" if data is None else f"{type(data).__name__} {data!r:.40}"
        raise ConfigError("", f"{name}: a {kind} file holds a mapping of {key}s; this one holds {held}")
    return data


def read_config_file(path, kind: str = "config") -> dict:
    """The config keys of the file at ``path``, read strictly (see :func:`check_config_text`; ``kind`` as there)."""
    path = Path(path)
    try:
        info = path.stat()
    except FileNotFoundError:
        raise ConfigError("", f"{path}: no such file") from None
    except OSError as err:
        raise ConfigError("", f"{path}: cannot be read ({err.strerror})") from None
    if not stat.S_ISREG(info.st_mode):
        raise ConfigError("", f"{path}: not a regular file (a folder, a device or a pipe); give a YAML file")
    if info.st_size > MAX_CONFIG_BYTES:
        raise ConfigError(
            "", f"{path}: {info.st_size} bytes, more than a {kind} file holds (at most {MAX_CONFIG_BYTES})"
        )
    try:
        text = path.read_bytes().decode("utf-8")
    except UnicodeDecodeError as err:
        raise ConfigError("", f"{path}: not UTF-8 text (byte {err.start})") from None
    return check_config_text(text, str(path), kind)

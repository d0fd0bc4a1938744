"""The command line's reference page, generated from the parser: ``squeal-delay --help`` and every subcommand's
``--help``, as the command prints them at a fixed width of :data:`WIDTH` columns.

``python -m squeal_delay.cli.reference docs/command-line.md`` rewrites the page's reference below its
:data:`REFERENCE_MARK`; a test keeps the page equal to what the parser prints.
"""

from __future__ import annotations

import os
import sys
from pathlib import Path

from squeal_delay.cli.parser import build_parser
from squeal_delay.io import write_text

__all__ = ["WIDTH", "REFERENCE_MARK", "help_texts", "reference", "write_reference"]

#: The width the help is formatted at (argparse reads it from ``COLUMNS``).
WIDTH = 100

#: The line below which the page is generated.
REFERENCE_MARK = "<!-- The reference below is generated from the parser: python -m squeal_delay.cli.reference -->"


def help_texts(width: int = WIDTH) -> dict[str, str]:
    """``--help`` of the command (key ``""``) and of each subcommand, in the parser's order, at ``width``."""
    saved = os.environ.get("COLUMNS")
    os.environ["COLUMNS"] = str(width)
    try:
        parser = build_parser()
        texts = {"": parser.format_help()}
        texts.update({name: sub.format_help() for name, sub in parser._subcommands.items()})
    finally:
        if saved is None:
            os.environ.pop("COLUMNS", None)
        else:
            os.environ["COLUMNS"] = saved
    return texts


def reference(width: int = WIDTH) -> str:
    """The reference section: one heading and one ``text`` block per command."""
    out = ["## Reference\n"]
    for name, text in help_texts(width).items():
        out.append(f"\n### `squeal-delay{' ' + name if name else ''}`\n\n```text\n{text.rstrip()}\n```\n")
    return "".join(out)


def write_reference(path) -> Path:
    """Rewrite everything below :data:`REFERENCE_MARK` in ``path`` (appending the mark if it has none)."""
    path = Path(path)
    text = path.read_text(encoding="utf-8")
    head = text.split(REFERENCE_MARK, 1)[0].rstrip("\n")
    return write_text(path, f"{head}\n\n{REFERENCE_MARK}\n\n{reference()}")


if __name__ == "__main__":  # python -m squeal_delay.cli.reference docs/command-line.md
    write_reference(sys.argv[1])

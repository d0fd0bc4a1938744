"""The command line's documentation page equals what the command prints for --help."""

import os
import subprocess
import sys
from pathlib import Path

import pytest

from squeal_delay.cli.reference import REFERENCE_MARK, WIDTH, reference

ROOT = Path(__file__).resolve().parents[2]
PAGE = ROOT / "docs" / "command-line.md"


def test_the_page_holds_the_current_reference():
    text = PAGE.read_text(encoding="utf-8")
    assert REFERENCE_MARK in text
    generated = text.split(REFERENCE_MARK, 1)[1].strip("\n") + "\n"
    assert generated == reference(), "out of date: run python -m squeal_delay.cli.reference docs/command-line.md"


@pytest.mark.slow
def test_each_block_of_the_page_is_what_the_real_command_prints():
    """The page's blocks against the installed command's own --help, run as a user runs it."""
    text = PAGE.read_text(encoding="utf-8").split(REFERENCE_MARK, 1)[1]
    blocks = [b.split("```", 1)[0] for b in text.split("```text\n")[1:]]
    commands = [[]] + [
        [line.split("`squeal-delay ", 1)[1].rstrip("`")]
        for line in text.splitlines()
        if line.startswith("### `squeal-delay ")
    ]
    assert len(blocks) == len(commands) > 10
    exe = Path(sys.executable).parent / "squeal-delay"
    env = dict(os.environ, COLUMNS=str(WIDTH))
    for command, block in zip(commands, blocks, strict=True):
        out = subprocess.run([exe, *command, "--help"], capture_output=True, text=True, env=env, check=True).stdout
        assert out.rstrip() == block.rstrip(), command

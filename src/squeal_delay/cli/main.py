"""The ``squeal-delay`` command: parse, run the subcommand's handler, and turn a user's mistake (an
:class:`squeal_delay.errors.InputError`) into one line on stderr with exit status 2. Any other exception is a
programming error, and shows its traceback.
"""

from __future__ import annotations

import sys

from squeal_delay.cli.options import readable
from squeal_delay.cli.parser import (
    build_parser,
    normalized_argv,
    option_table,
    unit_slip_warnings,
    unknown_option_message,
)
from squeal_delay.errors import InputError

__all__ = ["main"]


def _stop_on_sigterm() -> None:
    """Turn SIGTERM into an exception, so that a killed command removes its temporary files (as Ctrl-C does)."""
    import signal

    def handler(signum, frame):
        raise KeyboardInterrupt(f"signal {signum}")

    if hasattr(signal, "SIGTERM"):
        signal.signal(signal.SIGTERM, handler)


def _use_the_system_allocator_for_arrow() -> None:
    """Let pyarrow (Parquet, large CSV) allocate with malloc, unless the user chose otherwise.

    Its default allocator reserves about 1 GB of address space on first use. Memory it is not, but an
    address-space limit counts it (``ulimit -v``, and clusters that cap virtual memory), so a job under a 2 GB
    cap would have 1 GB left for its data. The command is a process of its own, so this choice is its to make;
    the library leaves it alone.
    """
    import os

    os.environ.setdefault("ARROW_DEFAULT_MEMORY_POOL", "system")


def main(argv=None) -> int:
    _stop_on_sigterm()
    _use_the_system_allocator_for_arrow()
    parser = build_parser()
    argv = sys.argv[1:] if argv is None else list(argv)
    argv = normalized_argv(argv, option_table(parser))
    command = next((a for a in argv if a in parser._subcommands), None)
    if command is not None:  # an unknown option first: its suggestion helps more than "required: ..." would
        known = option_table(parser._subcommands[command])
        for token in argv[argv.index(command) + 1 :]:
            if token == "--":
                break
            if token.startswith("--") and token.partition("=")[0] not in known:
                flags = [f for f in known if f.startswith("--")]
                parser.exit(2, f"{parser.prog} {command}: error: {readable(unknown_option_message(token, flags))}\n")
    args = parser.parse_args(argv)
    for warning in unit_slip_warnings(args):
        print(f"{parser.prog} {args.command}: warning: {warning}", file=sys.stderr)
    try:
        text = args.handler(args)
    except InputError as err:  # a user's mistake found after parsing; any other error is a bug: a traceback
        parser.exit(2, f"{parser.prog} {args.command}: error: {readable(str(err))}\n")
    except KeyboardInterrupt:
        parser.exit(130, f"{parser.prog} {args.command}: interrupted; nothing was written\n")
    except OSError as err:  # the output could not be written (disk full, permissions)
        parser.exit(2, f"{parser.prog} {args.command}: error: {err.strerror or err}: {err.filename or ''}\n")
    sys.stdout.write(text)
    return 0


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())

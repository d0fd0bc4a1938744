"""Progress messages that also say how far the work is.

The library's long computations take a ``progress`` callable and call it with a :class:`Step`: a ``str`` (so
``print`` or a log line takes it as it is) that carries ``done`` and ``total`` in the work's own unit, for a
progress bar (the command line draws one with tqdm when it runs in a terminal).
"""

from __future__ import annotations

__all__ = ["Step"]


class Step(str):
    """A progress message; ``done`` of ``total`` (None when not known), in the unit the caller documents."""

    done: float | None
    total: float | None

    def __new__(cls, text: str, done: float | None = None, total: float | None = None) -> Step:
        step = super().__new__(cls, text)
        step.done = done
        step.total = total
        return step

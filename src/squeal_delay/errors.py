"""The project's exceptions, all in one place.

:class:`InputError` is a user's mistake: a value the user gave (a config key, a sheet cell, a file, a command-line
option, a function argument) that is not allowed. It carries the ``parameter`` to blame, by the name the library
knows it by, and what is ``allowed``; the command line maps the parameter to its option (``delay_s`` ->
``--delay-s``) and exits with status 2, and the workflow names the config key. Its kinds say where the value came
from. Any other exception is a programming error or a limit of a method, and is never reported as the user's.

Each class derives from :class:`ValueError`, so that callers written against ``ValueError`` keep working.
"""

from __future__ import annotations

__all__ = [
    "InputError",
    "ConfigError",
    "ModeSheetError",
    "ModelSheetError",
    "RecordingSheetError",
    "SignalError",
    "UsageError",
    "OrbitSolveError",
]


class InputError(ValueError):
    """A value a user gave that is not allowed.

    Parameters
    ----------
    message:
        What is wrong, naming the value (and the file, where there is one).
    parameter:
        The parameter to blame, by the library's name for it (a config key, a sheet column, a function argument
        such as ``delay_s``), or None where the whole input is at fault.
    allowed:
        What is allowed instead (a range, the choices), or None where the message says it.
    """

    def __init__(self, message: str, *, parameter: str | None = None, allowed: str | None = None):
        super().__init__(message)
        self.parameter = parameter
        self.allowed = allowed


class ConfigError(InputError):
    """A configuration value that is not allowed; ``key`` (also ``parameter``) is its dotted path."""

    def __init__(self, key: str, message: str):
        self.key = key
        text = f"config key '{key}'{message if message.startswith(' = ') else ': ' + message}" if key else message
        super().__init__(text, parameter=key or None)


class ModeSheetError(InputError):
    """A mode sheet that cannot be used; the message names the file, the row and the column."""


class ModelSheetError(InputError):
    """A models sheet (coupled models) that cannot be used; the message names the file, the row and the column."""


class RecordingSheetError(InputError):
    """A recording sheet that cannot be used; the message names the file, the row and the column."""


class SignalError(InputError):
    """A signal file that cannot be analysed; the message names the file and the problem, ``option`` the
    command-line option to blame where there is one (else None: the file itself)."""

    def __init__(self, message: str, option: str | None = None):
        super().__init__(message, parameter=option)
        self.option = option


class UsageError(InputError):
    """A user's mistake on the command line, found after parsing: the ``option`` and what is wrong with it."""

    def __init__(self, option: str, message: str):
        super().__init__(f"argument {option}: {message}", parameter=option)
        self.option = option


class OrbitSolveError(ValueError):
    """Newton's method did not converge to an orbit from the given start (a limit of the method, not a user's
    mistake)."""

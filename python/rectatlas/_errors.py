"""The exceptions of rectatlas, one per exit code of the ``rectatlas`` command line tool."""


class Error(RuntimeError):
    """Base of every rectatlas exception (CLI exit code 1 when nothing more specific fits)."""

    exit_code = 1


class UsageError(Error, ValueError):
    """An invalid argument or option: a wrong array shape, dtype or layout, an option out of
    range (CLI exit code 2)."""

    exit_code = 2


class InputError(Error, ValueError):
    """The mesh or file is unreadable or invalid: no faces, a coordinate that is not finite, a
    vertex index out of range, a truncated file (CLI exit code 3). The message names the file
    and line, or the element, as the CLI's does."""

    exit_code = 3


class MethodError(Error):
    """The input is valid but the method failed on it (CLI exit code 4)."""

    exit_code = 4

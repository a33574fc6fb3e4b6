"""Errors a user can cause. The CLI prints them as one line and exits with status 2."""


class HomError(Exception):
    """Base of every user-facing error: the message is one line naming the field and range."""


class ParameterError(HomError, ValueError):
    """An impossible or out-of-range parameter."""


class ConfigError(HomError, ValueError):
    """A config file that cannot be read, parsed or validated."""


class DatasetError(HomError, ValueError):
    """A netCDF file that is unreadable, corrupt or not a hom sweep."""


class StorageError(HomError, OSError):
    """An output that cannot be written (full disk, vanished folder); finished parts are kept."""


def error_lines(prog: str, exc: Exception) -> str:
    """What a command prints for an error: one line per mistake, each naming the command."""
    return "".join(f"{prog}: error: {line}\n" for line in (str(exc).splitlines() or [""]))

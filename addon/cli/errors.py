"""The CLI's one error type and its one error line (plain Python, no bpy)."""

from .. import names

__all__ = ["CliError", "error_line", "LINE"]

LINE = 200                 # the most characters an error line has


class CliError(Exception):
    """A refusal or failure the user caused or can fix: printed as one line, exit 1 (2 for a bad command line)."""


def error_line(command, message):
    """The one line a failed command ends with: at most :data:`LINE` characters."""
    return names.shorten(f"qflight {command}: error: {message}", LINE)

"""The CLI's one error type and its one error line (plain Python, no bpy)."""

from .. import names

__all__ = ["CliError", "error_line", "LINE", "MESSAGE", "COMMANDS"]

LINE = 200                 # the most characters an error line has
COMMANDS = ("samples", "bake", "compare", "render", "report", "fix-flips", "demo", "export-gltf", "check-gltf")
# The most characters of a message: what the longest "qflight COMMAND: error: " leaves of LINE,
# so a message built to fit (a list cut with "and N more") is never cut again by error_line.
MESSAGE = LINE - max(len(f"qflight {c}: error: ") for c in COMMANDS)


class CliError(Exception):
    """A refusal or failure the user caused or can fix: printed as one line, exit 1 (2 for a bad command line)."""


def error_line(command, message):
    """The one line a failed command ends with: at most :data:`LINE` characters."""
    return names.shorten(f"qflight {command}: error: {message}", LINE)

"""The CLI's one error type (plain Python, no bpy)."""

__all__ = ["CliError"]


class CliError(Exception):
    """A refusal or failure the user caused or can fix: printed as one line, exit 1 (2 for a bad command line)."""

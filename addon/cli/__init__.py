"""Quaternion Flight from the command line, in Blender background mode.

With a real Blender::

    blender -b [file.blend] --python-exit-code 1 --python addon/cli/__main__.py -- COMMAND ...

With the bpy wheel's Python, from the repository root::

    python -m addon.cli COMMAND ...

Commands: ``samples`` (list, build), ``bake``, ``compare``, ``render``, ``report`` and
``demo`` (all of it for one sample). Each calls the operations the Flight tab's
operators call (:mod:`addon.blender.operations`). The command line is parsed and every input and output checked before bpy is
imported or any work starts (:mod:`.arguments`: ranges from :mod:`addon.options`,
files through :mod:`addon.files`). Errors are one line on stderr and a non-zero exit
code (2 for a bad command line, 1 when the work fails); progress goes to stderr.
"""

import sys

from .. import console
from .arguments import check_command_line, join_signed, parser
from .errors import CliError, error_line

__all__ = ["main", "CliError", "error_line"]


def main(argv=None):
    if argv is None:
        argv = sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else sys.argv[1:]
    try:
        args = parser().parse_args(join_signed(list(argv)))
    except SystemExit as exc:
        return int(exc.code or 0)
    try:
        check_command_line(args)
        console.configure(verbose=args.verbose, log=args.log)
    except (CliError, ValueError) as exc:
        print(error_line(args.command, exc), file=sys.stderr)
        return 2
    from .commands import run                           # imports bpy
    return run(args)


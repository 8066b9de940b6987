"""What every CLI command shares (with bpy): the one helper that opens and saves .blend files,
the object the command works on, running an operation (:mod:`addon.blender.operations`), and
one-line messages."""

import re
import sys

import bpy

from .. import console, files, names
from ..blender.animation.twin_marks import is_twin, source_name
from ..console import blender_reports
from .errors import CliError

__all__ = ["save_blend", "check_blend", "say", "operation", "open_blend", "output", "checked",
           "object_of"]

_BLEND_MAGIC = (b"BLENDER", b"\x1f\x8b", b"\x28\xb5\x2f\xfd")     # plain, gzip, zstd
# The file's Blender version in its header: "BLENDER-v405" (up to 4.x) or "BLENDER17-01v0500" (5.0 on).
# Compressed files often keep the header's bytes as a literal near the start.
_BLEND_VERSION = re.compile(rb"BLENDER(?:[_-][vV](\d)(\d\d)|\d\d-\d\d[vV](\d\d)(\d\d))")


def say(msg):
    print(f"qflight: {msg}", file=sys.stderr, flush=True)


def checked(fn, *a, **kw):
    try:
        return fn(*a, **kw)
    except ValueError as exc:
        raise CliError(str(exc)) from None


def operation(op, targets, *args, **kw):
    """Run the operation ``op(targets, ...)``; returns its result. Blender's own output meanwhile is
    sorted (:mod:`addon.console`); the result's warnings go to stderr once each, its refusal
    becomes the command's one error line (``CliError``)."""
    with blender_reports():                      # a refusal raised inside: Blender's last lines are kept
        result = op(targets, *args, **kw)
        if result.refused:
            raise CliError(result.refusal.sentence)
    for w in result.warnings:
        console.warn(w.sentence)
    return result


def check_blend(path, option="--blend"):
    """An existing, readable .blend file (by its first bytes, not its name); returns it absolute."""
    path = checked(files.check_input, path, option)
    with open(path, "rb") as f:
        head = f.read(64)
    if not head:
        raise CliError(f"{option} {path}: is empty (0 bytes), not a .blend file")
    if not head.startswith(_BLEND_MAGIC):
        raise CliError(f"{option} {path}: is not a .blend file")
    m = _BLEND_VERSION.search(head)
    if m:
        major, minor = (int(g) for g in (m.group(1, 2) if m.group(1) else m.group(3, 4)))
        _refuse_newer(path, (major, minor), option)
    return path


def _refuse_newer(path, version, option):
    if tuple(version) > tuple(bpy.app.version[:2]):
        raise CliError(f"{option} {path}: was saved by Blender {version[0]}.{version[1]}, newer than this "
                       f"Blender {bpy.app.version_string}: open it with Blender {version[0]}.{version[1]} or later")


def open_blend(args):
    """Open ``--blend`` if given: checked first, Blender's own failure as one line, a newer file refused."""
    if getattr(args, "blend", None) is not None:
        path = check_blend(args.blend)
        try:
            with blender_reports():
                bpy.ops.wm.open_mainfile(filepath=path)
        except RuntimeError as exc:
            raise CliError(f"--blend {names.shorten_path(path, 80)}: Blender {bpy.app.version_string} cannot open it: "
                           f"{_reason(exc, path)}") from None
        _refuse_newer(path, bpy.data.version[:2], "--blend")


def _reason(exc, path):
    """Blender's reason for failing to open ``path``, without the path it repeats."""
    why = str(exc).strip().splitlines()[0].removeprefix("Error: ") if str(exc).strip() else type(exc).__name__
    for quote in ("'", '"', ""):                 # Blender nests "... '<path>': <reason>": keep the innermost reason
        mark = f"{quote}{path}{quote}: "
        if mark in why:
            why = why.rsplit(mark, 1)[1]
            break
    return names.shorten(why, 80)


def object_of(args):
    name = getattr(args, "object", None)
    if name is not None:
        obj = bpy.data.objects.get(name)
        if obj is None:
            raise CliError(names.unknown_name("object", "--object", name, [o.name for o in bpy.data.objects
                                                                           if not is_twin(o)], limit=170))
        if is_twin(obj):
            raise CliError(f"--object {name!r}: is a comparison twin of '{source_name(obj)}'; "
                           f"give --object {source_name(obj)!r}")
        return obj
    sc = bpy.context.scene
    for cand in (sc.camera, bpy.context.view_layer.objects.active):
        if cand is not None and not is_twin(cand):
            return cand
    raise CliError("no object given and the scene has no camera: pass --object NAME")


def save_blend(path, folders=None):
    """Save the open file as ``path`` (checked), atomically; the open file keeps its own path."""
    path = checked(files.check_output, path, "the .blend", (".blend",))
    if folders is not None:
        folders.make_parent(path)
    # Blender's "Saved copy as <temporary name>" echo is dropped: the user reads the final name.
    with files.atomic_path(path) as tmp, blender_reports():
        bpy.ops.wm.save_as_mainfile(filepath=tmp, copy=True, check_existing=False)
    say(f"saved {path}")


def output(path, option, suffixes=(".blend",), folder=False):
    """``path`` checked as the output ``option`` (None when the option was not given)."""
    return checked(files.check_output, path, option, suffixes, folder) if path is not None else None

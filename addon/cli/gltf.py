"""``export-gltf`` and ``check-gltf``: the flights written exactly as glTF, and a written file checked.

:func:`add_parsers` adds the two commands to the CLI's parser (no bpy: :mod:`.arguments` calls it);
:data:`COMMANDS` runs them (:mod:`.commands`), through :mod:`addon.blender.operations.gltf`."""

__all__ = ["add_parsers", "COMMANDS"]

_SUFFIXES = (".glb", ".gltf")


def add_parsers(sub, path):
    """Add ``export-gltf`` and ``check-gltf`` to the subparsers ``sub``; ``path(option)`` checks a path word."""
    e = sub.add_parser("export-gltf", help="export the scene as glTF with each baked flight's rotation exact")
    e.add_argument("--blend", type=path("--blend"), metavar="FILE.blend", help="open this .blend first")
    e.add_argument("--output", type=path("--output"), required=True, metavar="FILE.glb|FILE.gltf",
                   help="the file to write (.glb, or .gltf with its buffers embedded); never a folder")
    _which(e, "export exactly")
    e.add_argument("--linear", action="store_true",
                   help="write slerp samples (LINEAR) within each bake's tolerance instead of the flight's own "
                        "keys (CUBICSPLINE)")
    c = sub.add_parser("check-gltf", help="play a .glb/.gltf by the specification against Blender's playback")
    c.add_argument("file", type=path("FILE"), metavar="FILE.glb|FILE.gltf", help="the glTF file to check")
    c.add_argument("--blend", type=path("--blend"), metavar="FILE.blend", help="open this .blend first")
    _which(c, "check")


def _which(sp, verb):
    sp.add_argument("--object", help=f"the flight's object to {verb} (default: every baked flight of the scene)")
    sp.add_argument("--bone", action="append", metavar="NAME",
                    help=f"a bone of --object ARMATURE to {verb} (repeatable)")


def _targets(args):
    from .bones import targets_of
    from .errors import CliError
    from .session import object_of
    if args.object is None:
        if args.bone:
            raise CliError("--bone needs --object ARMATURE: the armature whose bones to take")
        return []
    return targets_of(object_of(args), args.bone, args.command)


def _lines(result, exported):
    for c in result.checks:
        print(("exported " if exported else "") + c.line(), flush=True)


def cmd_export_gltf(args, folders):
    from ..blender.operations import gltf as gltf_op
    from .session import open_blend, operation, output, say
    out = output(args.output, "--output", _SUFFIXES)
    open_blend(args)
    targets = _targets(args)
    folders.make_parent(out)
    result = operation(gltf_op.op, targets, gltf_op.GltfOptions(out, linear=args.linear, option="--output"))
    stock = {w["name"]: w["stock_samples"] for w in result.written}
    for c in result.checks:
        extra = f" (the stock exporter: {stock[c.name]} samples)" if stock.get(c.name) else ""
        print(f"exported {c.line()}{extra}", flush=True)
    say(f"wrote {out} ({result.animation_bytes} bytes of animation data)")


def cmd_check_gltf(args, folders):
    from ..blender.operations import gltf as gltf_op
    from .session import checked, open_blend, operation
    from .. import files
    path = checked(files.check_input, args.file, "FILE")
    open_blend(args)
    result = operation(gltf_op.check_op, _targets(args), gltf_op.CheckOptions(path, option="FILE"))
    _lines(result, False)
    print(f"{result.animation_bytes} bytes of animation data", flush=True)


COMMANDS = {"export-gltf": cmd_export_gltf, "check-gltf": cmd_check_gltf}

"""The CLI's command line: the parser and the checks that need no bpy.

Every option's range comes from :mod:`addon.options` (``--help`` shows them); an
option given twice is refused; argparse's errors are one line of at most
:data:`~.errors.LINE` characters, a list in them (the accepted choices, the words not
understood) cut at whole names with "and N more" (:func:`addon.names.cut_list`).
"""

import argparse
import os
import re

from .. import names, options
from ..operation_options import BakeOptions, CompareOptions, settings
from ..samples.flights import FLIGHTS, SAMPLES
from .errors import LINE, MESSAGE, CliError
from .gltf import add_parsers as add_gltf_parsers

__all__ = ["parser", "check_command_line", "join_signed"]


def _first_time(action, namespace, option_string):
    """Refuse an option given twice (argparse would keep the last one silently)."""
    given = namespace.__dict__.setdefault("_given", set())
    if action.dest in given:
        raise argparse.ArgumentError(action, f"{option_string} is given more than once; give it once")
    given.add(action.dest)


class _Once(argparse._StoreAction):
    def __call__(self, parser, namespace, values, option_string=None):
        _first_time(self, namespace, option_string)
        super().__call__(parser, namespace, values, option_string)


class _OnceTrue(argparse._StoreTrueAction):
    def __call__(self, parser, namespace, values, option_string=None):
        _first_time(self, namespace, option_string)
        super().__call__(parser, namespace, values, option_string)


# The declared settings that have a CLI option (addon.operation_options: choices, range, default, doc).
_SETTINGS = [s for kind in (BakeOptions, CompareOptions) for s in settings(kind).values() if s.cli]

# What a choice is, by its option's dest: "--method 'LERP' is not a method; accepted: ...".
_KINDS = {"command": "command", "action": "samples action", "name": "sample", "sample": "sample",
          "engine": "render engine", "panel": "panel",
          **{s.cli[2:].replace("-", "_"): s.what for s in _SETTINGS if s.choices}}


class _Parser(argparse.ArgumentParser):
    """argparse with one-line errors (no usage block) within :data:`LINE` characters:
    ``qflight CMD: error: ...``, exit 2; an option given twice is refused."""

    def __init__(self, *a, **kw):
        super().__init__(*a, **kw)
        self.register("action", None, _Once)
        self.register("action", "store", _Once)
        self.register("action", "store_true", _OnceTrue)

    def _room(self):
        return LINE - len(f"{self.prog}: error: ")

    def _check_value(self, action, value):
        """An invalid choice: the value given, what it is not, and the accepted ones, cut to fit."""
        if action.choices is not None and value not in action.choices:
            option = action.option_strings[0] if action.option_strings else ""
            kind = _KINDS.get(action.dest, action.dest.replace("_", " "))
            raise argparse.ArgumentError(None, names.not_accepted(value, kind, list(action.choices), option,
                                                                  self._room()))

    def parse_args(self, args=None, namespace=None):
        args, extra = self.parse_known_args(args, namespace)
        if extra:                                    # the words not understood, each cut, the list cut to fit
            self.error(names.names_line("unrecognized arguments: ", [names.shorten(w, 60) for w in extra],
                                        limit=self._room(), kind="argument"))
        return args

    def error(self, message):
        m = re.match(r"argument ([^:]+): (.*)$", message, re.S)
        if m and m.group(2).startswith(m.group(1).split("/")[-1] + " "):
            message = m.group(2)                     # the option is named in the message already
        message = re.sub(r"\s*\n\s*", " ", message.strip())     # one line; the value's own spaces kept
        m = re.match(r"(ambiguous option: \S+ could match )(.*)$", message)
        if m:                                        # the options it could be, a list like any other
            message = names.names_line(m.group(1), m.group(2).split(", "), limit=self._room(), kind="option")
        self.exit(2, f"{self.prog}: error: {names.shorten(message, self._room())}\n")


def _typed(parse, option):
    def convert(text):
        try:
            return parse(text, option)
        except ValueError as exc:
            raise argparse.ArgumentTypeError(str(exc)) from None
    convert.__name__ = option.lstrip("-")
    return convert


def _path(option):
    """A path option's word: not empty or blank (an unset shell variable), not ``-`` (no stdin/stdout here)."""
    def check(text, name):
        if not text.strip():
            raise ValueError(f"{name} {names.shorten(repr(text), 40)}: an empty path is no file name")
        if text.strip() == "-":
            raise ValueError(f"{name} '-': standard input/output is not supported; give a file name "
                             "(./- for a file named '-')")
        return text
    return _typed(check, option)


def _range(r, option):
    return _typed(r.parse, option)


def _setting(sp, options_type, name, own_default=False, **kw):
    """Add the option of setting ``name`` of ``options_type``, made from its declaration: the
    choices or the range (refused outside, documented in ``--help``), the help text, and with
    ``own_default`` the default; else the option's default is None, the object's own setting."""
    s = settings(options_type)[name]
    default = f"{s.default:g}" if s.range else s.default
    text = s.doc + (f"; default {default}" if own_default else
                    f"; default: the object's {s.name} setting ({default} on a new object)")
    if s.range is not None:
        kw.update(type=_range(s.range, s.cli), help=s.range.help(text))
    elif s.choices is not None:
        kw.update(choices=list(s.choices), help=text)
    else:
        kw.update(action="store_true", help=s.doc)
    if own_default and s.kind is not bool:
        kw["default"] = s.default
    sp.add_argument(s.cli, **{k: v.replace("%", "%%") if k == "help" else v for k, v in kw.items()})


# Options whose value may start with '-' (a negative number or frame range): argparse
# would take "--frames -20..10" for two options, so they are joined as "--frames=-20..10".
_SIGNED = {"--frames", "--fps", "--panel-size", *(s.cli for s in _SETTINGS if s.range)}


def join_signed(argv):
    out, i = [], 0
    while i < len(argv):
        if argv[i] in _SIGNED and i + 1 < len(argv) and re.match(r"^-[\d.]", argv[i + 1]):
            out.append(f"{argv[i]}={argv[i + 1]}")
            i += 2
        else:
            out.append(argv[i])
            i += 1
    return out


def parser():
    o = options
    p = _Parser(prog="qflight", description="Quaternion Flight in Blender background mode. "
                "Every value is checked against its documented range before anything runs; "
                "outputs are written atomically and never replace a folder.")
    sub = p.add_subparsers(dest="command", required=True)
    s = sub.add_parser("samples", help="list or build the sample scenes")
    s.add_argument("action", choices=["list", "build"])
    s.add_argument("name", nargs="?", choices=list(SAMPLES), help="sample to build (with build)")
    s.add_argument("--output", type=_path("--output"), metavar="FILE.blend", help="save the built scene as this .blend")

    def common(sp):
        sp.add_argument("--blend", type=_path("--blend"), metavar="FILE.blend",
                        help="open this .blend first (a real Blender can take it before --python)")
        sp.add_argument("--object", help="the flight's object (default: the scene camera)")
    b = sub.add_parser("bake", help="bake SLERP/SQUAD into keyframes")
    common(b)
    b.add_argument("--bone", action="append", metavar="NAME",
                   help="a bone of --object ARMATURE to bake (repeat for several bones, baked in one step)")
    b.add_argument("--all-bones", action="store_true",
                   help="bake every animated bone of --object ARMATURE in one step (their key poses captured "
                        "first where they have none), with one progress line for the rig")
    _setting(b, BakeOptions, "method")                # each default: the object's own setting
    _setting(b, BakeOptions, "timing")
    _setting(b, BakeOptions, "tolerance_deg", metavar="DEG")
    _setting(b, BakeOptions, "subframes", metavar="N")
    _setting(b, BakeOptions, "smooth_deg", metavar="DEG")
    b.add_argument("--save", type=_path("--save"), metavar="FILE.blend", help="save the result as this .blend")
    c = sub.add_parser("compare", help="build the comparison twins and measure them")
    common(c)
    c.add_argument("--bone", action="append", metavar="NAME", help="the bone of --object ARMATURE to compare (one)")
    _setting(c, CompareOptions, "euler_order", own_default=True)
    _setting(c, CompareOptions, "euler_filter", own_default=True)
    c.add_argument("--metrics", type=_path("--metrics"), metavar="FILE.json|DIR",
                   help="also write the metrics: FILE.json, FILE.csv and FILE_speed.png, FILE_roll.png, "
                        "FILE_trace.png beside it; an existing folder (or a path ending in /) gets metrics.json "
                        "etc. inside")
    c.add_argument("--save", type=_path("--save"), metavar="FILE.blend", help="save the result as this .blend")
    r = sub.add_parser("render", help="render the side-by-side comparison clip (or one farm chunk)")
    common(r)
    r.add_argument("--bone", action="append", metavar="NAME", help="the compared bone of --object ARMATURE (one)")
    r.add_argument("--output", type=_path("--output"), default="comparison.mp4", metavar="FILE.mp4",
                   help="the clip (default comparison.mp4); never a folder")
    r.add_argument("--engine", default="BLENDER_WORKBENCH", choices=["BLENDER_WORKBENCH", "EEVEE", "CYCLES"])
    r.add_argument("--panel-size", type=_typed(o.parse_size, "--panel-size"), default=(480, 270),
                   metavar="WxH", help=f"size of one panel, default 480x270; {o.PANEL_SIZE.accepted}")
    r.add_argument("--fps", type=_range(o.FPS, "--fps"), metavar="FPS",
                   help=o.FPS.help("default: the scene's frame rate"))
    r.add_argument("--frames", type=_typed(o.parse_frames, "--frames"), metavar="A..B",
                   help="frame range, e.g. 1..50 or -20..10 (also --frames=-20..10; A-B for A, B >= 0); "
                        f"frames from {o.FRAME.lo} to {o.FRAME.hi}; default: the key range")
    mode = r.add_mutually_exclusive_group()
    mode.add_argument("--panel", choices=list(o.PANEL_NAMES), help="render only this panel's frames (a farm chunk)")
    mode.add_argument("--compose", action="store_true", help="only compose already rendered panels")
    mode.add_argument("--prepare", type=_path("--prepare"), metavar="FILE.blend", help="save FILE with one scene per panel, for a farm")
    r.add_argument("--job", type=_path("--job"), metavar="FILE.yaml", help="with --prepare: also write FILE, an Open Job Description "
                   "job that renders the prepared file's clip on a farm (openjd run FILE)")
    r.add_argument("--keep-panels", action="store_true", help="keep the panel images of a one-shot render "
                   "in OUTPUT_panels/ (refused if that would replace frames already there)")
    r.add_argument("--panels", type=_typed(o.parse_panels, "--panels"), metavar="LIST",
                   help=f"2 to 4 of {','.join(o.PANEL_NAMES)} (default: all; one-shot render only)")
    r.add_argument("--speed", action="store_true",
                   help="print the live angular speed under each panel (one-shot, --prepare or --compose)")
    rp = sub.add_parser("report", help="write the HTML report folder")
    common(rp)
    rp.add_argument("--bone", action="append", metavar="NAME", help="the compared bone of --object ARMATURE (one)")
    rp.add_argument("--output", type=_path("--output"), default="report", metavar="DIR", help="the report folder (default report)")
    rp.add_argument("--clip", type=_path("--clip"), metavar="FILE.mp4", help="the comparison clip to embed")
    rp.add_argument("--frames", type=_typed(o.parse_frames, "--frames"), metavar="A..B",
                    help="with --clip: the scene frames the clip shows, as render --frames gave them "
                         "(default: the key range)")
    f = sub.add_parser("fix-flips", help="make the object's own quaternion keys continuous (Fix Quaternion Flips)")
    common(f)
    f.add_argument("--bone", action="append", metavar="NAME", help="a bone of --object ARMATURE to fix (repeatable)")
    f.add_argument("--save", type=_path("--save"), metavar="FILE.blend", help="save the result as this .blend")
    d = sub.add_parser("demo", help="build a sample, compare, render the clip and write the report")
    d.add_argument("--sample", default=next(iter(FLIGHTS)), choices=list(FLIGHTS))
    d.add_argument("--out", type=_path("--out"), metavar="DIR", help="output folder (default out/SAMPLE)")
    d.add_argument("--panel-size", type=_typed(o.parse_size, "--panel-size"), default=(480, 270),
                   metavar="WxH", help=f"default 480x270; {o.PANEL_SIZE.accepted}")
    add_gltf_parsers(sub, _path)                     # export-gltf, check-gltf (cli/gltf.py)
    for sp in sub.choices.values():                  # every command: Blender's own log held back or shown
        sp.add_argument("--verbose", action="store_true",
                        help="show Blender's own log (a line per rendered frame, saved file, ...)")
        sp.add_argument("--log", type=_path("--log"), metavar="FILE",
                        help="write Blender's own log to FILE (all of it, not on the terminal)")
    return p


def check_command_line(args):
    """Refuse contradictory or incomplete command lines (no bpy needed). Raises ``CliError``."""
    if args.command == "samples":
        if args.action == "build" and not args.name:
            raise CliError(names.names_line("samples build needs a sample NAME; accepted: ", SAMPLES,
                                            limit=MESSAGE, kind="sample"))
        if args.action == "list" and (args.name or args.output):
            raise CliError("samples list takes no NAME and no --output (use samples build NAME --output F.blend)")
    several_bones = ("bake", "fix-flips", "export-gltf", "check-gltf")      # the commands that take --bone again
    if args.command not in several_bones and len(getattr(args, "bone", None) or ()) > 1:
        raise CliError(f"--bone is given {len(args.bone)} times: {args.command} works on one bone; give --bone once")
    if getattr(args, "all_bones", False) and args.bone:
        raise CliError("--all-bones bakes every animated bone: give it or --bone NAME, not both")
    if args.command == "render":
        farm = "--panel" if args.panel else "--compose" if args.compose else "--prepare" if args.prepare else None
        one_shot_only = [flag for flag, on in (("--keep-panels", args.keep_panels), ("--panels", args.panels)) if on]
        if farm and one_shot_only:
            raise CliError(f"{one_shot_only[0]} is for a one-shot render and cannot go with {farm}")
        if args.speed and args.panel:
            raise CliError("--speed shows on the composed clip and cannot go with --panel: give it with the "
                           "one-shot render, --prepare or --compose")
        if args.job and not args.prepare:
            raise CliError("--job needs --prepare FILE.blend: the job renders that prepared file")
        if args.prepare and args.blend and _same(args.prepare, args.blend):
            raise CliError(f"--prepare {args.prepare}: is the --blend file itself; prepare into another file "
                           "(the farm's copy), so the original stays as it is")


def _same(a, b):
    return os.path.realpath(os.path.expanduser(a)) == os.path.realpath(os.path.expanduser(b))

"""Quaternion Flight from the command line, in Blender background mode.

With a real Blender::

    blender -b [file.blend] --python-exit-code 1 --python addon/cli.py -- COMMAND ...

With the bpy wheel's Python, from the repository root::

    python -m addon.cli COMMAND ...

Commands: ``samples`` (list, build), ``bake``, ``compare``, ``render``, ``report`` and
``demo`` (all of it for one sample). Each calls the same operators the Flight tab
calls. Errors are one line on stderr and a non-zero exit code; progress goes to stderr.
"""

import argparse
import os
import sys

if __package__ in (None, ""):                        # blender --python addon/cli.py
    sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
    __package__ = "addon"

import bpy  # noqa: E402

import addon  # noqa: E402
from addon.blender import compare as compare_lib  # noqa: E402
from addon.samples.flights import FLIGHTS  # noqa: E402

__all__ = ["main"]


class CliError(Exception):
    pass


def say(msg):
    print(f"qflight: {msg}", file=sys.stderr, flush=True)


def _op(name, obj, **kw):
    with bpy.context.temp_override(active_object=obj, object=obj, selected_objects=[obj]):
        try:
            return getattr(bpy.ops.qflight, name)("EXEC_DEFAULT", **kw)
        except RuntimeError as exc:                  # an operator's ERROR report
            raise CliError(str(exc).splitlines()[0].removeprefix("Error: ")) from None


def _open(args):
    if getattr(args, "blend", None):
        if not os.path.isfile(args.blend):
            raise CliError(f"no such file: {args.blend}")
        bpy.ops.wm.open_mainfile(filepath=os.path.abspath(args.blend))


def _object(args):
    name = getattr(args, "object", None)
    if name:
        obj = bpy.data.objects.get(name)
        if obj is None:
            raise CliError(f"no object named {name!r} (objects: {', '.join(o.name for o in bpy.data.objects)})")
        return obj
    sc = bpy.context.scene
    for cand in (sc.camera, bpy.context.view_layer.objects.active):
        if cand is not None and not cand.get("qflight_twin"):
            return cand
    raise CliError("no object given and the scene has no camera: pass --object NAME")


def _save(path):
    if path:
        os.makedirs(os.path.dirname(os.path.abspath(path)) or ".", exist_ok=True)
        bpy.ops.wm.save_as_mainfile(filepath=os.path.abspath(path))
        say(f"saved {os.path.abspath(path)}")


def _frames(text):
    try:
        a, b = (int(x) for x in text.split("-"))
    except ValueError:
        raise argparse.ArgumentTypeError(f"frames must look like 1-50, got {text!r}") from None
    return a, b


def _size(text):
    try:
        w, h = (int(x) for x in text.lower().split("x"))
    except ValueError:
        raise argparse.ArgumentTypeError(f"size must look like 480x270, got {text!r}") from None
    return w, h


def cmd_samples(args):
    if args.action == "list":
        for name, fn in FLIGHTS.items():
            print(f"{name:12s} {fn().description}")
        return
    from addon.samples.scenes import build_sample
    bpy.ops.wm.read_homefile(use_empty=True)
    scene, cam = build_sample(args.name, bpy.context.scene)
    scene.name = args.name
    say(f"built sample {args.name}: camera '{cam.name}' with {len(cam.qflight.keys)} key poses")
    _save(args.output)


def _flight_object(args):
    """Open ``--blend``, pick the object, capture its key poses if it has none yet."""
    _open(args)
    obj = _object(args)
    if not obj.qflight.keys:
        _op("capture_keys", obj)
    return obj


def cmd_bake(args):
    obj = _flight_object(args)
    kw = {k: v for k, v in dict(method=args.method, timing=args.timing, tolerance_deg=args.tolerance,
                                subframes=args.subframes).items() if v is not None}
    _op("bake", obj, **kw)
    say(f"baked '{obj.name}': {obj.qflight.last_keys} rotation keys, max error {obj.qflight.last_error_deg:.4f}°")
    _save(args.save)


def cmd_compare(args):
    obj = _flight_object(args)
    _op("compare", obj, euler_order=args.euler_order, euler_filter=args.euler_filter)
    _print_verdicts(obj)
    if args.metrics:
        _op("export_metrics", obj, filepath=os.path.abspath(args.metrics))
    _save(args.save)


def cmd_render(args):
    from addon.blender.operators.render import clip_labels
    from addon.render import clip
    _open(args)
    obj = _object(args)
    twins = compare_lib.twins_of(obj.name)
    if not twins:
        raise CliError(f"'{obj.name}' has no comparison twins: run `compare` first")
    frames = sorted(p.frame for p in obj.qflight.keys)
    first, last = args.frames or (int(frames[0]), int(frames[-1]))
    w, h = args.panel_size
    req = clip.ClipRequest(args.output, first, last, args.engine, w, h, args.fps,
                           f"{bpy.context.scene.name}: {obj.name}", keep_panels=True)
    labels = clip_labels(obj)
    if args.panel or args.compose or args.prepare:
        try:
            req.validate(twins)
            if args.panel:
                kind = args.panel.upper()
                if kind not in twins:
                    raise CliError(f"no panel {args.panel!r}: use one of {', '.join(k.lower() for k in twins)}")
                scenes = clip.prepare_panels(bpy.context.scene, {kind: twins[kind]}, req)
                say(f"rendering panel {args.panel} frames {first}-{last}")
                clip.render_chunk(scenes[kind], first, last)
                clip.remove_panels()
            elif args.prepare:
                clip.prepare_panels(bpy.context.scene, twins, req)
                _save(args.prepare)
                say("render each panel scene on any Blender: blender -b FILE -S \"QF Panel Euler\" -s A -e B -a")
            else:
                say("composing")
                clip.compose(req.output, list(twins), labels, first, last, w, h, args.fps, req.title)
        except ValueError as exc:
            raise CliError(str(exc)) from None
        return
    keep = {"filepath": req.output, "engine": args.engine, "panel_width": w, "panel_height": h,
            "fps": args.fps, "frame_start": first, "frame_end": last, "keep_panels": args.keep_panels,
            "show_speed": args.speed}
    if args.panels:
        keep["panels"] = {p.strip().upper() for p in args.panels.split(",")}
    _op("render_comparison", obj, **keep)
    print(req.output)


def _print_verdicts(obj):
    import json
    for m in json.loads(obj.qflight.comparison)["twins"].values():
        print(m["verdict"])


def write_report(obj, folder, clip_path=None, clip_frames=None):
    """Export the metrics of ``obj``'s comparison into ``folder`` and write index.html there.

    ``clip_frames``: (first, last) scene frames the clip shows (default: the key range)."""
    import json

    from addon.render.report_html import write_report as write_html
    if not obj.qflight.comparison:
        raise CliError(f"'{obj.name}' has no comparison: run `compare` first")
    if clip_path and not os.path.isfile(clip_path):
        raise CliError(f"no such clip: {clip_path}")
    folder = os.path.abspath(folder)
    base = os.path.join(folder, "metrics.json")
    _op("export_metrics", obj, filepath=base)
    with open(base) as f:
        doc = json.load(f)
    from addon.blender import report
    plots = [os.path.join(folder, f"metrics_{n}.png") for n in report.PLOTS]
    extras = report.report_inputs(obj, compare_lib.twins_of(obj.name), *(clip_frames or ()))
    return write_html(folder, doc, clip_path, plots, title=f"Quaternion Flight: {bpy.context.scene.name}", **extras)


def cmd_report(args):
    _open(args)
    print(write_report(_object(args), args.output, args.clip))


def cmd_demo(args):
    from addon.samples.scenes import build_sample
    out = os.path.abspath(args.out or os.path.join("out", args.sample))
    bpy.ops.wm.read_homefile(use_empty=True)
    scene, cam = build_sample(args.sample, bpy.context.scene)
    scene.name = args.sample
    say(f"built sample {args.sample}")
    _op("compare", cam)
    _print_verdicts(cam)
    clip_path = os.path.join(out, "comparison.mp4")
    w, h = args.panel_size
    _op("render_comparison", cam, filepath=clip_path, panel_width=w, panel_height=h, fps=24)
    report_path = write_report(cam, os.path.join(out, "report"), clip_path)
    _save(os.path.join(out, f"{args.sample}.blend"))
    print(f"\nclip:   {clip_path}\nreport: {report_path}")


def parser():
    p = argparse.ArgumentParser(prog="qflight", description="Quaternion Flight in Blender background mode.")
    sub = p.add_subparsers(dest="command", required=True)
    s = sub.add_parser("samples", help="list or build the sample scenes")
    s.add_argument("action", choices=["list", "build"])
    s.add_argument("name", nargs="?", choices=list(FLIGHTS), help="sample to build")
    s.add_argument("--output", help="save the built scene as this .blend")

    def common(sp):
        sp.add_argument("--blend", help="open this .blend first (a real Blender can take it before --python)")
        sp.add_argument("--object", help="the flight's object (default: the scene camera)")
    b = sub.add_parser("bake", help="bake SLERP/SQUAD into keyframes")
    common(b)
    b.add_argument("--method", choices=["SLERP", "SQUAD"])
    b.add_argument("--timing", choices=["KEYED", "CONSTANT_SPEED"])
    b.add_argument("--tolerance", type=float, help="degrees; 0 keys every sample")
    b.add_argument("--subframes", type=int)
    b.add_argument("--save", help="save the result as this .blend")
    c = sub.add_parser("compare", help="build the comparison twins and measure them")
    common(c)
    c.add_argument("--euler-order", default="XYZ", choices=["XYZ", "XZY", "YXZ", "YZX", "ZXY", "ZYX"])
    c.add_argument("--euler-filter", action="store_true", help="Blender's Euler filter on the Euler twin")
    c.add_argument("--metrics", help="also write metrics (JSON, CSV, PNG plots) to this .json path")
    c.add_argument("--save", help="save the result as this .blend")
    r = sub.add_parser("render", help="render the side-by-side comparison clip (or one farm chunk)")
    common(r)
    r.add_argument("--output", default="comparison.mp4")
    r.add_argument("--engine", default="BLENDER_WORKBENCH", choices=["BLENDER_WORKBENCH", "EEVEE", "CYCLES"])
    r.add_argument("--panel-size", type=_size, default=(480, 270), help="e.g. 480x270 (even numbers)")
    r.add_argument("--fps", type=int, default=24)
    r.add_argument("--frames", type=_frames, help="A-B (default: the key range)")
    r.add_argument("--panel", help="render only this panel's frames (euler, quaternion, slerp, squad)")
    r.add_argument("--compose", action="store_true", help="only compose already rendered panels")
    r.add_argument("--prepare", metavar="FILE", help="save FILE with one scene per panel, for a farm")
    r.add_argument("--keep-panels", action="store_true", help="keep the panel images of a one-shot render")
    r.add_argument("--panels", help="2 to 4 of euler,quaternion,slerp,squad (default: all)")
    r.add_argument("--speed", action="store_true", help="print the live angular speed on each panel")
    rp = sub.add_parser("report", help="write the HTML report folder")
    common(rp)
    rp.add_argument("--output", default="report")
    rp.add_argument("--clip", help="the comparison clip to embed")
    d = sub.add_parser("demo", help="build a sample, compare, render the clip and write the report")
    d.add_argument("--sample", default=next(iter(FLIGHTS)), choices=list(FLIGHTS))
    d.add_argument("--out", help="output folder (default out/SAMPLE)")
    d.add_argument("--panel-size", type=_size, default=(480, 270))
    return p


def main(argv=None):
    if argv is None:
        argv = sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else sys.argv[1:]
    try:
        args = parser().parse_args(argv)
    except SystemExit as exc:
        return int(exc.code or 0)
    addon.register()
    try:
        {"samples": cmd_samples, "bake": cmd_bake, "compare": cmd_compare, "render": cmd_render,
         "report": cmd_report, "demo": cmd_demo}[args.command](args)
        return 0
    except CliError as exc:
        print(f"qflight: error: {exc}", file=sys.stderr)
        return 1
    finally:
        addon.unregister()


if __name__ == "__main__":
    code = main()
    sys.stdout.flush()
    sys.stderr.flush()
    os._exit(code)           # Blender 4.2/4.5 crash or hang at exit otherwise (notes section 8)

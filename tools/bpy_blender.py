"""A ``blender`` stand-in for the bpy wheel, which has no Blender binary.

    python tools/bpy_blender.py -b FILE.blend [-S SCENE] [--python-expr EXPR | -P SCRIPT]
                                [-s A] [-e B] [-j STEP] [-o PATH] [-a | -f N] [-- ARGS]

Reads the arguments in order, as Blender does: a .blend path opens it, ``-S`` makes a
scene the current one, ``--python-expr`` / ``-P`` run Python there (``sys.argv`` is the
whole command line, as in Blender, so a script reads its own arguments after ``--``),
``-s``/``-e``/``-j``/``-o`` set the current scene's frames and output path, and ``-a``
/ ``-f`` render. ``-b``, ``--factory-startup`` and ``-noaudio`` are accepted and change
nothing. With ``--python-exit-code N`` a Python error exits with N at once; a
``SystemExit`` exits with its code, printing its message, as in Blender.

The add-on in this repository is registered first, as if it were installed and
enabled in the worker's Blender (``--no-qflight`` leaves it out). Used by the farm
job tests as the job's Blender command (the template's default stays ``blender``).
"""

import os
import sys
import traceback

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))

_NOOP = {"-b", "--background", "--factory-startup", "-noaudio", "--no-qflight"}
_VALUED = {"-S", "--scene", "--python-expr", "-P", "--python", "--python-exit-code", "-s", "--frame-start",
           "-e", "--frame-end", "-j", "--frame-jump", "-o", "--render-output", "-f", "--render-frame"}


def _exit(code):
    sys.stdout.flush()
    sys.stderr.flush()
    os._exit(code)            # Blender 4.2/4.5 crash or hang at a normal exit (api notes section 8)


def _render(scene, frame=None):
    import bpy
    if frame is None:
        bpy.ops.render.render(animation=True, scene=scene.name)
    else:
        keep = scene.frame_start, scene.frame_end
        scene.frame_start = scene.frame_end = frame
        try:
            bpy.ops.render.render(animation=True, scene=scene.name)
        finally:
            scene.frame_start, scene.frame_end = keep


def main(argv):
    if "BLENDER_USER_RESOURCES" not in os.environ:            # never a real user's config
        import tempfile
        os.environ["BLENDER_USER_RESOURCES"] = tempfile.mkdtemp(prefix="bpy_blender_user_")
    import bpy
    if "--no-qflight" not in argv:
        sys.path.insert(0, ROOT)
        import addon
        addon.register()
    sys.argv = [os.path.abspath(__file__), *argv]
    args = argv[:argv.index("--")] if "--" in argv else list(argv)
    exit_code = 0                                    # Blender's default: a Python error does not fail
    state = {"scene": None}

    def scene():
        sc = state["scene"]
        if sc is None or sc.name not in bpy.data.scenes:
            sc = bpy.context.window.scene if bpy.context.window else bpy.context.scene
        return sc

    def run_python(code, name):
        sc = scene()
        with bpy.context.temp_override(scene=sc):
            exec(compile(code, name, "exec"), {"__name__": "__main__", "__file__": name})

    i = 0
    while i < len(args):
        a = args[i]
        value = args[i + 1] if a in _VALUED and i + 1 < len(args) else None
        if a in _VALUED and value is None:
            print(f"Error: {a} needs a value", file=sys.stderr)
            return 1
        i += 2 if a in _VALUED else 1
        try:
            if a in _NOOP:
                continue
            if a == "--python-exit-code":
                exit_code = int(value)
            elif a in ("-S", "--scene"):
                sc = bpy.data.scenes.get(value)
                if sc is None:
                    print(f"Error: scene '{value}' not found", file=sys.stderr)    # Blender goes on too
                    continue
                state["scene"] = sc
                if bpy.context.window is not None:
                    bpy.context.window.scene = sc
            elif a == "--python-expr":
                run_python(value, "<string>")
            elif a in ("-P", "--python"):
                with open(value) as f:
                    run_python(f.read(), value)
            elif a in ("-s", "--frame-start"):
                scene().frame_start = int(value)
            elif a in ("-e", "--frame-end"):
                scene().frame_end = int(value)
            elif a in ("-j", "--frame-jump"):
                scene().frame_step = int(value)
            elif a in ("-o", "--render-output"):
                scene().render.filepath = value
            elif a in ("-a", "--render-anim"):
                _render(scene())
            elif a in ("-f", "--render-frame"):
                _render(scene(), int(value))
            elif a.startswith("-"):
                print(f"Error: unknown argument {a}", file=sys.stderr)
                return 1
            else:
                bpy.ops.wm.open_mainfile(filepath=os.path.abspath(a))
                state["scene"] = None
        except SystemExit as exc:
            if isinstance(exc.code, str):
                print(exc.code, file=sys.stderr)
                return 1
            return int(exc.code or 0)
        except Exception:                            # what Blender does: print it, maybe exit
            traceback.print_exc()
            if exit_code:
                return exit_code
    return 0


if __name__ == "__main__":
    _exit(main(sys.argv[1:]))

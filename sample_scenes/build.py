"""Build the sample scenes as .blend files (by code; nothing here is hand-edited).

    python sample_scenes/build.py [OUTPUT_DIR]          # with a bpy-wheel Python
    blender -b --python sample_scenes/build.py -- [OUTPUT_DIR]

writes OUTPUT_DIR/<sample>.blend (default: out/samples) for every sample in
addon/samples/flights.py, each with its environment and keyed camera, key poses
captured, ready for Bake, Compare and Render Comparison Clip.
"""

import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))

import bpy  # noqa: E402

import addon  # noqa: E402
from addon.cli.session import save_blend
from addon.samples.flights import FLIGHTS  # noqa: E402
from addon.samples.scenes import build_sample  # noqa: E402


def main():
    args = sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else sys.argv[1:]
    out = os.path.abspath(args[0] if args else os.path.join("out", "samples"))
    addon.register()
    try:
        for name in FLIGHTS:
            bpy.ops.wm.read_homefile(use_empty=True)
            scene, cam = build_sample(name, bpy.context.scene)
            scene.name = name
            path = os.path.join(out, f"{name}.blend")
            save_blend(path)                     # atomic; never onto a folder
            print(f"{path}: {len(cam.qflight.keys)} key poses, frames {scene.frame_start}-{scene.frame_end}")
    finally:
        addon.unregister()
    return 0


if __name__ == "__main__":
    code = main()
    sys.stdout.flush()
    os._exit(code)

"""Benchmark the comparison clip: composing against the raw panel renders.

Run with ``make bench`` (or ``python bench/bench_compose.py`` with a bpy Python).
On the default demo (the gimbal_dive sample, 480×270 panels, Workbench), one
process: render the four panels alone, then the whole clip (panels plus compose).
Target: composing costs at most 10 % over the raw renders. Also prints seconds per
frame of the demo.
"""

import os
import shutil
import sys
import tempfile
import time

import bpy

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
import addon  # noqa: E402

from addon.blender.output.report_inputs import clip_labels
from addon.blender.output import clip
from addon.samples.scenes import build_sample  # noqa: E402
from addon.blender.compare import twins as twin_lib

FRAMES = (1, 49)


def main():
    addon.register()
    out = tempfile.mkdtemp(prefix="qf_bench_clip_")
    try:
        bpy.ops.wm.read_homefile(use_empty=True)
        scene, cam = build_sample("gimbal_dive", bpy.context.scene)
        with bpy.context.temp_override(active_object=cam, object=cam):
            bpy.ops.qflight.compare("EXEC_DEFAULT")
        twins = twin_lib.twins_of(cam.name)
        req = clip.ClipRequest(os.path.join(out, "raw.mp4"), *FRAMES, keep_panels=True)
        scenes = clip.prepare_panels(scene, twins, req)
        t0 = time.perf_counter()
        for sc in scenes.values():
            clip.render_chunk(sc, *FRAMES)
        raw = time.perf_counter() - t0
        clip.remove_panels()
        t0 = time.perf_counter()
        session = clip.Session(bpy.context)
        whole_req = clip.ClipRequest(os.path.join(out, "whole.mp4"), *FRAMES)
        for _ in clip.render_steps(scene, twins, clip_labels(cam), whole_req):
            pass
        session.restore(whole_req, True)
        whole = time.perf_counter() - t0
        n = FRAMES[1] - FRAMES[0] + 1
        print(f"\nBlender {bpy.app.version_string}: gimbal_dive, {n} frames, 4 panels of 480x270, Workbench")
        print(f"  raw panel renders      {raw:7.2f} s  ({raw / n:.3f} s per clip frame)")
        print(f"  whole clip (+compose)  {whole:7.2f} s  ({whole / n:.3f} s per clip frame)")
        print(f"  composing adds {100 * (whole / raw - 1):5.1f} % (target <= 10 %)")
    finally:
        addon.unregister()
        shutil.rmtree(out, ignore_errors=True)
    return 0


if __name__ == "__main__":
    code = main()
    sys.stdout.flush()
    os._exit(code)

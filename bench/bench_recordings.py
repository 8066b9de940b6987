"""A real recording: every bone of a motion-capture clip, captured and baked, against Blender's Bake Action.

Run with any bpy Python (``.venvs/bpy-5.0.1/bin/python bench/bench_recordings.py [FILE.bvh] [--runs N]``).
The clip (default ``sample_scenes/cmu_131_03_hop.bvh``: CMU subject 131, a hop, 31 bones × 1,102
frames at 120 fps, a LINEAR key on every frame) is imported with Blender's own importer
(``import_anim.bvh``), then, in one process, medians of ``N`` runs (default 3):

- ours: Capture (every animated bone, one step) + Bake with each bone's own settings (the
  default tolerance), as ``qflight bake --all-bones`` runs them; Restore between runs, not timed.
  Every key pose is kept (a key pose at every frame); the error printed is measured on the
  written curves (Blender's ``fcurve.evaluate`` at 8 check times a frame);
- the same bake with ``--tolerance 0`` (keys at every sample, no fit);
- ``nla.bake`` (Bake Action) of the same bones: Pose, visual keying, all channels, and
  rotation only, the same frames.

The ratio printed is ours (capture + bake) against ``nla.bake``'s; the target is at most 1.0
(issue 27). Timings on a shared machine vary: compare figures of one run only.
"""

import os
import statistics
import sys
import time

import bpy

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
sys.path.insert(0, ROOT)
import addon  # noqa: E402
from addon.blender.animation.bone_target import BoneTarget, animated_bones  # noqa: E402
from addon.blender.operations import bake as bake_op, capture as capture_op, restore as restore_op  # noqa: E402

CLIP = os.path.join(ROOT, "sample_scenes", "cmu_131_03_hop.bvh")


def load(path):
    """The clip imported by Blender's own importer: the armature (its action keys every frame)."""
    import addon_utils                           # importable once bpy is
    bpy.ops.wm.read_homefile(use_empty=True)
    addon_utils.enable("io_anim_bvh", default_set=False)
    bpy.ops.import_anim.bvh(filepath=path, update_scene_fps=True, update_scene_duration=True)
    return bpy.context.view_layer.objects.active


def timed(fn, runs, after=None):
    out = []
    for _ in range(runs):
        t0 = time.perf_counter()
        fn()
        out.append(time.perf_counter() - t0)
        if after is not None:
            after()
    return statistics.median(out)


def main(path=CLIP, runs=3):
    rig = load(path)
    addon.register()
    targets = [BoneTarget(rig, n) for n in animated_bones(rig)]
    scene = bpy.context.scene
    first, last = scene.frame_start, scene.frame_end
    figures = {}

    def ours(overrides=None):
        def run():
            capture_op.op(targets)
            baked = bake_op.op(targets, overrides=overrides)
            assert not baked.refused, baked.refusal.sentence
            figures[repr(overrides)] = baked
        return run

    def restore():
        restore_op.op(targets)
    ours_s = timed(ours(), runs, restore)
    dense_s = timed(ours({"tolerance_deg": 0.0}), runs, restore)
    t0 = time.perf_counter()
    capture_op.op(targets)
    capture_s = time.perf_counter() - t0

    user = rig.animation_data.action
    bpy.ops.object.mode_set(mode="POSE")
    for pb in rig.pose.bones:
        (pb if hasattr(pb, "select") else pb.bone).select = True

    def native(channels):
        def run():
            with bpy.context.temp_override(active_object=rig, object=rig, selected_objects=[rig],
                                           selected_pose_bones=list(rig.pose.bones)):
                bpy.ops.nla.bake(frame_start=first, frame_end=last, only_selected=True, visual_keying=True,
                                 bake_types={"POSE"}, channel_types=channels)
        return run

    def put_back():
        baked = rig.animation_data.action
        rig.animation_data.action = user
        if baked is not user:
            bpy.data.actions.remove(baked)
    native_s = timed(native({"LOCATION", "ROTATION", "SCALE"}), runs, put_back)
    native_rot_s = timed(native({"ROTATION"}), runs, put_back)
    bpy.ops.object.mode_set(mode="OBJECT")
    poses = sum(len(t.settings.keys) for t in targets)
    addon.unregister()

    baked, dense = figures["None"], figures[repr({"tolerance_deg": 0.0})]
    keys = sum(r.rotation_keys for r in baked.results)
    print(f"\nBlender {bpy.app.version_string}, {os.path.basename(path)}: {len(targets)} bones × "
          f"{last - first + 1} frames, {poses} key poses; medians of {runs}")
    print("\n| | time | keys | largest error (measured) |\n|---|---|---|---|")
    print(f"| Capture + Bake, every bone, default tolerance | {ours_s * 1e3:.0f} ms | {keys} | "
          f"{max(r.max_error_deg for r in baked.results):.4f}° |")
    print(f"| Capture + Bake, every bone, tolerance 0 | {dense_s * 1e3:.0f} ms | "
          f"{sum(r.rotation_keys for r in dense.results)} | {max(r.max_error_deg for r in dense.results):.4f}° |")
    print(f"| of which Capture | {capture_s * 1e3:.0f} ms | | |")
    print(f"| `nla.bake`, pose, visual keying, all channels | {native_s * 1e3:.0f} ms | | |")
    print(f"| `nla.bake`, pose, visual keying, rotation only | {native_rot_s * 1e3:.0f} ms | | |")
    print(f"\nratio ours / nla.bake: {ours_s / native_s:.2f} (all channels), {ours_s / native_rot_s:.2f} "
          f"(rotation only); tolerance 0: {dense_s / native_s:.2f}; target ≤ 1.00", flush=True)
    assert keys >= poses - len(targets), "every key pose is kept"


if __name__ == "__main__":
    argv = sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else sys.argv[1:]
    n = int(argv[argv.index("--runs") + 1]) if "--runs" in argv else 3
    files = [a for a in argv if a.endswith(".bvh")]
    main(files[0] if files else CLIP, n)
    os._exit(0)                # Blender 4.2/4.5 crash or hang at exit otherwise (notes section 8)

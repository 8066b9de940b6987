"""Pose bones: 60 bones × 1,000 frames, all selected, against Blender's own Bake Action and Decimate.

Run with any bpy Python (``.venvs/bpy-5.0.1/bin/python bench/bench_bones.py [BONES FRAMES] [--times]``;
``--times``: the timings only, no Decimate comparison).
All in one process, on one rig: ``BONES`` bones (default 60) in chains of six, each keyed
in quaternion mode (Blender's default for bones) at ten key poses over ``FRAMES`` frames
(default 1,000), random turns of up to 120° between poses.

- ours: ``qflight.bake(selected_bones=True, tolerance_deg=0)``, every frame, SQUAD: the
  whole bake (curve, Bezier keys, write, Blender's evaluation of the written curves at 8
  check times per frame), median of 3; the same with the error measurement switched off
  (the keying alone: curve, handles, write); and the sparse bake at 0.05°;
- ``nla.bake`` (Bake Action): pose, only selected, visual keying, rotation only, the same
  frames, median of 3 (run on the user's action each time, after Restore);
- keys per bone: ours at 0.05° against Graph Editor ▸ Key ▸ Decimate (Error Margin) on our
  dense bake of that bone, with the largest margin (bisection, 12 tries) that keeps the
  bone within 0.05° of the exact SQUAD (both measured the same way: Blender's
  ``fcurve.evaluate`` at 8 check times per frame).
"""

import os
import statistics
import sys
import time

import bpy
import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path[:0] = [os.path.join(HERE, ".."), HERE]
import addon  # noqa: E402
from addon import core  # noqa: E402
from addon.blender.animation import actions  # noqa: E402
from addon.blender.animation.bone_target import bone_path_prefix  # noqa: E402
from addon.blender.bake import batch, rotation_keys  # noqa: E402
from graph_editor import graph_op  # noqa: E402

CHECK = 8
TOL = 0.05
CHAIN = 6


def op(name, obj, **kw):
    with bpy.context.temp_override(active_object=obj, object=obj, selected_objects=[obj]):
        return getattr(bpy.ops.qflight, name)("EXEC_DEFAULT", **kw)


def select(pb, on=True):
    if hasattr(pb, "select"):
        pb.select = on
    else:
        pb.bone.select = on


def build(n_bones, n_frames, seed=7):
    bpy.ops.wm.read_homefile(use_empty=True)
    rig = bpy.data.objects.new("Rig", bpy.data.armatures.new("Rig"))
    bpy.context.scene.collection.objects.link(rig)
    bpy.context.view_layer.objects.active = rig
    rig.select_set(True)
    bpy.ops.object.mode_set(mode="EDIT")
    for i in range(n_bones):
        b = rig.data.edit_bones.new(f"B{i:02d}")
        c, k = divmod(i, CHAIN)
        b.head, b.tail = (c * 1.0, 0, k * 0.5), (c * 1.0, 0, k * 0.5 + 0.5)
        b.roll = 0.1 * i
        if k:
            b.parent, b.use_connect = rig.data.edit_bones[f"B{i - 1:02d}"], True
    bpy.ops.object.mode_set(mode="POSE")
    rng = np.random.default_rng(seed)
    frames = np.round(np.linspace(1, n_frames, 10))
    scene = bpy.context.scene
    scene.frame_start, scene.frame_end = 1, n_frames
    for pb in rig.pose.bones:
        select(pb)
        q = [np.array([1.0, 0, 0, 0])]
        for _ in frames[1:]:
            axis = rng.normal(size=3)
            q.append(core.multiply(q[-1], core.from_axis_angle(axis / np.linalg.norm(axis), rng.uniform(0.3, 2.1))))
        for f, qq in zip(frames, core.make_continuous(np.array(q))):
            pb.rotation_quaternion = tuple(qq)
            pb.keyframe_insert("rotation_quaternion", frame=float(f))
    rig.data.bones.active = rig.data.bones["B00"]
    return rig, frames


def bone_curves(rig, name):
    path = bone_path_prefix(name) + "rotation_quaternion"
    return {fc.array_index: fc for fc in actions.object_fcurves(rig) if fc.data_path == path}


def error_deg(rig, name, tc, exact):
    c = bone_curves(rig, name)
    held = np.array([list(map(c[i].evaluate, tc.tolist())) for i in range(4)]).T
    return float(np.degrees(core.angle_between(held, exact).max()))


def decimate(rig, name, margin):
    """Graph Editor ▸ Key ▸ Decimate (Error Margin) on one bone's rotation curves, headless."""
    graph_op(rig, "decimate", bone_path_prefix(name) + "rotation_quaternion", mode="ERROR", remove_error_margin=margin)


def best_decimate(rig, name, tc, exact, steps=12):
    lo, hi = np.log(1e-7), np.log(1e-1)
    best = None
    for _ in range(steps):
        mid = 0.5 * (lo + hi)
        op("bake", rig, bones=[{"name": name}], tolerance_deg=0.0)
        decimate(rig, name, float(np.exp(mid)))
        err, keys = error_deg(rig, name, tc, exact), len(bone_curves(rig, name)[0].keyframe_points)
        if err <= TOL:
            lo = mid
            best = (keys, err) if best is None or keys < best[0] else best
        else:
            hi = mid
    op("restore_keys", rig, bones=[{"name": name}])
    return best


def timed(fn, runs=3):
    out = []
    for _ in range(runs):
        t0 = time.perf_counter()
        fn()
        out.append(time.perf_counter() - t0)
    return statistics.median(out)


def main(n_bones=60, n_frames=1000, times_only=False):
    addon.register()
    rig, frames = build(n_bones, n_frames)
    t0 = time.perf_counter()
    op("capture_keys", rig, selected_bones=True)
    capture_s = time.perf_counter() - t0

    def ours():
        op("bake", rig, selected_bones=True, tolerance_deg=0.0)
        op("restore_keys", rig, selected_bones=True)

    def restore_only():
        op("bake", rig, selected_bones=True, tolerance_deg=0.0)
        t = time.perf_counter()
        op("restore_keys", rig, selected_bones=True)
        return time.perf_counter() - t
    restore_s = restore_only()
    ours_s = timed(ours) - restore_s
    measure, measure_all = rotation_keys.measure_error_deg, batch.measure_errors_deg
    rotation_keys.measure_error_deg = lambda *a, **kw: 0.0          # the keying alone
    batch.measure_errors_deg = lambda measures: [0.0] * len(measures)
    try:
        keying_s = timed(ours) - restore_s
    finally:
        rotation_keys.measure_error_deg, batch.measure_errors_deg = measure, measure_all
    user = rig.animation_data.action

    def native():
        with bpy.context.temp_override(active_object=rig, object=rig, selected_objects=[rig],
                                       selected_pose_bones=list(rig.pose.bones)):
            bpy.ops.nla.bake(frame_start=1, frame_end=n_frames, only_selected=True, visual_keying=True,
                             bake_types={"POSE"}, channel_types={"ROTATION"})
        baked = rig.animation_data.action
        rig.animation_data.action = user
        if baked is not user:
            bpy.data.actions.remove(baked)
    native_s = timed(native)
    t0 = time.perf_counter()
    op("bake", rig, selected_bones=True, tolerance_deg=TOL)
    sparse_s = time.perf_counter() - t0
    ours_keys = {pb.name: pb.qflight.last_keys for pb in rig.pose.bones}
    op("restore_keys", rig, selected_bones=True)
    print(f"\nBlender {bpy.app.version_string}, {n_bones} bones × {n_frames} frames, all selected")
    print("\n| | time |\n|---|---|")
    print(f"| Capture Key Poses, selected bones | {capture_s * 1e3:.0f} ms |")
    print(f"| `qflight.bake`, selected bones, SQUAD, every frame (keying, measuring) | {ours_s * 1e3:.0f} ms |")
    print(f"| the same, keying alone (no error measurement) | {keying_s * 1e3:.0f} ms |")
    print(f"| `nla.bake` (Bake Action), pose, only selected, rotation, visual keying | {native_s * 1e3:.0f} ms "
          f"({native_s / ours_s:.1f}× the whole bake, {native_s / keying_s:.1f}× the keying) |")
    print(f"| `qflight.bake`, selected bones, sparse at {TOL}° | {sparse_s * 1e3:.0f} ms |", flush=True)
    if times_only:
        addon.unregister()
        return
    tc = core.sample_grid(frames, CHECK)
    rows = []
    for pb in rig.pose.bones:
        poses = np.array([tuple(p.rotation) for p in pb.qflight.keys])
        exact = core.sample(poses, frames, tc)
        op("bake", rig, bones=[{"name": pb.name}], tolerance_deg=TOL)
        ours_err = error_deg(rig, pb.name, tc, exact)
        op("restore_keys", rig, bones=[{"name": pb.name}])
        dec = best_decimate(rig, pb.name, tc, exact)
        rows.append((pb.name, ours_keys[pb.name], ours_err, dec[0], dec[1]))
        print(f"{pb.name}: ours {ours_keys[pb.name]} keys ({ours_err:.4f}°), Decimate {dec[0]} keys ({dec[1]:.4f}°)",
              flush=True)
    ours_k, dec_k = np.array([r[1] for r in rows]), np.array([r[3] for r in rows])
    print(f"\n| keys per bone at {TOL}° | ours | Decimate on our dense bake |\n|---|---|---|")
    print(f"| total over {n_bones} bones | {ours_k.sum()} | {dec_k.sum()} |")
    print(f"| per bone: min / median / max | {ours_k.min()} / {int(np.median(ours_k))} / {ours_k.max()} "
          f"| {dec_k.min()} / {int(np.median(dec_k))} / {dec_k.max()} |")
    print(f"| bones where ours has more keys | {int((ours_k > dec_k).sum())} | |")
    print(f"| largest error | {max(r[2] for r in rows):.4f}° | {max(r[4] for r in rows):.4f}° |")
    addon.unregister()


if __name__ == "__main__":
    numbers = [int(a) for a in sys.argv[1:] if a.isdigit()]
    main(*numbers[:2], times_only="--times" in sys.argv)

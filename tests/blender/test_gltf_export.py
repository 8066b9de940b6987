"""glTF export with the flights exact (issue 25): the written file played by the core's glTF evaluator
(addon/core/gltf_curves.py, through addon/blender/gltf/gltf_file.py) against Blender's own playback,
read here with mathutils (the depsgraph's world matrices; bpy_extras' axis conversion to +Y up and the
camera correction as the exporter applies them), at 10 samples a frame."""

import math
import os

import bpy
import numpy as np
import pytest
from bpy_extras.io_utils import axis_conversion
from mathutils import Matrix, Quaternion

from addon.blender.gltf import gltf_file
from addon.blender.operations import bake as bake_op, gltf as gltf_op, targets as targets_lib
from addon.core import gltf_curves
from addon.samples.scenes import build_sample

BONES = {"shoulder_swing": ["UpperArm"]}
# (sample, the node whose world rotation is held against Blender's, its kind)
NODES = {"gimbal_dive": [("Camera", "CAMERA")], "shoulder_swing": [("UpperArm", "BONE")],
         "camera_crane": [("Arm", "BONE"), ("Camera", "CAMERA")]}
_CONV = axis_conversion(to_forward="-Z", to_up="Y").to_4x4()
_CORRECTION = Quaternion((math.sqrt(0.5), -math.sqrt(0.5), 0.0, 0.0))


def baked(name):
    scene, obj = build_sample(name, bpy.context.scene)
    bpy.context.window.scene = scene
    targets = targets_lib.resolve(obj, BONES.get(name, ()))
    result = bake_op.op(targets, None)
    assert not result.refused
    return scene, targets, result


def blender_world(scene, name, kind, frames):
    """World rotations (w, x, y, z) of the object or bone ``name`` in glTF's axes, from the depsgraph."""
    out = []
    for f in frames:
        scene.frame_set(int(math.floor(f)), subframe=float(f - math.floor(f)))
        dg = bpy.context.evaluated_depsgraph_get()
        if kind == "BONE":
            rig = next(o for o in scene.objects if o.type == "ARMATURE").evaluated_get(dg)
            m = rig.matrix_world @ rig.pose.bones[name].matrix
        else:
            m = bpy.data.objects[name].evaluated_get(dg).matrix_world
        q = (_CONV @ m @ _CONV.inverted()).to_quaternion() @ _CORRECTION   # bones turn like cameras
        out.append(tuple(q))
    return np.array(out)


def played_deg(path, scene, name, frames):
    """Largest angle (degrees) between the file, played by the core evaluator, and Blender."""
    g = gltf_file.read(path)
    fps = scene.render.fps / scene.render.fps_base
    worst = 0.0
    for node_name, kind in NODES[name]:
        node = g.find_node(node_name)
        anim = g.animation_of(g.find_node(NODES[name][0][0]), f"{'Rig' if kind == 'BONE' or name == 'camera_crane' else 'Camera'} Flight")
        m = g.world_matrices(node, anim, frames / fps)
        ours = np.array([tuple(Matrix(r[:3, :3].tolist()).to_quaternion()) for r in m])
        worst = max(worst, float(gltf_curves.angle_deg(ours, blender_world(scene, node_name, kind, frames)).max()))
    return worst


def _frames(targets):
    keys = sorted(p.frame for p in targets[0].settings.keys)
    return np.linspace(keys[0], keys[-1], int(round((keys[-1] - keys[0]) * 10)) + 1)


@pytest.mark.parametrize("name", ["gimbal_dive", "shoulder_swing", "camera_crane"])
def test_cubicspline_with_the_flights_own_keys_plays_what_blender_plays(registered, tmp_path, name):
    scene, targets, bake = baked(name)
    path = str(tmp_path / f"{name}.glb")
    result = gltf_op.op([], gltf_op.GltfOptions(path))
    assert not result.problems, result.problems
    (check,) = result.checks
    own = bake.results[0].rotation_keys
    assert check.interpolation == "CUBICSPLINE" and check.keys == own and check.opposite == 0
    assert check.largest_deg < 0.001
    assert played_deg(path, scene, name, _frames(targets)) < 0.001           # the test's own Blender side
    assert result.written[0]["stock_samples"] > own                       # the exporter sampled every frame


@pytest.mark.parametrize("name", ["gimbal_dive", "camera_crane"])
def test_linear_stays_within_the_bakes_tolerance(registered, tmp_path, name):
    scene, targets, bake = baked(name)
    path = str(tmp_path / f"{name}.gltf")
    result = gltf_op.op([], gltf_op.GltfOptions(path, linear=True))
    (check,) = result.checks
    tol = targets[0].settings.tolerance_deg
    assert check.interpolation == "LINEAR" and check.opposite == 0 and check.keys == result.written[0]["keys"]
    assert check.largest_deg < tol
    assert played_deg(path, scene, name, _frames(targets)) < tol
    assert gltf_file.read(path).doc["buffers"][0]["uri"].startswith("data:")    # one file


def test_the_stock_exporter_is_far_off_with_always_sample_off_and_off_between_frames_with_it(registered, tmp_path):
    scene, targets, bake = baked("gimbal_dive")
    frames = _frames(targets)
    off = str(tmp_path / "stock_off.glb")
    assert not gltf_op.op([], gltf_op.GltfOptions(off, exact=False, always_sample=False)).refused
    assert played_deg(off, scene, "gimbal_dive", frames) > 90                 # glTF-Blender-IO #1072
    stock = str(tmp_path / "stock.glb")
    assert not gltf_op.op([], gltf_op.GltfOptions(stock, exact=False)).refused
    checked = gltf_op.check_op([], gltf_op.CheckOptions(stock))
    (c,) = checked.checks
    assert c.keys == 97 and c.interpolation == "LINEAR" and c.largest_deg > 0.01 and c.opposite >= 1
    ours = str(tmp_path / "ours.glb")
    mine = gltf_op.op([], gltf_op.GltfOptions(ours))
    assert mine.animation_bytes < checked.animation_bytes


def test_keys_with_handles_off_thirds_are_refitted_and_say_what_it_cost(registered, tmp_path):
    scene, targets, bake = baked("gimbal_dive")
    target = targets[0]
    for fc in target.own(target.curves(), "rotation_quaternion"):
        for kp in fc.keyframe_points:                    # the sparse fit's λ ≠ 1: handles 0.6 of a third
            kp.handle_left_type = kp.handle_right_type = "FREE"
            kp.handle_left = kp.co + (kp.handle_left - kp.co) * 0.6
            kp.handle_right = kp.co + (kp.handle_right - kp.co) * 0.6
        fc.update()
    result = gltf_op.op([], gltf_op.GltfOptions(str(tmp_path / "refit.glb")))
    (check,) = result.checks
    note = result.written[0]["note"]
    assert note.startswith("refitted") and any("refitted" in p.sentence for p in result.warnings)
    assert check.keys == bake.results[0].rotation_keys + result.written[0]["added"]
    assert check.largest_deg < target.settings.tolerance_deg


def test_bad_outputs_are_refused_in_one_line_and_nothing_is_half_written(registered, tmp_path):
    baked("gimbal_dive")
    folder = tmp_path / "out.glb"
    folder.mkdir()
    r = gltf_op.op([], gltf_op.GltfOptions(str(folder)))
    assert r.refused and "folder" in r.refusal.sentence and len(r.refusal.sentence) <= 200
    assert gltf_op.op([], gltf_op.GltfOptions(str(tmp_path / "x.fbx"))).refused
    locked = tmp_path / "locked"
    locked.mkdir()
    os.chmod(locked, 0o500)
    try:
        if not os.access(locked, os.W_OK):                  # root writes anyway
            r = gltf_op.op([], gltf_op.GltfOptions(str(locked / "a.glb")))
            assert r.refused and "not writable" in r.refusal.sentence
    finally:
        os.chmod(locked, 0o700)
    old = tmp_path / "old.glb"
    old.write_bytes(b"old")
    lamp = bpy.data.objects.new("Lamp", None)
    bpy.context.scene.collection.objects.link(lamp)
    from addon.blender.animation.target import Target
    r = gltf_op.op([Target(lamp)], gltf_op.GltfOptions(str(old)))
    assert r.refused and "no baked flight" in r.refusal.sentence
    assert old.read_bytes() == b"old" and sorted(os.listdir(tmp_path)) == ["locked", "old.glb", "out.glb"]


def test_a_scene_without_flights_exports_as_the_stock_exporter_and_says_so(registered, tmp_path):
    build_sample("gimbal_dive", bpy.context.scene)
    r = gltf_op.op([], gltf_op.GltfOptions(str(tmp_path / "plain.glb")))
    assert not r.refused and any("no baked flights" in w.sentence for w in r.warnings)
    s = gltf_op.op([], gltf_op.GltfOptions(str(tmp_path / "stock.glb"), exact=False))
    assert (tmp_path / "plain.glb").read_bytes() == (tmp_path / "stock.glb").read_bytes()
    assert r.animation_bytes == s.animation_bytes and not r.checks


def test_the_exporter_sidebar_section_is_registered_and_removed(tmp_path):
    import addon
    import io_scene_gltf2
    layouts = getattr(io_scene_gltf2, "exporter_extension_layout_draw", None)
    addon.register()
    try:
        assert hasattr(bpy.context.scene, "qflight_gltf") and bpy.context.scene.qflight_gltf.enabled
        if layouts is not None:
            assert "Quaternion Flight" in layouts
        assert addon.glTF2ExportUserExtension.__name__ == "glTF2ExportUserExtension"
    finally:
        addon.unregister()
    assert layouts is None or "Quaternion Flight" not in layouts
    assert not hasattr(bpy.types.Scene, "qflight_gltf")


def test_linear_keeps_a_chain_of_flights_within_the_tolerance_in_world_space(registered, tmp_path, monkeypatch):
    """arm_wave: the Forearm's world rotation carries the UpperArm's Linear error too; each keeps its
    share, and the export says so where a file plays farther off than the tolerance."""
    from addon.blender.gltf import extension
    scene, rig = build_sample("arm_wave", bpy.context.scene)
    bpy.context.window.scene = scene
    targets = targets_lib.resolve(rig, ["UpperArm", "Forearm"])
    assert not bake_op.op(targets, None).refused
    tol = targets[1].settings.tolerance_deg
    path = str(tmp_path / "arm_wave.glb")
    result = gltf_op.op([], gltf_op.GltfOptions(path, linear=True))
    assert not result.problems, result.problems
    assert {c.name for c in result.checks} == {t.name for t in targets}
    g = gltf_file.read(path)
    fps = scene.render.fps / scene.render.fps_base
    frames = _frames(targets[1:])
    node = g.find_node("Forearm")
    anim = g.animation_of(node, f"{rig.name} Flight")
    m = g.world_matrices(node, anim, frames / fps)
    ours = np.array([tuple(Matrix(r[:3, :3].tolist()).to_quaternion()) for r in m])
    assert gltf_curves.angle_deg(ours, blender_world(scene, "Forearm", "BONE", frames)).max() < tol
    # each flight keeping the whole tolerance: the chain adds up past it, and the export says so
    monkeypatch.setattr(extension, "_chain", lambda flight, flights: 1)
    again = gltf_op.op([], gltf_op.GltfOptions(str(tmp_path / "alone.glb"), linear=True))
    said = [p.sentence for p in again.problems]
    worst = max(c.largest_deg for c in again.checks)
    assert worst > tol and any("the file plays up to" in s and f"above {tol:g}°" in s for s in said), said

"""Fix Quaternion Flips where the quaternion keys are in NLA strips: fixed in the strip's action where
Blender's blending is blind to a key's sign, refused by name (one line, nothing changed) where it is not.
Oracle: the depsgraph's world matrices (mathutils) at the keys' scene times, the travel Blender's own
evaluation takes between them, and the strip action's stored keys (numpy)."""

import bpy
import numpy as np
import pytest

from addon.blender.animation import actions
from conftest import run_cli
from fidelity_oracle import angle_deg, refused, state, world
from flight_scene import curve_snapshot, run
from test_flips import flipped, travel

START, SCALE = 11, 1.5
TIMES = (11.0, 47.0, 83.0)                     # the keys at 1, 25, 49, played from frame 11 at 1.5 times length


def pushed(name="Obj", signs=(1, -1, -1), **strip_settings):
    """``flipped()``'s keys pushed into NLA track 'Beneath' strip 'Keys' (from START, SCALE), no active action."""
    obj = flipped(name, signs)
    ad = obj.animation_data
    track = ad.nla_tracks.new()
    track.name = "Beneath"
    strip = track.strips.new("Keys", START, ad.action)
    strip.scale = SCALE
    for k, v in strip_settings.items():
        setattr(strip, k, v)
    ad.action = None
    return obj, strip


def strip_keys(strip):
    slot = getattr(strip, "action_slot", None)
    curves = actions.action_fcurves(strip.action, slot.identifier if slot else None)
    return curve_snapshot([fc for fc in curves if fc.data_path == "rotation_quaternion"])


def dots(keys):
    """Dot products of neighbouring stored keys (numpy, float64 of the float32 values)."""
    q = np.array([np.array(keys[("rotation_quaternion", i)][0], dtype=np.float32)[1::2] for i in range(4)],
                 dtype=np.float64).T
    return np.einsum("ij,ij->i", q[1:], q[:-1])


def keyed_values(signs):
    """``flipped()``'s stored W, X, Y, Z key values (3, 4) with ``signs``."""
    obj = flipped("Source", signs)
    keys = curve_snapshot(actions.object_fcurves(obj))
    bpy.data.objects.remove(obj)
    return np.array([keys[("rotation_quaternion", i)][0][1::2] for i in range(4)]).T


def rotations(obj, times):
    return [m.to_quaternion() for m in world(obj, times)]


def same_rotations(a, b):
    return max(angle_deg(p, q) for p, q in zip(a, b)) < 1e-4


@pytest.mark.parametrize("blend,repeat,over", [("REPLACE", 1.0, False), ("COMBINE", 1.0, False),
                                               ("REPLACE", 2.0, False), ("REPLACE", 1.0, True)])
def test_keys_in_a_strip_are_fixed_in_its_action(registered, capfd, blend, repeat, over):
    """``over``: beneath an action that keys only the location (and adds it): it leaves the rotation be."""
    obj, strip = pushed(blend_type=blend, repeat=repeat)
    if over:
        for f, x in ((1, 0.0), (49, 2.0)):
            obj.location.x = x
            obj.keyframe_insert("location", frame=f)
        obj.animation_data.action_blend_type = "ADD"
    period = TIMES[-1] - TIMES[0]
    times = sorted({t + r * period for r in range(int(repeat)) for t in TIMES})
    at_keys = rotations(obj, times)
    assert dots(strip_keys(strip))[0] < 0 and travel(obj, *TIMES[:2]) > 250       # Blender: the long way
    keyed = strip_keys(strip)
    capfd.readouterr()
    bpy.ops.ed.undo_push(message="keyed")
    assert run("fix_flips", obj) == {"FINISHED"}
    bpy.ops.ed.undo_push(message="fixed")
    negated = [t for t in times if t != TIMES[0]]                  # the keys at 25 and 49, wherever played
    shown = ", ".join(f"{t:g}" for t in negated)
    assert f"Fixed the quaternion flips of 'Obj': negated the keys at frames {shown}" in capfd.readouterr().out
    assert (obj.animation_data.action is not None) == over and strip.action.name == "ObjAction"
    assert (dots(strip_keys(strip)) > 0).all()
    assert same_rotations(rotations(obj, times), at_keys)
    for r in range(int(repeat)):                                   # each play of the strip: the short way
        for a, b in zip(TIMES, TIMES[1:]):                         # (a repeat starts over at its last key)
            a, b = a + r * period, b + r * period - (0.25 if r < repeat - 1 and b == TIMES[-1] else 0.0)
            assert travel(obj, a, b) < angle_deg(*rotations(obj, (a, b))) + 10
    bpy.ops.ed.undo()
    assert strip_keys(bpy.data.objects["Obj"].animation_data.nla_tracks[0].strips[0]) == keyed     # undoable


def test_an_action_over_strips_is_fixed_and_the_strips_kept(registered):
    """Replace at influence 1: the action hides the strip's quaternion beneath, which stays as it is."""
    obj, strip = pushed()
    beneath = strip_keys(strip)
    for f, q in zip((1, 25, 49), keyed_values((1, 1, -1))):
        obj.rotation_quaternion = q
        obj.keyframe_insert("rotation_quaternion", frame=f)
    at_keys = rotations(obj, (1, 25, 49))
    assert travel(obj, 25, 49) > 250
    assert run("fix_flips", obj) == {"FINISHED"}
    assert strip_keys(strip) == beneath
    assert (dots(curve_snapshot(actions.object_fcurves(obj))) > 0).all()
    assert same_rotations(rotations(obj, (1, 25, 49)), at_keys)
    assert travel(obj, 25, 49) < 50


def _active_over_strip(blend, influence, path="rotation_quaternion"):
    """A flipped active action that the NLA blends with ``blend`` at ``influence`` over a strip of ``path``."""
    obj = bpy.data.objects.new("Obj", None)
    bpy.context.scene.collection.objects.link(obj)
    obj.keyframe_insert(path, frame=1)
    ad = obj.animation_data
    track = ad.nla_tracks.new()
    track.name = "Beneath"
    track.strips.new("Keys", 1, ad.action)
    ad.action = None
    obj.rotation_mode = "QUATERNION"
    for f, q in zip((1, 25, 49), keyed_values((1, -1, -1))):
        obj.rotation_quaternion = q
        obj.keyframe_insert("rotation_quaternion", frame=f)
    ad.action_blend_type, ad.action_influence = blend, influence
    return obj


def _shared():
    obj, strip = pushed()
    other = bpy.data.objects.new("Other", None)
    bpy.context.scene.collection.objects.link(other)
    other.animation_data_create().nla_tracks.new().strips.new("Theirs", 1, strip.action)
    return obj


REFUSED = {
    "action_add": (lambda: _active_over_strip("ADD", 1.0),
                   "the action of 'Obj' blends (Add, influence 1) over NLA track 'Beneath': negating its keys would "
                   "change the blended rotation; Fix Quaternion Flips needs Replace at influence 1"),
    "action_half_over_location": (lambda: _active_over_strip("REPLACE", 0.5, "location"),
                                  "the action of 'Obj' blends (Replace, influence 0.5) over NLA track 'Beneath'"),
    "strip_add": (lambda: pushed(blend_type="ADD")[0],
                  "NLA track 'Beneath' strip 'Keys' of 'Obj' blends (Add): negating its keys would change the "
                  "blended rotation; Fix Quaternion Flips needs Replace or Combine at full influence"),
    "strip_influence": (lambda: pushed(use_animated_influence=True)[0],
                        "NLA track 'Beneath' strip 'Keys' of 'Obj' blends (animated influence)"),
    "strip_blend_in": (lambda: pushed(blend_in=6.0)[0],
                       "NLA track 'Beneath' strip 'Keys' of 'Obj' blends (blends in 6, out 0 frames)"),
    "shared": (_shared, "the action 'ObjAction' of NLA track 'Beneath' strip 'Keys' is also used by 'Other': Fix "
                        "Quaternion Flips edits only an action 'Obj' alone uses; make it single-user first"),
}


@pytest.mark.parametrize("case", sorted(REFUSED))
def test_blends_that_see_a_keys_sign_and_shared_strip_actions_are_refused(registered, case):
    make, message = REFUSED[case]
    obj = make()
    strips = [s for t in obj.animation_data.nla_tracks for s in t.strips]
    before = [strip_keys(s) for s in strips], rotations(obj, range(1, 90, 4))
    with pytest.raises(RuntimeError) as said:
        run("fix_flips", obj)
    line = str(said.value).strip().removeprefix("Error: ")
    assert line.startswith(message) and "\n" not in line and len(line) <= 200, line
    refused(obj, "fix_flips", message)                               # nothing changed: the object's state,
    assert [strip_keys(s) for s in strips] == before[0]              # the strips' keys, its turn at every frame
    assert same_rotations(rotations(obj, range(1, 90, 4)), before[1])


def test_cli_fixes_a_strip_and_refuses_a_blended_one_in_one_line(registered, tmp_path):
    pushed()
    pushed("Added", blend_type="ADD")
    src, dst = tmp_path / "in.blend", tmp_path / "out.blend"
    bpy.ops.wm.save_as_mainfile(filepath=str(src))
    before = state(bpy.data.objects["Added"])
    done = run_cli(["fix-flips", "--blend", str(src), "--object", "Obj", "--save", str(dst)], tmp_path / "user")
    assert done.returncode == 0, done.stderr
    assert "fixed the quaternion flips of 'Obj': negated the keys at frames 47, 83" in done.stdout + done.stderr
    bad = run_cli(["fix-flips", "--blend", str(src), "--object", "Added"], tmp_path / "user")
    assert bad.returncode == 1
    assert bad.stderr.strip().splitlines() == [
        "qflight fix-flips: error: NLA track 'Beneath' strip 'Keys' of 'Added' blends (Add): negating its keys "
        "would change the blended rotation; Fix Quaternion Flips needs Replace or Combine at full influence"]
    bpy.ops.wm.open_mainfile(filepath=str(dst))
    assert (dots(strip_keys(bpy.data.objects["Obj"].animation_data.nla_tracks[0].strips[0])) > 0).all()
    assert state(bpy.data.objects["Added"]) == before

"""One scene per feature of Blender's transform stack, and what a bake must do with it.

Each ``case_*`` builds a scene in the current file and returns a :class:`Case`: the
user's object, the refusal or warnings the bake must give (their exact text), whether
the bake re-paths the location, and other objects that must not move.
"""

import math

import bpy
from mathutils import Euler, Quaternion

from addon.blender.animation import actions

SLOTTED = bpy.app.version >= (4, 4, 0)
KEYS = (1.0, 12.0, 25.0, 40.0)
EULERS = ((10, 20, 30), (60, -30, 80), (100, 40, 150), (80, 10, 200))       # degrees, XYZ values


def new_object(name, kind="CAMERA"):
    data = {"CAMERA": lambda: bpy.data.cameras.new(name), "MESH": lambda: bpy.data.meshes.new(name),
            "LIGHT": lambda: bpy.data.lights.new(name, "POINT"), "EMPTY": lambda: None}[kind]()
    obj = bpy.data.objects.new(name, data)
    bpy.context.scene.collection.objects.link(obj)
    return obj


def key(obj, path, frame, value, index=-1):
    if index < 0:
        setattr(obj, path, value)
    else:
        getattr(obj, path)[index] = value
    obj.keyframe_insert(path, index=index, frame=frame)


def euler_keyed(name="Obj", mode="XYZ", kind="CAMERA", frames=KEYS, indices=(0, 1, 2)):
    obj = new_object(name, kind)
    obj.rotation_mode = mode
    obj.location = (1.0, -2.0, 3.0)
    for f, e in zip(frames, EULERS):
        for i in indices:
            key(obj, "rotation_euler", f, math.radians(e[i]), i)
    return obj


def quats_of(mode="XYZ"):
    return [Euler([math.radians(a) for a in e], mode).to_quaternion() for e in EULERS]


class Case:
    """What a feature's scene must do: the outcome, its messages, what else must not move."""

    def __init__(self, obj, refuse=None, warn=(), relocated=False, others=(), capture_refuse=None,
                 capture_warn=(), compare_warn=(), euler_order="XYZ", compare_refuse=None, sheared=False,
                 add_refused=True):
        self.obj, self.refuse, self.warn, self.relocated = obj, refuse, tuple(warn), relocated
        self.others, self.capture_refuse, self.capture_warn = tuple(others), capture_refuse, tuple(capture_warn)
        self.compare_warn, self.euler_order = tuple(compare_warn), euler_order
        # compare_refuse: Compare's refusal; sheared: a non-uniform parent scale shears the
        # object as it turns, so its world scale is compared at the key times only
        self.compare_refuse, self.sheared, self.add_refused = compare_refuse, sheared, add_refused
        self.key_times = sorted({kp.co[0] for fc in actions.object_fcurves(obj) for kp in fc.keyframe_points}) \
            if capture_refuse is None else list(KEYS)


def case_euler(order):
    return lambda tmp: Case(euler_keyed(mode=order), euler_order=order)


def case_axis_angle(tmp):
    obj = new_object("Obj")
    obj.rotation_mode = "AXIS_ANGLE"
    obj.delta_rotation_quaternion = Quaternion((0, 0, 1), 0.7)      # unused in axis-angle mode
    for f, q in zip(KEYS, quats_of()):
        axis, angle = q.to_axis_angle()
        key(obj, "rotation_axis_angle", f, (angle, *axis))
    return Case(obj)


def case_quaternion(tmp):
    obj = new_object("Obj")
    obj.rotation_mode = "QUATERNION"
    prev = None
    for f, q in zip(KEYS, quats_of()):
        if prev is not None:
            q.make_compatible(prev)
        key(obj, "rotation_quaternion", f, q)
        prev = q
    return Case(obj)


def case_euler_delta(tmp):
    obj = euler_keyed(mode="YXZ")
    obj.delta_rotation_euler = [math.radians(a) for a in (20, -10, 35)]
    obj.delta_rotation_quaternion = Quaternion((1, 0, 0), 1.1)     # unused in Euler mode: must come back
    obj.delta_location = (0.5, 1.5, -1.0)
    obj.delta_scale = (1.0, 1.5, 1.0)
    return Case(obj, euler_order="YXZ")


def case_quaternion_delta(tmp):
    obj = case_quaternion(tmp).obj
    obj.delta_rotation_quaternion = Quaternion((0.3, 1, 0.2), 0.9)
    obj.delta_rotation_euler = (0.4, 0.1, 0.2)                         # unused in quaternion mode
    return Case(obj)


def add_driver(obj, path, index, expression):
    d = obj.driver_add(path, index)
    d.driver.type = "SCRIPTED"
    d.driver.expression = expression
    return d


def case_driver(tmp):
    obj = euler_keyed(indices=(0, 2))
    add_driver(obj, "rotation_euler", 1, "frame * 0.03")
    add_driver(obj, "location", 2, "2.0 + frame * 0.1")             # not rotation: kept everywhere
    return Case(obj, warn=[r"the driver on rotation_euler[1] no longer applies after the bake"],
                compare_warn=["the twins leave out the driver on rotation_euler[1]"])


def case_driver_on_quaternion(tmp):
    obj = case_quaternion(tmp).obj
    add_driver(obj, "rotation_quaternion", 1, "0.2 + frame * 0.001")
    return Case(obj, refuse="a driver on rotation_quaternion[1] of 'Obj' would override what the bake writes "
                            "and move the key poses: remove or mute the driver first",
                compare_warn=["the twins leave out the driver on rotation_quaternion[1]"])


def case_driven_delta(tmp):
    obj = euler_keyed()
    add_driver(obj, "delta_rotation_euler", 2, "frame * 0.01")
    return Case(obj, refuse="a driver on delta_rotation_euler[2] of 'Obj' would override what the bake writes",
                compare_warn=["the twins leave out the driver on delta_rotation_euler[2]"])


def case_driver_over_location_keys(tmp):
    obj = euler_keyed()
    for f, x in zip(KEYS, (0.0, 2.0, -1.0, 3.0)):
        key(obj, "location", f, x, 0)
    add_driver(obj, "location", 0, "frame * 0.1")                    # the driver wins, before and after
    return Case(obj, warn=["the driver on location[0] overrides the baked location path"])


def _to_nla(obj, path, values, index=-1):
    """Key ``path`` at KEYS into an action and push it into an NLA strip beneath."""
    for f, v in zip(KEYS, values):
        key(obj, path, f, v, index)
    ad = obj.animation_data
    action = ad.action
    track = ad.nla_tracks.new()
    track.name = "Beneath"
    track.strips.new("Beneath", 1, action)
    ad.action = None


def case_nla_location(tmp):
    obj = new_object("Obj")
    _to_nla(obj, "location", [(0, 0, 0), (5, 0, 1), (5, 5, 2), (0, 5, 0)])
    for f, e in zip(KEYS, EULERS):
        key(obj, "rotation_euler", f, [math.radians(a) for a in e])
    return Case(obj)


def case_nla_rotation(tmp, blend="REPLACE"):
    obj = new_object("Obj")
    _to_nla(obj, "rotation_euler", [math.radians(a) for a in (0, 30, -20, 45)], index=0)
    for f, e in zip(KEYS, EULERS):
        key(obj, "rotation_euler", f, math.radians(e[2]), 2)
    obj.animation_data.action_blend_type = blend
    if blend != "REPLACE":
        return Case(obj, refuse="the action of 'Obj' blends (Add, influence 1) with rotation_euler[0] from NLA "
                                "track 'Beneath': a baked rotation would be blended too and miss the key poses",
                    compare_warn=["the twins replace the NLA rotation (rotation_euler[0])"])
    return Case(obj, warn=["NLA track 'Beneath' animates rotation_euler[0]: the baked rotation replaces its "
                           "motion between key poses"],
                compare_warn=["the twins replace the NLA rotation (rotation_euler[0])"])


def case_nla_location_under_keys(tmp):
    obj = case_nla_location(tmp).obj
    for f, z in zip(KEYS, (0.0, 1.0, 3.0, 2.0)):
        key(obj, "location", f, z, 2)
    return Case(obj, relocated=True, warn=["the baked location path overrides location[0], location[1] "
                                           "from NLA track 'Beneath'"])


def case_nla_only(tmp):
    obj = new_object("Obj")
    _to_nla(obj, "rotation_euler", [[math.radians(a) for a in e] for e in EULERS])
    strip = obj.animation_data.nla_tracks[0].strips[0]
    strip.frame_start = 5.0                      # moved: its keys are at 5, 16, 29, 44 in the scene
    obj.animation_data.nla_tracks[0].strips[0].scale = 1.0
    case = Case(obj, warn=["NLA track 'Beneath' animates rotation_euler[0], rotation_euler[1], rotation_euler[2]"],
                compare_warn=["the twins replace the NLA rotation (rotation_euler[0], rotation_euler[1], "
                              "rotation_euler[2])"])
    case.key_times = [5.0, 16.0, 29.0, 44.0]
    return case


def case_partial(tmp):
    obj = euler_keyed(indices=(0, 2))
    obj.rotation_euler[1] = math.radians(25)
    for f, y in zip(KEYS, (0.0, 2.0, -1.0, 3.0)):
        key(obj, "location", f, y, 1)
    return Case(obj, relocated=True)


def case_static(tmp):
    obj = euler_keyed(mode="ZXY", indices=(2,))
    obj.rotation_euler[0], obj.rotation_euler[1] = math.radians(30), math.radians(-15)
    obj.scale = (1.0, 2.0, 0.5)
    obj.location = (3.0, 4.0, 5.0)
    return Case(obj, euler_order="ZXY")


def case_parent(tmp):
    parent = new_object("Parent", "EMPTY")
    parent.location, parent.rotation_euler = (2, 0, 1), (0.3, 0, 0.5)
    obj = euler_keyed()
    obj.parent = parent
    bpy.context.view_layer.update()              # else matrix_world is still the identity
    obj.matrix_parent_inverse = parent.matrix_world.inverted()
    assert (obj.matrix_parent_inverse.translation.length > 1 and
            obj.matrix_parent_inverse.to_quaternion().angle > 0.5)     # a parent inverse that matters
    for f, (loc, rz) in zip((1, 20, 40), (((2, 0, 1), 0.5), ((4, 3, 1), 1.5), ((0, 6, 3), 2.5))):
        key(parent, "location", f, loc)
        key(parent, "rotation_euler", f, (0.3, 0.2 * f / 40, rz))
    return Case(obj, others=[parent])


def case_track(kind):
    def build(tmp):
        obj = euler_keyed()
        target = new_object("Target", "EMPTY")
        for f, loc in zip((1, 40), ((0, 10, 0), (10, 0, 2))):
            key(target, "location", f, loc)
        con = obj.constraints.new(kind)
        con.target = target
        label = {"TRACK_TO": "Track To", "DAMPED_TRACK": "Damped Track"}[kind]
        return Case(obj, warn=[f"constraints override the baked rotation: {label}"], others=[target],
                    compare_warn=[f"constraints override the rotation of 'Obj' ({label}): every twin turns alike"])
    return build


def case_fractional(tmp):
    return Case(euler_keyed(frames=(10.25, 20.75, 31.4, 40.5)))


def case_negative(tmp):
    return Case(euler_keyed(frames=(-20.0, -7.5, 0.0, 12.0)))


def case_fps_2997(tmp):
    sc = bpy.context.scene
    sc.render.fps, sc.render.fps_base = 30, 1.001
    return Case(euler_keyed())


def case_shared_action(tmp):
    obj = euler_keyed()
    other = new_object("Other")
    other.animation_data_create()
    other.animation_data.action = obj.animation_data.action
    if SLOTTED:
        other.animation_data.action_slot = obj.animation_data.action_slot
    return Case(obj, others=[other])


def case_slotted(tmp):
    other = euler_keyed("Other")
    obj = new_object("Obj")
    action = other.animation_data.action
    slot = action.slots.new(id_type="OBJECT", name="Obj")
    obj.animation_data_create()
    obj.animation_data.action = action
    obj.animation_data.action_slot = slot
    for f, e in zip(KEYS, EULERS):
        key(obj, "rotation_euler", f, [math.radians(-a) for a in e])
    assert obj.animation_data.action == action and len(action.slots) == 2
    return Case(obj, others=[other])


def linked_object(tmp):
    """An Euler-keyed object 'Lib' written to a library .blend in ``tmp`` and linked back
    into an empty file (with its action)."""
    src = euler_keyed("Lib")
    path = str(tmp / "lib.blend")
    bpy.data.libraries.write(path, {src, src.animation_data.action})
    bpy.ops.wm.read_homefile(use_empty=True)
    with bpy.data.libraries.load(path, link=True) as (_, dst):
        dst.objects = ["Lib"]
    obj = bpy.data.objects["Lib"]
    bpy.context.scene.collection.objects.link(obj)
    return obj


def case_linked(tmp):
    obj = linked_object(tmp)
    return Case(obj, capture_refuse="'Lib' is linked from a library and cannot be edited: make it local first")


def case_linked_action(tmp):
    src = euler_keyed("Lib")
    path = str(tmp / "lib.blend")
    bpy.data.libraries.write(path, {src.animation_data.action})
    bpy.ops.wm.read_homefile(use_empty=True)
    with bpy.data.libraries.load(path, link=True) as (_, dst):
        dst.actions = ["LibAction"]
    obj = new_object("Obj")
    obj.rotation_mode = "XYZ"
    obj.animation_data_create()
    obj.animation_data.action = bpy.data.actions["LibAction"]
    if SLOTTED:
        obj.animation_data.action_slot = obj.animation_data.action.slots[0]
    return Case(obj, capture_refuse="the action 'LibAction' of 'Obj' is linked from a library: "
                                    "make it local first")


def case_long_turn(tmp):
    obj = new_object("Obj")
    for f, z in zip((1.0, 30.0, 45.0), (0.0, 270.0, 300.0)):
        key(obj, "rotation_euler", f, (0.2, 0.0, math.radians(z)))
    # the flight now turns the 270° the user keyed (test_turns.py follows it): nothing to warn
    return Case(obj)


def case_kind(kind):
    return lambda tmp: Case(euler_keyed(kind=kind))


CASES = {**{f"euler_{o}": case_euler(o) for o in ("XYZ", "XZY", "YXZ", "YZX", "ZXY", "ZYX")},
         "axis_angle": case_axis_angle, "quaternion": case_quaternion, "euler_delta": case_euler_delta,
         "quaternion_delta": case_quaternion_delta, "driver": case_driver,
         "driver_on_quaternion": case_driver_on_quaternion, "nla_location": case_nla_location,
         "nla_rotation": case_nla_rotation, "nla_rotation_blended": lambda tmp: case_nla_rotation(tmp, "ADD"),
         "nla_only": case_nla_only,
         "nla_location_under_keys": case_nla_location_under_keys, "driven_delta": case_driven_delta,
         "driver_over_location_keys": case_driver_over_location_keys,
         "partial_keys": case_partial, "static_channels": case_static, "parent": case_parent,
         "track_to": case_track("TRACK_TO"), "damped_track": case_track("DAMPED_TRACK"),
         "fractional_keys": case_fractional, "negative_keys": case_negative, "fps_29_97": case_fps_2997,
         "shared_action": case_shared_action, "slotted_action": case_slotted, "linked_object": case_linked,
         "linked_action": case_linked_action, "long_turn": case_long_turn, "mesh": case_kind("MESH"),
         "light": case_kind("LIGHT")}

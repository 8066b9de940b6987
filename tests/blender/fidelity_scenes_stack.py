"""More of the transform stack for test_fidelity: constraints, NLA strip settings,
animated deltas and scale, bone and curve parents, F-curve modifiers and
extrapolation, keyed rotation mode, odd quaternion keys, mirrored objects, hidden
objects. Each builds a scene and returns a :class:`fidelity_scenes.Case`."""

import math

import bpy
from mathutils import Euler, Quaternion

from fidelity_scenes import KEYS, Case, case_quaternion, euler_keyed, key, new_object, _to_nla


def _target():
    target = new_object("Target", "EMPTY")
    for f, loc, rot in zip((1, 40), ((0, 10, 0), (10, 0, 2)), ((0.1, 0.2, 0.3), (0.8, -0.4, 1.9))):
        key(target, "location", f, loc)
        key(target, "rotation_euler", f, rot)
    return target


def _borrowed(label, mode):
    return (f"constraint '{label}' of 'Obj' uses the object's Euler order (Default, now {mode}); a bake puts the "
            "object in quaternion mode, where Default means XYZ and the constraint would turn it differently: "
            f"set the constraint's order to {mode} first")


def case_constraint(kind, label, mode="XYZ", influence=1.0, mute=False, refuse=False, **settings):
    def build(tmp):
        obj = euler_keyed(mode=mode)
        target = _target()
        con = obj.constraints.new(kind)
        if hasattr(con, "target"):
            con.target = target
        for k, v in settings.items():
            setattr(con, k, v)
        con.influence, con.mute = influence, mute
        if mute:
            return Case(obj, others=[target], euler_order=mode)
        note = f"constraints override the rotation of 'Obj' ({label}): every twin turns alike"
        if refuse:                               # the twins keep the order: Compare works
            return Case(obj, refuse=_borrowed(label, mode), others=[target], compare_warn=[note], euler_order=mode)
        return Case(obj, warn=[f"constraints override the baked rotation: {label}"], others=[target],
                    compare_warn=[f"constraints override the rotation of 'Obj' ({label}): every twin turns alike"],
                    euler_order=mode)
    return build


def case_follow_path(tmp):
    obj = euler_keyed()
    curve = bpy.data.curves.new("Path", "CURVE")
    spline = curve.splines.new("POLY")
    spline.points.add(2)
    for p, co in zip(spline.points, ((0, 0, 0, 1), (5, 2, 1, 1), (8, 8, 0, 1))):
        p.co = co
    curve.use_path = True
    path = bpy.data.objects.new("Path", curve)
    bpy.context.scene.collection.objects.link(path)
    con = obj.constraints.new("FOLLOW_PATH")
    con.target, con.use_curve_follow, con.use_fixed_location = path, True, True
    for f, o in zip((1, 40), (0.0, 1.0)):
        con.offset_factor = o
        con.keyframe_insert("offset_factor", frame=f)
    return Case(obj, warn=["constraints override the baked rotation: Follow Path"], others=[path],
                compare_warn=["constraints override the rotation of 'Obj' (Follow Path): every twin turns alike"])


def case_nla_strip(**settings):
    def build(tmp):
        obj = new_object("Obj")
        _to_nla(obj, "location", [(0, 0, 0), (5, 0, 1), (5, 5, 2), (0, 5, 0)])
        strip = obj.animation_data.nla_tracks[0].strips[0]
        for k, v in settings.items():
            setattr(strip, k, v)
        for f, e in zip(KEYS, ((10, 20, 30), (60, -30, 80), (100, 40, 150), (80, 10, 200))):
            key(obj, "rotation_euler", f, [math.radians(a) for a in e])
        return Case(obj)
    return build


def case_nla_two_strips(tmp):
    obj = new_object("Obj")
    _to_nla(obj, "location", [(0, 0, 0), (5, 0, 1), (5, 5, 2), (0, 5, 0)])
    track = obj.animation_data.nla_tracks.new()
    track.name = "Above"
    for f, v in zip(KEYS, (0.0, 2.0, -1.0, 3.0)):
        key(obj, "location", f, v, 2)
    above = obj.animation_data.action
    obj.animation_data.action = None
    strip = track.strips.new("Above", 1, above)
    strip.blend_type = "ADD"
    muted = obj.animation_data.nla_tracks.new()
    muted.name = "Muted"
    for f, v in zip(KEYS, (9.0, -9.0, 9.0, -9.0)):
        key(obj, "location", f, v, 0)
    act = obj.animation_data.action
    obj.animation_data.action = None
    muted.strips.new("Muted", 1, act)
    muted.mute = True
    for f, e in zip(KEYS, ((10, 20, 30), (60, -30, 80), (100, 40, 150), (80, 10, 200))):
        key(obj, "rotation_euler", f, [math.radians(a) for a in e])
    return Case(obj)


def case_delta_rotation_keyed(tmp):
    obj = euler_keyed()
    for f, z in zip((1, 40), (0.0, 0.8)):
        key(obj, "delta_rotation_euler", f, z, 2)
    msg = ("delta_rotation_euler[2] of 'Obj' is animated: {} carries the delta rotation over as one static value "
           "and would move the key poses; remove the delta's keys (or key the rotation instead) first")
    return Case(obj, refuse=msg.format("a bake"), compare_refuse=msg.format("Compare"))


def case_delta_euler_keyed_in_quaternion_mode(tmp):
    obj = case_quaternion(tmp).obj               # the Euler delta never applies in quaternion mode
    for f, z in zip((1, 40), (0.0, 0.8)):
        key(obj, "delta_rotation_euler", f, z, 2)
    case = Case(obj)
    case.key_times = list(KEYS)
    return case


def case_delta_quaternion_keyed_in_euler_mode(tmp):
    obj = euler_keyed()                          # unused now, but it would apply in the quaternion flight
    for f, w in zip((1, 40), (1.0, 0.8)):
        key(obj, "delta_rotation_quaternion", f, w, 0)
    msg = ("delta_rotation_quaternion[0] of 'Obj' is animated: {} carries the delta rotation over as one static "
           "value and would move the key poses")
    return Case(obj, refuse=msg.format("a bake"), compare_refuse=msg.format("Compare"))


def case_delta_location_keyed(tmp):
    obj = euler_keyed()
    for f, x in zip(KEYS, (0.0, 2.0, -1.0, 3.0)):
        key(obj, "location", f, x, 0)
    for f, z in zip((1, 30), (0.0, 2.0)):
        key(obj, "delta_location", f, z, 2)
    case = Case(obj, relocated=True)
    case.key_times = list(KEYS)                  # delta keys make no key pose
    return case


def case_scale_keyed(tmp):
    obj = euler_keyed()
    for f, s in zip((1, 25, 40), ((1, 1, 1), (2, 0.5, 1), (0.5, 1, 3))):
        key(obj, "scale", f, s)
    return Case(obj)


def case_parent_nonuniform(tmp):
    parent = new_object("Parent", "EMPTY")
    parent.scale, parent.rotation_euler = (1.0, 3.0, 0.5), (0.3, 0.2, 0.5)
    obj = euler_keyed()
    obj.parent = parent
    return Case(obj, others=[parent], sheared=True)


def case_parent_bone(tmp):
    arm_data = bpy.data.armatures.new("Rig")
    rig = bpy.data.objects.new("Rig", arm_data)
    bpy.context.scene.collection.objects.link(rig)
    bpy.context.view_layer.objects.active = rig
    bpy.ops.object.mode_set(mode="EDIT")
    bone = arm_data.edit_bones.new("Head")
    bone.head, bone.tail = (0, 0, 0), (0, 0, 2)
    bpy.ops.object.mode_set(mode="OBJECT")
    pb = rig.pose.bones["Head"]
    pb.rotation_mode = "XYZ"
    for f, r in zip((1, 40), ((0, 0, 0), (0.5, 0.3, 1.2))):
        pb.rotation_euler = r
        pb.keyframe_insert("rotation_euler", frame=f)
    obj = euler_keyed()
    obj.parent, obj.parent_type, obj.parent_bone = rig, "BONE", "Head"
    return Case(obj, others=[rig])


def case_modifier(kind, path="rotation_euler", index=1):
    def build(tmp):
        obj = euler_keyed()
        if path == "location":
            for f, x in zip(KEYS, (0.0, 2.0, -1.0, 3.0)):
                key(obj, "location", f, x, 0)
        from addon.blender.animation import actions
        fc = next(c for c in actions.object_fcurves(obj) if c.data_path == path and c.array_index == index)
        mod = fc.modifiers.new(kind)
        if kind == "NOISE":
            mod.strength, mod.scale = 0.5, 3.0
        label = {"NOISE": "Noise", "CYCLES": "Cycles"}[kind]
        return Case(obj, relocated=path == "location",
                    warn=[f"the {label} modifier on {path}[{index}] no longer applies after the bake: the baked "
                          "curve replaces its motion (the key poses keep it)"])
    return build


def case_extrapolation(kind, path="rotation_euler"):
    def build(tmp):
        obj = euler_keyed()
        if path == "location":
            for f, x in zip(KEYS, (0.0, 2.0, -1.0, 3.0)):
                key(obj, "location", f, x, 0)
        from addon.blender.animation import actions
        for fc in actions.object_fcurves(obj):
            if fc.data_path == path:
                fc.extrapolation = kind
        names = ("location[0] extrapolates" if path == "location" else
                 "rotation_euler[0], rotation_euler[1], rotation_euler[2] extrapolate")
        return Case(obj, relocated=path == "location",
                    warn=[f"{names} linearly beyond the keys: the bake holds the first and last key poses there"])
    return build


def case_constant(tmp):
    obj = euler_keyed()
    from addon.blender.animation import actions
    for fc in actions.object_fcurves(obj):
        for kp in fc.keyframe_points:
            kp.interpolation = "CONSTANT"
    return Case(obj)


def case_mode_keyed(tmp):
    obj = euler_keyed()
    obj.rotation_mode = "ZXY"
    obj.keyframe_insert("rotation_mode", frame=25)
    obj.rotation_mode = "XYZ"
    obj.keyframe_insert("rotation_mode", frame=1)
    turn = ("the animation turns 285° between frames 12 and 25: a key pose keeps only the short way (the key poses "
            "are 95° apart)")                    # the switch to ZXY at frame 25 turns it (mathutils agrees below)
    assert round(math.degrees(Euler([math.radians(a) for a in (60, -30, 80)]).to_quaternion().rotation_difference(
        Euler([math.radians(a) for a in (100, 40, 150)], "ZXY").to_quaternion()).angle)) == 95
    return Case(obj, capture_warn=[turn], warn=[turn, "the rotation mode of 'Obj' is keyed: the flight is in "
                                                "quaternion mode throughout"])


def case_mode_keyed_to_quaternion(tmp):
    obj = new_object("Obj")
    for f, e in zip(KEYS[:2], ((10, 20, 30), (60, -30, 80))):
        key(obj, "rotation_euler", f, [math.radians(a) for a in e])
    obj.rotation_mode = "QUATERNION"
    for f, q in zip(KEYS[2:], (Quaternion((0, 0.5, 1), 2.0), Quaternion((0.2, 0.2, 1), 2.3))):
        key(obj, "rotation_quaternion", f, q)
    obj.keyframe_insert("rotation_mode", frame=25)
    obj.rotation_mode = "XYZ"
    obj.keyframe_insert("rotation_mode", frame=1)
    return Case(obj, warn=["the rotation mode of 'Obj' is keyed: the flight is in quaternion mode throughout"])


def case_uneven_channels(tmp):
    obj = new_object("Obj")
    for f, v in zip((1, 10, 30), (0.1, 0.9, 0.3)):
        key(obj, "rotation_euler", f, v, 0)
    for f, v in zip((5, 30, 44), (0.4, -0.6, 1.2)):
        key(obj, "rotation_euler", f, v, 2)
    return Case(obj)


def case_quaternion_odd(tmp):
    obj = new_object("Obj")
    obj.rotation_mode = "QUATERNION"
    qs = [Quaternion((0.3, 1, 0.2), 0.4), Quaternion((1, 0.1, 0), 1.6), Quaternion((0, 0.5, 1), 2.5),
          Quaternion((0.2, 0.2, 1), 2.9)]
    for i, (f, q) in enumerate(zip(KEYS, qs)):
        q = q * (2.0 if i % 2 else 0.5)           # non-unit
        key(obj, "rotation_quaternion", f, -q if i == 2 else q)   # a hemisphere flip
    # Blender interpolates the components: through the flip the animation turns the long way
    # (mathutils on the depsgraph's frames agrees with the degrees the warnings name)
    from fidelity_oracle import angle_deg, world
    for (a, b), deg in zip(((12, 25), (25, 40)), (209, 317)):
        qs = [m.to_quaternion() for m in world(obj, range(a, b + 1))]
        assert round(sum(angle_deg(p, q) for p, q in zip(qs, qs[1:]))) == deg
    turns = [f"quaternion flip between frames {a} and {b}: Blender's own curves turn {deg}°, the flight {short}° "
             "(the short way); Fix Quaternion Flips fixes your keys"
             for (a, b), deg, short in zip(((12, 25), (25, 40)), (209, 317), (151, 43))]
    for (a, b), short in zip(((12, 25), (25, 40)), (151, 43)):     # the flight's angle: mathutils agrees
        pa, pb = (world(obj, [f])[0].to_quaternion() for f in (a, b))
        assert round(angle_deg(pa, pb)) == short
    return Case(obj, capture_warn=turns, warn=turns)


def case_mirrored(tmp):
    obj = euler_keyed()
    obj.scale = (-1.0, 1.0, 1.0)
    return Case(obj)


def case_scale_sign_keyed(tmp):
    obj = euler_keyed()
    for f, sx in zip((1, 25, 40), (1.0, -1.0, -2.0)):      # mirrored from frame 13 on
        key(obj, "scale", f, sx, 0)
    return Case(obj)


def case_hidden(attr):
    def build(tmp):
        obj = euler_keyed()
        if attr == "hide_set":
            obj.hide_set(True)
        else:
            setattr(obj, attr, True)
        return Case(obj)
    return build


def case_camera_lens(tmp):
    obj = euler_keyed()
    cam = obj.data
    for f, lens, sx in zip((1, 40), (35.0, 85.0), (0.0, 0.3)):
        cam.lens, cam.shift_x = lens, sx
        cam.keyframe_insert("lens", frame=f)
        cam.keyframe_insert("shift_x", frame=f)
    return Case(obj)


def _reader(owner, obj, read="rotation_euler[2]"):
    d = owner.driver_add("location", 2)
    var = d.driver.variables.new()
    var.name, var.type = "r", "SINGLE_PROP"
    var.targets[0].id, var.targets[0].data_path = obj, read
    d.driver.expression = "r * 2"


def case_driver_reads_rotation(tmp):
    obj = euler_keyed()
    other = new_object("Other", "EMPTY")
    _reader(other, obj)
    return Case(obj, warn=["the driver on location[2] of 'Other' reads rotation_euler[2] of 'Obj', which the baked "
                           "flight no longer animates that way (it turns by rotation_quaternion): that driver's "
                           "value changes"])


def case_driver_reads_own_rotation(tmp):
    obj = euler_keyed()
    _reader(obj, obj, "rotation_mode")           # static, so the scene evaluates the same every time
    return Case(obj, refuse="a driver on location[2] (reads rotation_mode) of 'Obj' reads a rotation channel the "
                            "bake replaces and would move the key poses")


def case_driven_mode(tmp):
    obj = euler_keyed()
    from fidelity_scenes import add_driver
    add_driver(obj, "rotation_mode", -1, "1")
    return Case(obj, refuse="a driver on rotation_mode[0] of 'Obj' would override what the bake writes",
                compare_warn=["the twins leave out the driver on rotation_mode[0]"])


def case_transform_var(mode):
    return lambda tmp: _transform_var(mode)


def _transform_var(mode):
    obj = euler_keyed(mode=mode)
    other = new_object("Other", "EMPTY")
    d = other.driver_add("location", 2)
    var = d.driver.variables.new()
    var.name, var.type = "r", "TRANSFORMS"
    t = var.targets[0]
    t.id, t.transform_type, t.rotation_mode, t.transform_space = obj, "ROT_X", "AUTO", "WORLD_SPACE"
    d.driver.expression = "r"
    if mode == "XYZ":      # Auto Euler is XYZ in quaternion mode too: no warning (Other follows the
        return Case(obj)   # world rotation, so it moves between keys as a child would)
    return Case(obj, euler_order=mode, warn=[
        f"the driver on location[2] of 'Other' reads its rotation in Auto Euler order ({mode}, XYZ once in "
        "quaternion mode) of 'Obj', which the baked flight no longer animates that way"])


def case_muted_curve(tmp):
    obj = euler_keyed()
    from addon.blender.animation import actions
    next(c for c in actions.object_fcurves(obj) if c.data_path == "rotation_euler" and c.array_index == 1).mute = True
    return Case(obj)


def case_action_blend(blend, influence):
    def build(tmp):
        obj = euler_keyed()
        obj.rotation_euler = (0.3, 0.2, 0.1)
        ad = obj.animation_data
        ad.action_blend_type, ad.action_influence = blend, influence
        return Case(obj)
    return build


def case_solo(tmp):
    obj = new_object("Obj")
    _to_nla(obj, "location", [(0, 0, 0), (5, 0, 1), (5, 5, 2), (0, 5, 0)])
    track = obj.animation_data.nla_tracks.new()
    track.name = "Solo"
    for f, e in zip(KEYS, ((10, 20, 30), (60, -30, 80), (100, 40, 150), (80, 10, 200))):
        key(obj, "rotation_euler", f, [math.radians(a) for a in e])
    act = obj.animation_data.action
    obj.animation_data.action = None
    track.strips.new("Solo", 1, act)
    track.is_solo = True
    msg = ("NLA track 'Solo' of 'Obj' is solo, so Blender ignores the active action where {} writes its "
           "rotation: turn off the track's solo (or push the animation into it) first")
    case = Case(obj, refuse=msg.format("a bake"), compare_refuse=msg.format("Compare"))
    case.key_times = list(KEYS)
    return case


def case_frame_map(tmp):
    sc = bpy.context.scene
    sc.render.frame_map_old, sc.render.frame_map_new = 100, 50
    return Case(euler_keyed(), capture_refuse="the scene remaps time (Time Stretching 100 → 50), so key times "
                                              "and scene frames differ and Capture would miss the key poses",
                add_refused=False)


def case_self_driver(tmp):
    obj = euler_keyed()
    d = obj.driver_add("location", 2)
    d.driver.use_self = True
    d.driver.expression = "len(self.rotation_mode)"
    return Case(obj, refuse="a driver on location[2] (reads self.rotation_mode) of 'Obj' reads a rotation channel")


def case_nla_reversed(tmp):
    from fidelity_scenes import EULERS
    obj = new_object("Obj")
    _to_nla(obj, "rotation_euler", [[math.radians(a) for a in e] for e in EULERS])
    strip = obj.animation_data.nla_tracks[0].strips[0]
    strip.frame_start, strip.use_reverse = 5.0, True
    strip.scale = 1.0                            # recomputes frame_end (44) after the move
    rot = "rotation_euler[0], rotation_euler[1], rotation_euler[2]"
    case = Case(obj, warn=[f"NLA track 'Beneath' animates {rot}"], compare_warn=[f"the twins replace the NLA rotation ({rot})"])
    case.key_times = sorted(5.0 + 40.0 - k for k in KEYS)     # played backwards from frame 5
    return case


def case_curve_parent(tmp):
    curve = bpy.data.curves.new("Path", "CURVE")
    spline = curve.splines.new("POLY")
    spline.points.add(2)
    for p, co in zip(spline.points, ((0, 0, 0, 1), (5, 2, 1, 1), (8, 8, 0, 1))):
        p.co = co
    curve.use_path, curve.use_path_follow, curve.path_duration = True, True, 40
    for f, t in zip((1, 40), (0.0, 40.0)):
        curve.eval_time = t
        curve.keyframe_insert("eval_time", frame=f)
    path = bpy.data.objects.new("Path", curve)
    bpy.context.scene.collection.objects.link(path)
    obj = euler_keyed()
    obj.parent = path                            # parent on a curve: follows the path
    return Case(obj, others=[path])


STACK_CASES = {
    "curve_parent": case_curve_parent,
    "nla_reversed": case_nla_reversed,
    "time_remapped": case_frame_map,
    "self_driver": case_self_driver,
    "driver_transform_variable": case_transform_var("ZXY"),
    "driver_transform_variable_xyz": case_transform_var("XYZ"),
    "muted_fcurve": case_muted_curve,
    "action_influence_half": case_action_blend("REPLACE", 0.5),
    "action_add": case_action_blend("ADD", 1.0),
    "nla_solo": case_solo,
    "driver_reads_rotation": case_driver_reads_rotation,
    "driver_reads_own_rotation": case_driver_reads_own_rotation,
    "driven_mode": case_driven_mode,

    "child_of": case_constraint("CHILD_OF", "Child Of"),
    "copy_rotation": case_constraint("COPY_ROTATION", "Copy Rotation"),
    "copy_rotation_partial_zxy": case_constraint("COPY_ROTATION", "Copy Rotation", mode="ZXY", refuse=True, use_y=False,
                                                 mix_mode="ADD"),
    "copy_transforms": case_constraint("COPY_TRANSFORMS", "Copy Transforms"),
    # Default order on a ZXY object where the order cannot matter: kept, not refused
    "copy_rotation_whole_zxy": case_constraint("COPY_ROTATION", "Copy Rotation", mode="ZXY"),
    "limit_rotation_unlimited_zxy": case_constraint("LIMIT_ROTATION", "Limit Rotation", mode="ZXY"),
    "transform_to_location_zxy": case_constraint("TRANSFORM", "Transformation", mode="ZXY", map_from="ROTATION",
                                                 map_to="LOCATION", to_max_x=1.0),
    "limit_rotation": case_constraint("LIMIT_ROTATION", "Limit Rotation", use_limit_x=True, max_x=0.5),
    "limit_rotation_zxy": case_constraint("LIMIT_ROTATION", "Limit Rotation", mode="ZXY", refuse=True, use_limit_x=True,
                                          max_x=0.5, use_limit_z=True, min_z=0.3, max_z=1.5),
    "locked_track": case_constraint("LOCKED_TRACK", "Locked Track"),
    "transform": case_constraint("TRANSFORM", "Transformation", map_to="ROTATION", to_max_z_rot=1.0,
                                 from_max_x=10.0),
    "transform_zxy": case_constraint("TRANSFORM", "Transformation", mode="ZXY", refuse=True, map_from="ROTATION",
                                     map_to="ROTATION", use_motion_extrapolate=True, owner_space="LOCAL",
                                     target_space="LOCAL", from_max_x_rot=1.0, to_max_z_rot=1.0),
    "constraint_half": case_constraint("COPY_ROTATION", "Copy Rotation", influence=0.5),
    "constraint_muted": case_constraint("COPY_ROTATION", "Copy Rotation", mute=True),
    "follow_path": case_follow_path,
    "nla_scale_repeat": case_nla_strip(scale=1.5, repeat=2.0),
    "nla_blend_in_out": case_nla_strip(blend_in=5.0, blend_out=5.0, blend_type="ADD"),
    "nla_multiply": case_nla_strip(blend_type="MULTIPLY"),
    "nla_strips": case_nla_two_strips,
    "delta_rotation_keyed": case_delta_rotation_keyed,
    "delta_location_keyed": case_delta_location_keyed,
    "delta_euler_keyed_quaternion_mode": case_delta_euler_keyed_in_quaternion_mode,
    "delta_quaternion_keyed_euler_mode": case_delta_quaternion_keyed_in_euler_mode,
    "scale_keyed": case_scale_keyed,
    "parent_nonuniform": case_parent_nonuniform,
    "parent_bone": case_parent_bone,
    "noise_rotation": case_modifier("NOISE"),
    "cycles_rotation": case_modifier("CYCLES"),
    "noise_location": case_modifier("NOISE", "location", 0),
    "cycles_location": case_modifier("CYCLES", "location", 0),
    "linear_extrapolation": case_extrapolation("LINEAR"),
    "linear_extrapolation_location": case_extrapolation("LINEAR", "location"),
    "constant_keys": case_constant,
    "mode_keyed": case_mode_keyed,
    "uneven_channels": case_uneven_channels,
    "mode_keyed_to_quaternion": case_mode_keyed_to_quaternion,
    "quaternion_odd": case_quaternion_odd,
    "mirrored": case_mirrored,
    "scale_sign_keyed": case_scale_sign_keyed,
    "hide_set": case_hidden("hide_set"),
    "hide_render": case_hidden("hide_render"),
    "camera_lens": case_camera_lens,
}

"""Shared set-up and oracle of the pose bone tests: a rig keyed as an animator keys it, what the
depsgraph evaluates for its bones, and the test's own numpy SLERP and Shoemake SQUAD."""

import math

import bpy
import numpy as np
from mathutils import Quaternion

# Key poses of a limb: evenly spaced (where Shoemake's SQUAD is the classic one), big turns.
KEY_FRAMES = (1.0, 13.0, 25.0, 37.0, 49.0)
POSES = [Quaternion((1, 0, 0, 0)), Quaternion((0.3, 0.8, -0.5), 1.4), Quaternion((-0.2, 0.4, 1.0), 2.1),
         Quaternion((0.9, -0.3, 0.4), 1.2), Quaternion((0.1, 1.0, 0.2), 0.4)]
PARENT_POSES = [Quaternion((0, 0, 1), a) for a in (0.0, 0.6, 1.3, 0.9, 0.2)]
SUBFRAMES = 8


def rig(name="Rig", tilted=False, location=(0.4, -0.2, 0.3)):
    """An armature object with bones Root → Upper → Lower and a separate Other bone; ``tilted``
    gives Lower a non-trivial rest orientation (a diagonal direction and a roll)."""
    data = bpy.data.armatures.new(name + "Data")
    obj = bpy.data.objects.new(name, data)
    bpy.context.scene.collection.objects.link(obj)
    obj.location = location
    obj.rotation_euler = (0.2, 0.1, -0.4)
    bpy.context.view_layer.objects.active = obj
    bpy.ops.object.mode_set(mode="EDIT")
    eb = data.edit_bones
    root = eb.new("Root")
    root.head, root.tail = (0, 0, 0), (0, 0, 0.5)
    upper = eb.new("Upper")
    upper.head, upper.tail, upper.roll, upper.parent, upper.use_connect = (0, 0, 0.5), (0, 0.2, 1.5), 0.3, root, True
    lower = eb.new("Lower")
    lower.head, lower.parent, lower.use_connect = (0, 0.2, 1.5), upper, True
    lower.tail, lower.roll = ((0.8, 0.9, 2.3), 0.9) if tilted else ((0, 0.2, 2.5), 0.0)
    other = eb.new("Other")
    other.head, other.tail = (1, 0, 0), (1, 0, 1)
    bpy.ops.object.mode_set(mode="POSE")
    return obj


def key_bone(obj, bone, poses=POSES, frames=KEY_FRAMES, mode="QUATERNION"):
    """Key pose bone ``bone`` at ``frames`` to ``poses`` (mathutils quaternions) in rotation ``mode``,
    as an animator keys it (``keyframe_insert``, Blender's default Bezier)."""
    pb = obj.pose.bones[bone]
    pb.rotation_mode = mode
    prev = None
    for f, q in zip(frames, poses):
        if mode == "QUATERNION":
            pb.rotation_quaternion = q
            path = "rotation_quaternion"
        elif mode == "AXIS_ANGLE":
            axis, angle = q.to_axis_angle()
            pb.rotation_axis_angle = (angle, *axis)
            path = "rotation_axis_angle"
        else:
            e = q.to_euler(mode, prev) if prev is not None else q.to_euler(mode)
            pb.rotation_euler, prev = e, e
            path = "rotation_euler"
        pb.keyframe_insert(path, frame=f)
    return pb


def set_frame(t):
    whole = math.floor(t)
    bpy.context.scene.frame_set(whole, subframe=t - whole)


def pose_matrices(obj, bones, times):
    """What the depsgraph gives for each bone at each time: dict bone -> (basis (n,4,4), armature-space
    (n,4,4), world (n,4,4)) as float64 arrays."""
    sc = bpy.context.scene
    keep = sc.frame_current, sc.frame_subframe
    out = {b: ([], [], []) for b in bones}
    for t in times:
        set_frame(t)
        ev = obj.evaluated_get(bpy.context.evaluated_depsgraph_get())
        for b in bones:
            pb = ev.pose.bones[b]
            out[b][0].append(np.array(pb.matrix_basis))
            out[b][1].append(np.array(pb.matrix))
            out[b][2].append(np.array(ev.matrix_world @ pb.matrix))
    sc.frame_set(keep[0], subframe=keep[1])
    return {b: tuple(np.array(m) for m in v) for b, v in out.items()}


def key_frames_of(rig, bone):
    """The frames of the user's own keys on ``bone``'s W/X/Y/Z curves."""
    from addon.blender.animation.actions import object_fcurves
    path = f'pose.bones["{bone}"].rotation_quaternion'
    return np.unique([k.co[0] for fc in object_fcurves(rig) if fc.data_path == path for k in fc.keyframe_points])


def world_quats(obj, times):
    """Unit quaternions (n, 4) of ``obj``'s evaluated world rotation at ``times``."""
    out = []
    for x in times:
        set_frame(x)
        out.append(np.array(obj.evaluated_get(bpy.context.evaluated_depsgraph_get()).matrix_world))
    return quats_of(out)


def quats_of(mats):
    """Unit quaternions (n, 4) of the rotation parts of matrices (n, 4, 4), with mathutils."""
    from mathutils import Matrix
    out = []
    for m in mats:
        r = np.array(m)[:3, :3]
        r = r / np.linalg.norm(r, axis=0)
        out.append(tuple(Matrix(r.tolist()).to_quaternion()))
    return np.array(out)


# --- the test's own quaternion algebra (numpy, scalar first) -------------------------------
def qmul(a, b):
    aw, ax, ay, az = np.moveaxis(a, -1, 0)
    bw, bx, by, bz = np.moveaxis(b, -1, 0)
    return np.stack([aw * bw - ax * bx - ay * by - az * bz, aw * bx + ax * bw + ay * bz - az * by,
                     aw * by - ax * bz + ay * bw + az * bx, aw * bz + ax * by - ay * bx + az * bw], -1)


def qinv(q):
    return q * np.array([1.0, -1, -1, -1])


def qlog(q):
    v = q[..., 1:]
    n = np.linalg.norm(v, axis=-1, keepdims=True)
    ang = np.arctan2(n, q[..., :1])
    return np.where(n > 1e-15, v / np.where(n > 0, n, 1) * ang, v)


def qexp(v):
    n = np.linalg.norm(v, axis=-1, keepdims=True)
    s = np.where(n > 1e-15, np.sin(n) / np.where(n > 0, n, 1), 1.0)
    return np.concatenate([np.cos(n), v * s], -1)


def slerp(a, b, u):
    return qmul(a, qexp(qlog(qmul(qinv(a), b)) * np.asarray(u)[..., None]))


def oracle(keys, frames, t, method="SQUAD"):
    """The method's curve through unit ``keys`` (K, 4) at ``frames`` (K,), at times ``t``: (n, 4).
    SQUAD is Shoemake's: s_i = q_i exp(-(log(q_i⁻¹q_{i+1}) + log(q_i⁻¹q_{i-1}))/4)."""
    q = [np.asarray(keys[0], float)]
    for k in keys[1:]:
        k = np.asarray(k, float)
        q.append(k if np.dot(q[-1], k) >= 0 else -k)
    q = np.array(q)
    s = q.copy()
    for i in range(1, len(q) - 1):
        s[i] = qmul(q[i], qexp(-(qlog(qmul(qinv(q[i]), q[i + 1])) + qlog(qmul(qinv(q[i]), q[i - 1]))) / 4))
    t = np.asarray(t, float)
    i = np.clip(np.searchsorted(frames, t, side="right") - 1, 0, len(q) - 2)
    u = (t - np.asarray(frames)[i]) / (np.asarray(frames)[i + 1] - np.asarray(frames)[i])
    a = slerp(q[i], q[i + 1], u)
    if method == "SLERP":
        return a
    return slerp(a, slerp(s[i], s[i + 1], u), 2 * u * (1 - u))


def angle_deg(a, b):
    """Angles (degrees) between unit quaternions a[i] and b[i], float64."""
    a = a / np.linalg.norm(a, axis=-1, keepdims=True)
    b = b / np.linalg.norm(b, axis=-1, keepdims=True)
    d = np.abs(np.einsum("...i,...i->...", a, b))
    return np.degrees(2 * np.arctan2(np.linalg.norm(qmul(qinv(a), b)[..., 1:], axis=-1), d))


def select_bones(obj, names):
    """Select exactly the bones ``names`` (``pose_bone.select`` on 5.0, ``bone.select`` before)."""
    for pb in obj.pose.bones:
        on = pb.name in names
        if hasattr(pb, "select"):
            pb.select = on
        else:
            pb.bone.select = on

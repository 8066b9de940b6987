"""What the depsgraph evaluates: world orientations and rotation channels over time.

The one place that steps the scene through sample times to read evaluated objects:
world matrices after parents, constraints, drivers and NLA, and the values of each
object's own rotation channel (what its Euler gimbal or its quaternion curves do).
"""

import bpy
import numpy as np

from .. import core
from .fcurves import rotation_channel

__all__ = ["evaluated_rotations", "evaluated_matrices"]


def evaluated_rotations(objects, times):
    """World orientation and own rotation channel of each object at each time.

    One pass over ``times`` (fractional and negative frames included, via
    ``scene.frame_set(frame, subframe=)``), reading every object at each step; the
    scene's current frame and subframe are put back afterwards, also on error.

    Parameters
    ----------
    objects : sequence of bpy.types.Object
    times : array_like, shape (n,), frames

    Returns
    -------
    list, one ``(quats (n, 4), channel (n, L), path)`` per object: the world rotation
    (scale removed, signs made continuous) and the raw values of the object's rotation
    channel ``path`` ('rotation_euler', 'rotation_quaternion' or 'rotation_axis_angle')
    """
    t = np.asarray(times, dtype=np.float64)
    whole = np.floor(t)
    frames, subs = whole.astype(int).tolist(), (t - whole).tolist()
    paths = [rotation_channel(o) for o in objects]
    mats = np.empty((len(objects), len(t), 4, 4))
    chans = [np.empty((len(t), length)) for _, length in paths]
    scene = bpy.context.scene
    keep = scene.frame_current, scene.frame_subframe
    try:
        for i, (f, s) in enumerate(zip(frames, subs)):
            scene.frame_set(f, subframe=s)
            for j, o in enumerate(objects):
                mats[j, i] = o.matrix_world
                chans[j][i] = getattr(o, paths[j][0])
    finally:
        scene.frame_set(keep[0], subframe=keep[1])
    rot = mats[:, :, :3, :3]
    rot = rot / np.linalg.norm(rot, axis=-2, keepdims=True)          # columns: M = R S
    quats = core.make_continuous(core.from_matrix(rot)) if len(t) else np.empty((len(objects), 0, 4))
    return [(quats[j], chans[j], paths[j][0]) for j in range(len(objects))]


def evaluated_matrices(obj, times, attr="matrix_world"):
    """The evaluated 4×4 matrix ``attr`` of ``obj`` at each time: array (n, 4, 4).

    ``attr`` is ``'matrix_world'`` or ``'matrix_basis'`` (the local transform from the
    object's own channels after action, NLA, drivers and deltas, before parent and
    constraints). Same stepping and frame restore as :func:`evaluated_rotations`.
    """
    t = np.asarray(times, dtype=np.float64)
    whole = np.floor(t)
    out = np.empty((len(t), 4, 4))
    scene = bpy.context.scene
    keep = scene.frame_current, scene.frame_subframe
    try:
        for i, (f, s) in enumerate(zip(whole.astype(int).tolist(), (t - whole).tolist())):
            scene.frame_set(f, subframe=s)
            out[i] = getattr(obj.evaluated_get(bpy.context.evaluated_depsgraph_get()), attr)
    finally:
        scene.frame_set(keep[0], subframe=keep[1])
    return out

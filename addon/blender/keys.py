"""Key poses: captured from an object's animation, or added from a transform or view."""

import hashlib

import numpy as np

from .. import core
from . import channels, fcurves, stack, stack_extra

__all__ = ["capture", "turn_warnings", "current_pose", "view_pose", "aimed_rotation", "add_pose", "world_to_local",
           "flight_fingerprint", "hand_edit_warning"]

def _source(obj):
    """The user's own animation: the remembered original while a bake is assigned."""
    s = obj.qflight
    if s.is_baked:
        return fcurves.action_fcurves(s.original_action, s.original_slot or None), \
            s.original_rotation_mode or obj.rotation_mode
    return fcurves.object_fcurves(obj), obj.rotation_mode


# The channels a bake rewrites (or removes) in the flight action.
_BAKED_PATHS = ("rotation_quaternion", "location", "rotation_euler", "rotation_axis_angle")


def flight_fingerprint(obj):
    """Digest of the keys on the channels a bake rewrites in ``obj``'s flight action ('' unbaked).

    The bake stores it; a different digest later means keys were set, moved or removed
    there by hand (after a bake the flight action is the active one, so keying lands in it).
    """
    s = obj.qflight
    if not s.is_baked or s.flight_action is None:
        return ""
    ad = obj.animation_data
    if ad is not None and ad.action == s.flight_action:
        curves = fcurves.object_fcurves(obj)
    else:
        curves = fcurves.action_fcurves(s.flight_action, s.original_slot or None)
    digest = hashlib.sha1()
    for fc in sorted((c for c in curves if c.data_path in _BAKED_PATHS), key=lambda c: (c.data_path, c.array_index)):
        co = np.empty(2 * len(fc.keyframe_points), dtype=np.float32)
        fc.keyframe_points.foreach_get("co", co)
        digest.update(f"{fc.data_path}[{fc.array_index}]".encode())
        digest.update(co.tobytes())
    return digest.hexdigest()


def hand_edit_warning(obj, consequence):
    """A warning when ``obj``'s flight action was keyed by hand since the last bake, else None."""
    s = obj.qflight
    if not s.is_baked or not s.flight_fingerprint or flight_fingerprint(obj) == s.flight_fingerprint:
        return None
    return (f"'{s.flight_action.name}' was edited by hand since the last bake (rotation or location keys "
            f"set, moved or removed there): {consequence}; to keep such changes, Restore Original and key "
            "your own action")


# Longest span (frames) over which capture follows the animation frame by frame to
# find turns of more than 180° between key poses.
_SWEEP_SPAN = 20_000


def _matrix_poses(obj, m, signs):
    """Locations (n, 3) and unit quaternions (n, 4) of ``obj``'s local matrices (n, 4, 4),
    scale dropped (a negative scale's mirror too: ``M = T R S`` with S signed by ``signs``,
    (3,) or (n, 3), see :func:`.stack_extra.signed_columns`)."""
    rot = m[:, :3, :3] / np.linalg.norm(m[:, :3, :3], axis=1)[:, None, :] * np.asarray(signs)[..., None, :]
    return m[:, :3, 3].copy(), core.from_matrix(rot)


# Consecutive key poses at least this far apart (degrees) have no clear short way round.
_HALF_TURN_DEG = 179.5


def turn_warnings(frames, turns, quats=None):
    """Warnings for key segments that are ambiguous: the source animation turned more than
    180° (``turns`` (K,), degrees), or the poses ``quats`` (K, 4) are about 180° apart."""
    turns = np.asarray(turns, dtype=np.float64)
    apart = np.full(len(turns), np.nan)
    if quats is not None and len(quats) > 1:
        apart[1:] = np.degrees(core.angle_between(quats[1:], quats[:-1]))
    half = apart >= _HALF_TURN_DEG
    out = []
    for i in range(1, len(turns)):
        span = f"frames {frames[i - 1]:g} and {frames[i]:g}"
        if turns[i] > 180.0:
            short = "under 180°" if np.isnan(apart[i]) else f"the key poses are {apart[i]:.0f}° apart"
            out.append(f"the animation turns {turns[i]:.0f}° between {span}: a key pose keeps only the "
                       f"short way ({short}); add a key pose in between if the long turn is meant")
        elif half[i]:
            out.append(f"the key poses at {span} are 180° apart: which way round is ambiguous; "
                       "add a key pose in between")
    return out


def capture(obj, warnings=None):
    """Replace ``obj.qflight.keys`` by one pose per frame that holds a rotation or location key
    (in the active action; without one, in the NLA strips beneath).

    Each pose is what Blender evaluates for the object's local transform at the key's
    exact time (fractional frames included): active action, NLA beneath, drivers,
    deltas and static channels, in any rotation mode; a baked object is read as its
    user's original animation. Turns of more than 180° between two key poses are
    appended to ``warnings`` (a list) when given.

    Returns the number of poses. Raises ``ValueError`` when the object cannot be
    edited, has no such keys, or a keyed rotation is no rotation; the key poses are
    then left unchanged.
    """
    problem = stack.editable_problem(obj) or stack_extra.evaluation_problem(obj) or \
        stack_extra.time_problem("Capture")
    if problem:
        raise ValueError(problem)
    curves, mode = _source(obj)
    path, length = fcurves.rotation_path(mode)
    # a keyed rotation mode: every rotation channel's keys are poses, and the mode's own keys
    keyed = (*fcurves.ROTATION_PATHS, "rotation_mode") if stack_extra.keyed_mode(curves) else (path,)
    frames = sorted({float(kp.co[0]) for fc in curves if fc.data_path in keyed + ("location",)
                     for kp in fc.keyframe_points})
    if not frames:                   # everything pushed down into the NLA: its keys, in scene time
        frames = stack.nla_key_times(obj, (path, "location"))
    if not frames:
        raise ValueError(f"'{obj.name}' has no rotation or location keys to capture")
    values = channels.evaluate_channel(obj, path, length, frames, curves)
    channels.rotations_to_quaternions(path, mode, values, np.array(frames))   # raises on no rotation
    frames = np.array(frames)
    span = frames[-1] - frames[0]
    times = core.sample_grid(frames, 1) if span <= _SWEEP_SPAN else frames
    with stack.evaluating_original(obj):
        signs = stack_extra.signed_columns(obj, times if stack.animated(obj, ("scale", "delta_scale")) else None)
        locs, quats = _matrix_poses(obj, stack.evaluated_basis(obj, times), signs)
    quats = core.make_continuous(quats)
    at_keys = np.searchsorted(times, frames)
    steps = np.concatenate([[0.0], np.degrees(core.angle_between(quats[1:], quats[:-1]))])
    sums = np.concatenate([[0.0], np.cumsum(steps)[1:]])
    turns = np.concatenate([[0.0], np.diff(sums[at_keys])])
    keys = obj.qflight.keys
    keys.clear()
    for f, loc, q, turn in zip(frames, locs[at_keys], core.make_continuous(quats[at_keys]), turns):
        pose = keys.add()
        pose.frame, pose.location, pose.rotation, pose.turn_deg = f, tuple(loc), tuple(q), turn
    obj.qflight.active_key = 0
    if warnings is not None:
        warnings += turn_warnings(frames, turns, quats[at_keys])
        own = obj.qflight.original_action
        edited = hand_edit_warning(obj, f"Capture reads your own animation{f' ({own.name!r})' if own else ''}, "
                                        "not those keys, and the next Bake replaces them")
        if edited:
            warnings.append(edited)
    return len(frames)


def current_pose(obj):
    """Local ``(location (3,), quaternion (4,))`` of ``obj``'s current transform, deltas included."""
    locs, quats = _matrix_poses(obj, np.array(obj.matrix_basis, dtype=np.float64)[None],
                                stack_extra.signed_columns(obj))
    return locs[0], quats[0]


def world_to_local(obj, world):
    """Local 4×4 matrix of ``obj`` that gives ``world`` (4×4) under its parent."""
    world = np.asarray(world, dtype=np.float64)
    if obj.parent is None:
        return world
    parent = np.array(obj.parent.matrix_world) @ np.array(obj.matrix_parent_inverse)
    return np.linalg.solve(parent, world)


def _pose_of_matrix(m):
    rot = m[:3, :3] / np.linalg.norm(m[:3, :3], axis=0)       # drop scale
    return m[:3, 3].copy(), core.from_matrix(rot)


def view_pose(obj, region_3d):
    """Local pose that puts ``obj`` where the 3D view's eye is, looking where it looks.

    The eye is built from the view's pivot, rotation and distance rather than read from
    ``view_matrix``, which is only refreshed on a redraw (never, in background mode).
    """
    rot = core.to_matrix(tuple(region_3d.view_rotation))
    world = np.eye(4)
    world[:3, :3] = rot
    world[:3, 3] = np.array(region_3d.view_location) + rot @ [0.0, 0.0, region_3d.view_distance]
    return _pose_of_matrix(world_to_local(obj, world))


def aimed_rotation(obj, location, target):
    """Local rotation that aims ``obj`` (at local ``location``) at ``target`` with a level horizon."""
    world = np.eye(4)
    world[:3, 3] = location
    if obj.parent is not None:
        parent = np.array(obj.parent.matrix_world) @ np.array(obj.matrix_parent_inverse)
        world = parent @ world
    eye = world[:3, 3]
    goal = np.array(target.matrix_world.translation, dtype=np.float64)
    if np.linalg.norm(goal - eye) < 1e-9:
        raise ValueError(f"'{target.name}' is at the camera's position: there is nothing to aim at")
    world[:3, :3] = core.to_matrix(core.look_at(goal - eye))
    return _pose_of_matrix(world_to_local(obj, world))[1]


def add_pose(obj, frame, location, quat):
    """Insert a key pose at ``frame`` (replacing one already there). Returns True if replaced.

    Raises ``ValueError`` before writing when ``obj`` cannot be edited (linked data).
    """
    problem = stack.editable_problem(obj)
    if problem:
        raise ValueError(problem)
    keys = obj.qflight.keys
    q = core.normalize(quat)
    existing = [i for i, p in enumerate(keys) if abs(p.frame - frame) < 1e-6]
    if existing:
        pose, replaced = keys[existing[0]], True
    else:
        pose, replaced = keys.add(), False
    pose.frame, pose.location, pose.rotation = float(frame), tuple(map(float, location)), tuple(q)
    # keep the list in frame order: move the new pose up to its place
    idx = existing[0] if replaced else len(keys) - 1
    while idx > 0 and keys[idx - 1].frame > keys[idx].frame:
        keys.move(idx, idx - 1)
        idx -= 1
    obj.qflight.active_key = idx
    return replaced

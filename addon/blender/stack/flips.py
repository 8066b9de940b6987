"""Fix Quaternion Flips: the user's own W, X, Y, Z keys made continuous by sign alone.

Blender interpolates a quaternion's four F-curves one by one, so where two neighbouring
keys sit on opposite hemispheres (``q·q' < 0``: the same rotation is also ``−q'``) its
curves cut across the sphere and the object turns the long way round (a *flip*). The fix
negates every key from a flip on until the next one (the four values and the y of both
handles of each such key), so each key is the same rotation as before and every
neighbour is in its predecessor's hemisphere. Key times, handle types, interpolation and
every other channel stay as they were; Free and Aligned handles are exactly their key's,
negated with it; automatic handles (Auto, Auto Clamped, Vector) are what Blender computes
for the continuous keys, as after any edit (as if the keys had been keyed that way). Key poses that Capture marked
as a flip are unmarked (their turn is the short one now).
"""

import numpy as np

from ...problems import raise_refusals
from . import planner
from .original import user_curves

__all__ = ["fix_flips", "flipped_keys"]

_PATH = "rotation_quaternion"


def _read(fc, field):
    n = len(fc.keyframe_points)
    buf = np.empty(2 * n, dtype=np.float32)
    fc.keyframe_points.foreach_get(field, buf)
    return buf


def _plan(target):
    """The four curves, their ``co`` buffers and which keys to negate (bool per key)."""
    raise_refusals(planner.fix_flips_problems(target))
    path = target.path(_PATH)
    found = {fc.array_index: fc for fc in target.own(user_curves(target), _PATH)}
    if not found:
        raise ValueError(f"'{target.name}' has no quaternion keys ({path} W, X, Y, Z) to fix")
    missing = [c for i, c in enumerate("WXYZ") if i not in found]
    if missing:
        raise ValueError(f"'{target.name}' keys {path} without {', '.join(missing)}: "
                         "Fix Quaternion Flips needs all four of W, X, Y, Z keyed")
    curves = [found[i] for i in range(4)]
    co = [_read(fc, "co") for fc in curves]
    if any(len(c) != len(co[0]) or not np.array_equal(c[0::2], co[0][0::2]) for c in co[1:]):
        raise ValueError(f"the W, X, Y, Z keys of '{target.name}' are on different frames: "
                         "Fix Quaternion Flips needs every key on all four")
    values = np.stack([c[1::2].astype(np.float64) for c in co], axis=1)            # (n, 4)
    order = np.argsort(co[0][0::2], kind="stable")
    flips = np.einsum("ij,ij->i", values[order][1:], values[order][:-1]) < 0
    signs = np.empty(len(order))
    signs[order] = np.concatenate([[1.0], np.cumprod(np.where(flips, -1.0, 1.0))])
    return curves, co, signs < 0


def flipped_keys(target):
    """Frames of the keys :func:`fix_flips` would negate (refusals as there), sorted."""
    _, co, negated = _plan(target)
    return sorted(float(f) for f in co[0][0::2][negated])


def fix_flips(target):
    """Make ``target``'s own quaternion keys continuous by sign alone.

    Returns the frames of the keys that were negated (empty when there was no flip).
    Raises ``ValueError`` (``Refused``) with the reason, changing nothing, when the target
    or its action cannot be edited, has no W, X, Y, Z keys, or keys them on different frames.
    """
    curves, co, negated = _plan(target)
    if not negated.any():
        return []
    for fc, c in zip(curves, co):
        for field, buf in (("co", c), ("handle_left", _read(fc, "handle_left")),
                           ("handle_right", _read(fc, "handle_right"))):
            buf[1::2][negated] *= -1.0
            fc.keyframe_points.foreach_set(field, buf)
        # Automatic handles (Auto, Auto Clamped, Vector) follow the keys as Blender always has them
        # follow (as if the keys had been keyed continuous); Free and Aligned ones stay as negated.
        fc.update()
    target.id.update_tag()
    _unmark(target.settings.keys)
    return sorted(float(f) for f in co[0][0::2][negated])


def _unmark(poses):
    """Key poses that Capture marked as a flip: Blender's curves now take the short way there."""
    by_frame = sorted(poses, key=lambda p: p.frame)
    for prev, pose in zip(by_frame, by_frame[1:]):
        if pose.flipped:
            a, b = np.array(prev.rotation, dtype=np.float64), np.array(pose.rotation, dtype=np.float64)
            cos = abs(a @ b) / max(np.linalg.norm(a) * np.linalg.norm(b), 1e-30)
            pose.flipped, pose.turn_deg = False, float(np.degrees(2 * np.arccos(min(cos, 1.0))))

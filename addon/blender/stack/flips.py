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

Where the user's action keys no quaternion, the keys are those of the actions in the NLA strips
beneath that do (each action fixed on its own; a jump between strips is no interpolation). That
keeps every key's rotation only where Blender's blending is blind to the sign: refused (by
:func:`.planner.fix_flips_problems`) for an action the NLA blends other than Replace at influence 1,
a strip that is not Replace or Combine at full influence, and a strip action another ID uses too.
"""

import numpy as np

from ...problems import Refused, raise_refusals, refusal
from . import planner
from .original import user_curves

__all__ = ["fix_flips", "flipped_keys"]

_PATH = "rotation_quaternion"


def _read(fc, field):
    n = len(fc.keyframe_points)
    buf = np.empty(2 * n, dtype=np.float32)
    fc.keyframe_points.foreach_get(field, buf)
    return buf


def _layers(target):
    """``(curves, strips)`` to fix: the user's own quaternion curves (no strips), or else one entry per action
    (and slot) the NLA strips beneath play, with those strips. Refusals as :func:`fix_flips`."""
    raise_refusals(planner.fix_flips_problems(target))
    own = target.own(user_curves(target), _PATH)
    if own:
        return [(own, [])]
    by_action = {}
    for track, strip, curves in planner.flip_strips(target):
        slot = getattr(strip, "action_slot", None)
        by_action.setdefault((strip.action.name_full, slot and slot.identifier), (curves, []))[1].append((track, strip))
    if not by_action:
        raise Refused([refusal(f"'{target.name}' has no quaternion keys ({target.path(_PATH)} W, X, Y, Z) to fix",
                               target.name)])
    return list(by_action.values())


def _negated(target, curves, where):
    """The four curves, their ``co`` buffers and which keys to negate (bool per key)."""
    path = target.path(_PATH)
    found = {fc.array_index: fc for fc in curves}
    missing = [c for i, c in enumerate("WXYZ") if i not in found]
    if missing:
        raise Refused([refusal(f"'{target.name}' keys {path}{where} without {', '.join(missing)}: "
                               "Fix Quaternion Flips needs all four of W, X, Y, Z keyed",
                               *(f"{_PATH}[{i}]" for i in sorted(found)))])
    curves = [found[i] for i in range(4)]
    co = [_read(fc, "co") for fc in curves]
    if any(len(c) != len(co[0]) or not np.array_equal(c[0::2], co[0][0::2]) for c in co[1:]):
        raise Refused([refusal(f"the W, X, Y, Z keys of '{target.name}'{where} are on different frames: "
                               "Fix Quaternion Flips needs every key on all four",
                               *(f"{_PATH}[{i}]" for i in range(4)))])
    values = np.stack([c[1::2].astype(np.float64) for c in co], axis=1)            # (n, 4)
    order = np.argsort(co[0][0::2], kind="stable")
    flips = np.einsum("ij,ij->i", values[order][1:], values[order][:-1]) < 0
    signs = np.empty(len(order))
    signs[order] = np.concatenate([[1.0], np.cumprod(np.where(flips, -1.0, 1.0))])
    return curves, co, signs < 0


def _scene_frames(strip, frames):
    """Scene frames where NLA ``strip`` plays its action's keys at ``frames`` (offset, scale, repeats and
    reversal applied; a key outside the strip's action range where its first play would put it)."""
    a0, a1 = strip.action_frame_start, strip.action_frame_end
    into = (a1 - frames) if strip.use_reverse else (frames - a0)
    repeats = np.arange(max(1, int(np.ceil(strip.repeat - 1e-9))))[:, None]
    t = strip.frame_start + (repeats * (a1 - a0) + into[None, :]) * strip.scale
    played = (frames >= a0 - 1e-6) & (frames <= a1 + 1e-6)
    return t[(played & (t <= strip.frame_end + 1e-6)) | (~played & (repeats == 0))]


def _plan(target):
    """``[(curves, co, negated, scene frames of the negated keys)]``, one per set of curves to fix."""
    out = []
    for curves, strips in _layers(target):
        where = "".join(f" in NLA track '{t.name}' strip '{s.name}'" for t, s in strips[:1])
        curves, co, negated = _negated(target, curves, where)
        frames = co[0][0::2][negated].astype(np.float64)
        shown = [_scene_frames(s, frames) for _, s in strips] if strips else [frames]
        out.append((curves, co, negated, np.concatenate(shown).astype(np.float32)))
    return out


def _frames(plan):
    return sorted({float(f) for *_, frames in plan for f in frames})


def flipped_keys(target):
    """Scene frames of the keys :func:`fix_flips` would negate (refusals as there), sorted."""
    return _frames(_plan(target))


def fix_flips(target):
    """Make ``target``'s own quaternion keys continuous by sign alone: those of the user's action, or
    where that keys no quaternion, those of the actions in the NLA strips beneath that do.

    Returns the scene frames of the keys that were negated (empty when there was no flip).
    Raises ``ValueError`` (``Refused``) with the reason, changing nothing, when the target
    or its action cannot be edited, has no W, X, Y, Z keys, or keys them on different frames,
    when the NLA blends the keys where their sign shows, or a strip's action is shared.
    """
    plan = _plan(target)
    for curves, co, negated, _ in plan:
        if negated.any():
            _write(curves, co, negated)
    if not any(negated.any() for _, _, negated, _ in plan):
        return []
    target.id.update_tag()
    _unmark(target.settings.keys)
    return _frames(plan)


def _write(curves, co, negated):
    for fc, c in zip(curves, co):
        for field, buf in (("co", c), ("handle_left", _read(fc, "handle_left")),
                           ("handle_right", _read(fc, "handle_right"))):
            buf[1::2][negated] *= -1.0
            fc.keyframe_points.foreach_set(field, buf)
        # Automatic handles (Auto, Auto Clamped, Vector) follow the keys as Blender always has them
        # follow (as if the keys had been keyed continuous); Free and Aligned ones stay as negated.
        fc.update()


def _unmark(poses):
    """Key poses that Capture marked as a flip: Blender's curves now take the short way there."""
    by_frame = sorted(poses, key=lambda p: p.frame)
    for prev, pose in zip(by_frame, by_frame[1:]):
        if pose.flipped:
            a, b = np.array(prev.rotation, dtype=np.float64), np.array(pose.rotation, dtype=np.float64)
            cos = abs(a @ b) / max(np.linalg.norm(a) * np.linalg.norm(b), 1e-30)
            pose.flipped, pose.turn_deg = False, float(np.degrees(2 * np.arccos(min(cos, 1.0))))

"""The live layout: the user's action active (keying lands there), the flight playing from the NLA.

A baked target is *parked* while Live is on: its own action is the active action again, with
the channels the flight writes (rotation and location) muted there, and the flight action plays
from an NLA track beneath it (``"Quaternion Flight"``, one REPLACE strip, frame for frame).
Insert Keyframe, the Dope Sheet and the Graph Editor work on the user's keys as usual (a muted
channel is still keyed: Blender's NLA remapping sees a REPLACE action at full influence), and the
file plays the flight without the extension. Why this layout: docs/live.md.

A re-bake unparks (the ordinary baked layout of :mod:`.flight_action`: the flight active, the
user's action remembered), captures and bakes as any bake, and parks again.
"""

import hashlib

import numpy as np

from ...operation_options import BakeOptions
from ..animation.actions import SLOTTED, action_fcurves, assign_action

__all__ = ["TRACK", "LIVE_PATHS", "is_parked", "park", "unpark", "user_fingerprint"]

TRACK = "Quaternion Flight"
# The user's channels the flight replaces (muted in the user's action while parked).
LIVE_PATHS = ("rotation_quaternion", "rotation_euler", "rotation_axis_angle", "location")


def _track(target):
    ad = target.animation_data
    return ad.nla_tracks.get(TRACK) if ad is not None else None


def is_parked(target):
    """Whether ``target`` is in the live layout (its flight in the NLA track beneath its own action)."""
    s = target.settings
    return bool(s.is_baked and _track(target) is not None and target.action == s.original_action)


def _user_curves(target):
    s = target.settings
    return target.own(action_fcurves(s.original_action, s.original_slot or None), *LIVE_PATHS)


def park(target):
    """Put the baked ``target`` in the live layout (after a bake: the flight action is active)."""
    s = target.settings
    if not s.is_baked or s.flight_action is None or s.original_action is None:
        raise ValueError(f"'{target.name}' has no baked flight over an action of its own to go live with")
    if is_parked(target):
        return
    flight = s.flight_action
    ad = target.animation_data
    old = _track(target)
    if old is not None:
        ad.nla_tracks.remove(old)
    assign_action(target.id, s.original_action, s.original_slot or None)
    track = ad.nla_tracks.new()
    track.name = TRACK
    start, end = flight.frame_range
    strip = track.strips.new(TRACK, int(np.floor(start)), flight)
    strip.blend_type, strip.extrapolation = "REPLACE", "HOLD"
    strip.frame_end = max(float(end), float(np.floor(start)) + 1.0)
    strip.action_frame_start, strip.action_frame_end = strip.frame_start, strip.frame_end  # frame for frame
    strip.scale, strip.repeat = 1.0, 1.0
    if SLOTTED and s.original_slot:
        slot = next((sl for sl in flight.slots if sl.identifier == s.original_slot), None)
        if slot is not None:
            strip.action_slot = slot
    for fc in _user_curves(target):
        fc.mute = True


def unpark(target):
    """Back to the ordinary baked layout: the flight action active, the user's channels unmuted."""
    if not is_parked(target):
        return
    s = target.settings
    for fc in _user_curves(target):
        fc.mute = False
    target.animation_data.nla_tracks.remove(_track(target))
    assign_action(target.id, s.flight_action, s.original_slot or None)


_DEPENDS = LIVE_PATHS + ("delta_rotation_quaternion", "delta_rotation_euler", "rotation_mode")


def user_fingerprint(target):
    """Digest of what a live flight depends on: the user's keys on the flight's channels and the
    delta rotation (paths, frames, values, read with ``foreach_get``) and the target's bake
    settings ('' unbaked)."""
    s = target.settings
    if not s.is_baked or s.original_action is None:
        return ""
    digest = hashlib.sha1(repr(tuple(getattr(s, n) for n in BakeOptions.names())).encode())
    curves = target.own(action_fcurves(s.original_action, s.original_slot or None), *_DEPENDS)
    for fc in sorted(curves, key=lambda c: (c.data_path, c.array_index)):
        co = np.empty(2 * len(fc.keyframe_points), dtype=np.float32)
        fc.keyframe_points.foreach_get("co", co)
        digest.update(f"{fc.data_path}[{fc.array_index}]".encode())
        digest.update(co.tobytes())
    return digest.hexdigest()

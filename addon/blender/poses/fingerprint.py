"""Noticing keys set by hand in the flight action since the last bake."""

import hashlib

import numpy as np

from ..animation.actions import action_fcurves

__all__ = ["flight_fingerprint", "hand_edit_warning"]

# The channels a bake rewrites (or removes) in the flight action.
_BAKED_PATHS = ("rotation_quaternion", "location", "rotation_euler", "rotation_axis_angle")


def flight_fingerprint(target):
    """Digest of the keys on the channels a bake rewrites in ``target``'s flight action ('' unbaked).

    The bake stores it; a different digest later means keys were set, moved or removed
    there by hand (after a bake the flight action is the active one, so keying lands in it).
    """
    s = target.settings
    if not s.is_baked or s.flight_action is None:
        return ""
    if target.action == s.flight_action:
        curves = target.curves()
    else:
        curves = target.own(action_fcurves(s.flight_action, s.original_slot or None))
    digest = hashlib.sha1()
    for fc in sorted((c for c in curves if target.prop_of(c) in _BAKED_PATHS),
                     key=lambda c: (c.data_path, c.array_index)):
        co = np.empty(2 * len(fc.keyframe_points), dtype=np.float32)
        fc.keyframe_points.foreach_get("co", co)
        digest.update(f"{fc.data_path}[{fc.array_index}]".encode())
        digest.update(co.tobytes())
    return digest.hexdigest()


def hand_edit_warning(target, consequence):
    """A warning sentence when ``target``'s flight action was keyed by hand since the last bake, else None."""
    s = target.settings
    if not s.is_baked or not s.flight_fingerprint or flight_fingerprint(target) == s.flight_fingerprint:
        return None
    return (f"'{s.flight_action.name}' was edited by hand since the last bake (rotation or location keys "
            f"set, moved or removed there): {consequence}; to keep such changes, Restore Original and key "
            "your own action")

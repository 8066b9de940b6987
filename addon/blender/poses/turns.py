"""How far and which way the user's animation turns between key poses, and quaternion flips.

Capture follows what Blender evaluates frame by frame. Between two key poses it
keeps two figures: the angle travelled (``turn_deg``, every step's angle added up)
and the turn itself (``turn_vector``): the frame-to-frame rotation vectors added up
(in the parent's axes) and expressed in the earlier key pose's own axes, radians,
full revolutions included. A heading keyed 0°, 360°, 720° gives ``2π`` about the
heading axis per segment; a pan that goes 100° right and back gives about 0; a
segment where the animation jumps (over 60° from one sample to the next) gives 0.
Segments past half a turn follow it in the bake (:mod:`addon.core.turns`).

The turn is kept only where the user's keys *encode* it: an Euler channel, or the
axis-angle angle, changes by more than 180° between the two key poses (a heading keyed
0°, 360°; 0°, 214°). Euler curves can also swing past 180° where no channel does, near
gimbal lock (Blender's own Euler conversion folds the heading into the pitch): that is
Blender's detour, not a turn the user keyed, so the flight takes the short way there and
the warning says so. Quaternion keys (W, X, Y, Z) say no turn: the flight takes the short way between
them. Where two neighbouring keys sit on opposite hemispheres (``q·q' < 0``),
Blender's own curves take the long way round, a *flip*; the segment is marked as
such (Fix Quaternion Flips makes the user's own keys continuous).
"""

import numpy as np

from ... import core

__all__ = ["measure_turns", "encoded_turns", "flipped_segments", "flip_warning"]

# A step between neighbouring samples this large (degrees) is a jump, not a turn.
_JUMP_DEG = 60.0


def _log_vec(r):
    v = r[..., 1:]
    vn = np.linalg.norm(v, axis=-1)
    ang = np.arctan2(vn, r[..., 0])
    return v * np.where(vn > 0, ang / np.where(vn > 0, vn, 1.0), 1.0)[..., None]


def measure_turns(quats, at_keys):
    """Angle travelled (degrees) and turn vector (radians, in the earlier key's axes) per key.

    Parameters
    ----------
    quats : ndarray, shape (n, 4), unit, sign-continuous: the animation sampled densely
    at_keys : ndarray of int, shape (K,), the sample of each key pose (increasing)

    Returns
    -------
    turn_deg : ndarray, shape (K,), 0 for the first key
    turn_vector : ndarray, shape (K, 3), 0 for the first key
    """
    conj = np.array([1.0, -1.0, -1.0, -1.0])
    steps = 2.0 * _log_vec(core.multiply(quats[1:], quats[:-1] * conj))        # (n−1, 3), parent axes
    angles = np.degrees(np.linalg.norm(steps, axis=-1))
    sums = np.concatenate([[0.0], np.cumsum(angles)])
    vec_sums = np.concatenate([np.zeros((1, 3)), np.cumsum(steps, axis=0)])
    turn_deg = np.concatenate([[0.0], np.diff(sums[at_keys])])
    world = np.diff(vec_sums[at_keys], axis=0)
    # a segment with a jump (a keyed rotation mode, Constant keys) says no way round
    a, b = np.asarray(at_keys[:-1]), np.asarray(at_keys[1:])
    if len(a) and (b > a).any():
        # each segment's largest step, angles[a:b], in one call (the odd results, b → next a, unused)
        padded = np.append(angles, 0.0)
        largest = np.maximum.reduceat(padded, np.column_stack([a, b]).ravel())[::2]
        world[(b > a) & (largest > _JUMP_DEG)] = 0.0
    body = core.rotate(quats[at_keys[:-1]] * conj, world) if len(world) else np.zeros((0, 3))
    return turn_deg, np.concatenate([np.zeros((1, 3)), body])


def encoded_turns(mode, values):
    """Which key poses (K,) the user's keys reach by more than half a turn from the previous
    one: an Euler channel, or the axis-angle angle, changing by more than π. ``values`` (K, 3)
    Euler angles or (K, 4) angle, axis, in rotation ``mode``; False for the first, and always
    in quaternion mode."""
    values = np.asarray(values, dtype=np.float64)
    out = np.zeros(len(values), bool)
    if len(values) < 2 or mode not in core.ORDERS + ("AXIS_ANGLE",):
        return out
    channels = values[:, :1] if mode == "AXIS_ANGLE" else values
    out[1:] = (np.abs(np.diff(channels, axis=0)) > np.pi).any(axis=1)
    return out


def flipped_segments(values):
    """Which keys (K,) sit on the other hemisphere from the previous one: raw W, X, Y, Z
    key values ``values`` (K, 4) of a quaternion animation; False for the first."""
    values = np.asarray(values, dtype=np.float64)
    out = np.zeros(len(values), bool)
    if len(values) > 1:
        out[1:] = np.einsum("ij,ij->i", values[1:], values[:-1]) < 0
    return out


def flip_warning(frame0, frame1, blender_deg, flight_deg):
    """The sentence for a quaternion flip between two key poses."""
    return (f"quaternion flip between frames {frame0:g} and {frame1:g}: Blender's own curves turn "
            f"{blender_deg:.0f}°, the flight {flight_deg:.0f}° (the short way); Fix Quaternion Flips fixes your keys")

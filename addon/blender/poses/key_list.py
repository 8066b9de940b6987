"""The key pose list a target stores (``qflight.keys``), read for a bake, and its turn warnings."""

import numpy as np

from ... import core

__all__ = ["key_poses", "turn_warnings"]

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


def key_poses(target):
    """Key poses of ``target`` sorted by frame, with poses on one frame merged.

    Returns ``(frames (K,), locations (K, 3), quats (K, 4), notes)``; the later pose
    in the list wins on a shared frame, and ``notes`` says which frames were merged and
    between which poses the source animation turned more than 180°.
    Raises ``ValueError`` naming the pose for a NaN or zero rotation.
    """
    poses = target.settings.keys
    k = len(poses)
    if not k:
        return np.zeros(0), np.zeros((0, 3)), np.zeros((0, 4)), []
    frames, locs, quats = np.empty(k, np.float32), np.empty(3 * k, np.float32), np.empty(4 * k, np.float32)
    poses.foreach_get("frame", frames)
    poses.foreach_get("location", locs)
    poses.foreach_get("rotation", quats)
    turns = np.empty(k, np.float32)
    poses.foreach_get("turn_deg", turns)
    frames, locs, quats = frames.astype(float), locs.reshape(k, 3).astype(float), quats.reshape(k, 4).astype(float)
    nan = ~(np.isfinite(quats).all(axis=1) & np.isfinite(locs).all(axis=1) & np.isfinite(frames))
    if nan.any():
        i = int(np.argmax(nan))
        raise ValueError(f"key pose {i + 1} (frame {frames[i]:g}) has a value that is not a number")
    zero = ~quats.any(axis=1)
    if zero.any():
        i = int(np.argmax(zero))
        raise ValueError(f"key pose {i + 1} (frame {frames[i]:g}) has a zero rotation quaternion")
    order = np.argsort(frames, kind="stable")
    frames, locs, quats, turns = frames[order], locs[order], quats[order], turns[order]
    last_of_frame = np.append(frames[1:] != frames[:-1], True)
    notes = []
    merged = np.unique(frames[~last_of_frame])
    if len(merged):
        notes.append("merged key poses sharing frame " + ", ".join(f"{f:g}" for f in merged)
                     + " (the later one in the list is used)")
    keep = last_of_frame
    frames, locs, quats, turns = frames[keep], locs[keep], core.normalize(quats[keep]), turns[keep]
    notes += turn_warnings(frames, turns, quats)
    return frames, locs, quats, notes

"""The key pose list a target stores (``qflight.keys``), read for a bake, and its turn warnings."""

import numpy as np

from ... import core
from ...core.turns import wind_keys
from ...problems import Refused, refusal
from .turns import flip_warning

__all__ = ["POSE_FIELDS", "copy_key_poses", "key_poses", "key_poses_with_turns", "turn_warnings", "flight_turns_deg"]

# Every field of a stored key pose (``QFLIGHT_PG_key_pose``): what a copy of the list carries.
POSE_FIELDS = ("frame", "location", "rotation", "turn_deg", "turn_vector", "flipped")


def copy_key_poses(source, dest):
    """Replace the key pose list ``dest`` (a ``qflight.keys`` collection) by a copy of ``source``."""
    dest.clear()
    for pose in source:
        p = dest.add()
        for name in POSE_FIELDS:
            setattr(p, name, getattr(pose, name))

# Consecutive key poses at least this far apart (degrees) have no clear short way round.
_HALF_TURN_DEG = 179.5


def flight_turns_deg(quats, vectors):
    """How far the flight turns on each segment (degrees, (K,), 0 for the first key pose):
    the short way, or the stored turn ``vectors`` (K, 3) where they go past half a turn."""
    if len(quats) < 2:
        return np.zeros(len(quats))
    q = core.make_continuous(core.normalize(quats))
    _, L, _ = wind_keys(q, np.asarray(vectors, dtype=np.float64)[1:])
    short = np.degrees(core.angle_between(q[1:], q[:-1]))
    return np.concatenate([[0.0], short if L is None else np.degrees(2.0 * np.linalg.norm(L, axis=-1))])


def _kept(turn_deg, flight_deg):
    """Whether the flight keeps a turn the animation made: as far, within 5° and 5 %."""
    return abs(flight_deg - turn_deg) <= 5.0 + 0.05 * turn_deg


def turn_warnings(frames, turns, quats=None, vectors=None, flips=None):
    """Warnings for key segments the flight cannot take as the source animation does: it
    turned more than 180° (``turns`` (K,), degrees) in a way the stored turn ``vectors``
    (K, 3) do not keep, the poses ``quats`` (K, 4) are about 180° apart with no turn to say
    which way, or the quaternion keys flip hemisphere there (``flips`` (K,) bool)."""
    turns = np.asarray(turns, dtype=np.float64)
    apart = np.full(len(turns), np.nan)
    flight = np.full(len(turns), np.nan)
    if quats is not None and len(quats) > 1:
        apart[1:] = np.degrees(core.angle_between(quats[1:], quats[:-1]))
        flight = flight_turns_deg(quats, np.zeros((len(quats), 3)) if vectors is None else vectors)
    flips = np.zeros(len(turns), bool) if flips is None else np.asarray(flips, bool)
    half = apart >= _HALF_TURN_DEG
    out = []
    # only the segments one of the sentences below can be about (a recording has thousands)
    said = flips | half | (turns > 180.0) | (np.nan_to_num(flight, nan=0.0) > 180.0)
    for i in np.flatnonzero(said[1:]) + 1:
        span = f"frames {frames[i - 1]:g} and {frames[i]:g}"
        long_kept = not np.isnan(flight[i]) and flight[i] > 180.0
        if flips[i]:
            out.append(flip_warning(frames[i - 1], frames[i], turns[i], apart[i]))
        elif long_kept and not _kept(turns[i], flight[i]):
            out.append(f"the animation travels {turns[i]:.0f}° between {span}, the flight turns {flight[i]:.0f}° "
                       "the same way round (about one axis): add a key pose in between to follow it closer")
        elif long_kept:
            continue
        elif turns[i] > 180.0 and not (np.isfinite(flight[i]) and _kept(turns[i], flight[i])):
            short = "under 180°" if np.isnan(apart[i]) else f"the key poses are {apart[i]:.0f}° apart"
            out.append(f"the animation turns {turns[i]:.0f}° between {span}: a key pose keeps only the "
                       f"short way ({short}); add a key pose in between if the long turn is meant")
        elif half[i] and not long_kept:
            out.append(f"the key poses at {span} are 180° apart: which way round is ambiguous; "
                       "add a key pose in between")
    return out


def key_poses(target):
    """Key poses of ``target`` sorted by frame, with poses on one frame merged.

    Returns ``(frames (K,), locations (K, 3), quats (K, 4), notes)``; the later pose
    in the list wins on a shared frame, and ``notes`` says which frames were merged and
    where the flight cannot turn as the source animation did (:func:`turn_warnings`).
    Raises ``ValueError`` naming the pose for a NaN or zero rotation.
    """
    frames, locs, quats, _, notes = key_poses_with_turns(target)
    return frames, locs, quats, notes


def key_poses_with_turns(target):
    """:func:`key_poses` and each segment's turn: ``(frames, locations, quats, turns (K−1, 3), notes)``,
    ``turns`` the rotation vectors Capture measured (:mod:`.turns`), for ``core.sample(turns=...)``."""
    poses = target.settings.keys
    k = len(poses)
    if not k:
        return np.zeros(0), np.zeros((0, 3)), np.zeros((0, 4)), np.zeros((0, 3)), []
    frames, locs, quats = np.empty(k, np.float32), np.empty(3 * k, np.float32), np.empty(4 * k, np.float32)
    poses.foreach_get("frame", frames)
    poses.foreach_get("location", locs)
    poses.foreach_get("rotation", quats)
    turns, vectors, flips = np.empty(k, np.float32), np.empty(3 * k, np.float32), np.empty(k, bool)
    poses.foreach_get("turn_deg", turns)
    poses.foreach_get("turn_vector", vectors)
    poses.foreach_get("flipped", flips)
    vectors = vectors.reshape(k, 3).astype(float)
    vectors[~np.isfinite(vectors).all(axis=1)] = 0.0
    frames, locs, quats = frames.astype(float), locs.reshape(k, 3).astype(float), quats.reshape(k, 4).astype(float)
    nan = ~(np.isfinite(quats).all(axis=1) & np.isfinite(locs).all(axis=1) & np.isfinite(frames))
    if nan.any():
        i = int(np.argmax(nan))
        raise Refused([refusal(f"key pose {i + 1} (frame {frames[i]:g}) has a value that is not a number",
                               f"frame {frames[i]:g}")])
    zero = ~quats.any(axis=1)
    if zero.any():
        i = int(np.argmax(zero))
        raise Refused([refusal(f"key pose {i + 1} (frame {frames[i]:g}) has a zero rotation quaternion",
                               f"frame {frames[i]:g}")])
    order = np.argsort(frames, kind="stable")
    frames, locs, quats, turns = frames[order], locs[order], quats[order], turns[order]
    vectors, flips = vectors[order], flips[order]
    last_of_frame = np.append(frames[1:] != frames[:-1], True)
    notes = []
    merged = np.unique(frames[~last_of_frame])
    if len(merged):
        notes.append("merged key poses sharing frame " + ", ".join(f"{f:g}" for f in merged)
                     + " (the later one in the list is used)")
    keep = last_of_frame
    frames, locs, quats, turns = frames[keep], locs[keep], core.normalize(quats[keep]), turns[keep]
    vectors, flips = vectors[keep], flips[keep]
    notes += turn_warnings(frames, turns, quats, vectors, flips)
    return frames, locs, quats, vectors[1:], notes

"""Capture: how a key pose is read from the target's animation.

A key pose is what Blender evaluates for the target's local transform at a key's exact
time: active action, NLA beneath, drivers, deltas and static channels, in any rotation
mode (a baked target is read as its user's original animation).
"""

import numpy as np

from ... import core
from ...problems import raise_refusals
from ..animation import depsgraph
from ..animation.actions import ROTATION_PATHS
from ..animation.curves import evaluate_channel, rotations_to_quaternions
from ..stack import checks, planner, sources
from ..stack.original import evaluating_original, user_curves, user_rotation_mode
from .fingerprint import hand_edit_warning
from .key_list import turn_warnings

__all__ = ["capture", "capture_all", "matrix_poses"]

# Longest span (frames) over which capture follows the animation frame by frame to
# find turns of more than 180° between key poses.
_SWEEP_SPAN = 20_000


def matrix_poses(m, signs):
    """Locations (n, 3) and unit quaternions (n, 4) of local matrices ``m`` (n, 4, 4), scale
    dropped (a negative scale's mirror too: ``M = T R S`` with S signed by ``signs``, (3,) or
    (n, 3), see :func:`..stack.sources.signed_columns`)."""
    rot = m[:, :3, :3] / np.linalg.norm(m[:, :3, :3], axis=1)[:, None, :] * np.asarray(signs)[..., None, :]
    return m[:, :3, 3].copy(), core.from_matrix(rot)


def _key_frames(target, curves, path):
    """Frames holding a rotation (of the user's mode) or location key; without any, the NLA's keys."""
    # a keyed rotation mode: every rotation channel's keys are poses, and the mode's own keys
    keyed = (*ROTATION_PATHS, "rotation_mode") if checks.keyed_mode(target, curves) else (path,)
    frames = sorted({float(kp.co[0]) for fc in target.own(curves, *keyed, "location") for kp in fc.keyframe_points})
    if not frames:                   # everything pushed down into the NLA: its keys, in scene time
        frames = sources.nla_key_times(target, (path, "location"))
    return frames


def capture(target, warnings=None):
    """Replace ``target``'s key poses by one per frame that holds a rotation or location key
    (in the active action; without one, in the NLA strips beneath).

    Turns of more than 180° between two key poses are appended to ``warnings`` (a list)
    when given. Returns the number of poses. Raises ``ValueError`` (``Refused``) when the
    target cannot be edited or read, has no such keys, or a keyed rotation is no rotation;
    the key poses are then left unchanged.
    """
    frames, times = _key_times(target)
    with evaluating_original(target):
        scaled = sources.animated(target, ("scale", "delta_scale"))
        signs = sources.signed_columns(target, times if scaled else None)
        locs, quats = matrix_poses(sources.evaluated_basis(target, times), signs)
    return _store(target, frames, times, locs, quats, warnings)


def _key_times(target):
    """``(key frames (K,), sweep times (n,))`` of ``target``, refused as :func:`capture` says."""
    raise_refusals(planner.capture_problems(target))
    curves, mode = user_curves(target), user_rotation_mode(target)
    path, length = target.rotation_path(mode)
    frames = _key_frames(target, curves, path)
    if not frames:
        raise ValueError(f"'{target.name}' has no rotation or location keys to capture")
    values = evaluate_channel(target, path, length, frames, curves)
    rotations_to_quaternions(path, mode, values, np.array(frames))   # raises on no rotation
    frames = np.array(frames)
    span = frames[-1] - frames[0]
    return frames, core.sample_grid(frames, 1) if span <= _SWEEP_SPAN else frames


def _store(target, frames, times, locs, quats, warnings):
    """Store the key poses at ``frames`` from the local poses ``locs`` (n, 3), ``quats`` (n, 4) at ``times``."""
    quats = core.make_continuous(quats)
    at_keys = np.searchsorted(times, frames)
    steps = np.concatenate([[0.0], np.degrees(core.angle_between(quats[1:], quats[:-1]))])
    sums = np.concatenate([[0.0], np.cumsum(steps)[1:]])
    turns = np.concatenate([[0.0], np.diff(sums[at_keys])])
    keys = target.settings.keys
    keys.clear()
    for f, loc, q, turn in zip(frames, locs[at_keys], core.make_continuous(quats[at_keys]), turns):
        pose = keys.add()
        pose.frame, pose.location, pose.rotation, pose.turn_deg = f, tuple(loc), tuple(q), turn
    target.settings.active_key = 0
    if warnings is not None:
        warnings += turn_warnings(frames, turns, quats[at_keys])
        own = target.settings.original_action
        edited = hand_edit_warning(target, f"Capture reads your own animation{f' ({own.name!r})' if own else ''}, "
                                           "not those keys, and the next Bake replaces them")
        if edited:
            warnings.append(edited)
    return len(frames)


def _stored(target):
    return [(k.frame, tuple(k.location), tuple(k.rotation), k.turn_deg) for k in target.settings.keys], \
        target.settings.active_key


def _put_back(target, stored):
    poses, active = stored
    keys = target.settings.keys
    keys.clear()
    for f, loc, q, turn in poses:
        pose = keys.add()
        pose.frame, pose.location, pose.rotation, pose.turn_deg = f, loc, q, turn
    target.settings.active_key = active


def _one_sweep(targets):
    """Whether ``targets`` (several bones of one armature, none baked, no animated scale) can be read
    in one pass over the scene's frames."""
    return (len(targets) > 1 and all(t.kind == "BONE" and t.id == targets[0].id for t in targets)
            and not any(t.settings.is_baked or sources.animated(t, ("scale",)) for t in targets))


def capture_all(targets, warnings=None):
    """:func:`capture` each of ``targets`` (several selected bones in one step, read in one pass over
    the frames where they can be); when one is refused, every target's key poses are put back as
    they were and the refusal is raised. Returns the counts."""
    stored = [_stored(t) for t in targets]
    counts = []
    try:
        if _one_sweep(targets):
            keyed = [_key_times(t) for t in targets]              # every refusal before anything is read
            times = np.unique(np.concatenate([k[1] for k in keyed]))
            bases = depsgraph.evaluated_many(targets, times, "matrix_basis", (4, 4))
            for t, (frames, own), basis in zip(targets, keyed, bases):
                locs, quats = matrix_poses(basis[np.searchsorted(times, own)], sources.signed_columns(t))
                counts.append(_store(t, frames, own, locs, quats, warnings))
        else:
            for t in targets:
                counts.append(capture(t, warnings))
    except ValueError:
        for t, kept in zip(targets, stored):
            _put_back(t, kept)
        raise
    return counts

"""Capture: how a key pose is read from the target's animation.

A key pose is what Blender evaluates for the target's local transform at a key's exact
time: active action, NLA beneath, drivers, deltas and static channels, in any rotation
mode (a baked target is read as its user's original animation).
"""

import numpy as np

from ... import core, options
from ...problems import Problem, Refused, raise_refusals, refusal, warning
from ..animation import depsgraph
from ..animation.actions import ROTATION_PATHS
from ..animation.curves import evaluate_channel, rotations_to_quaternions
from ..stack import checks, planner, sources
from ..stack.original import evaluating_original, user_curves, user_rotation_mode
from .fingerprint import hand_edit_warning
from .key_list import turn_warnings
from .turns import encoded_turns, flipped_segments, measure_turns

__all__ = ["capture", "capture_all", "matrix_poses"]

# Longest span (frames) over which capture follows the animation frame by frame to
# find turns of more than 180° between key poses.
_SWEEP_SPAN = 20_000


def _per_frame(mode, values, frames):
    """Samples per frame to follow the animation: enough that a turn its keys encode moves
    20° a sample on average (one a frame for the rest), within :data:`_SWEEP_SPAN` samples."""
    if len(frames) < 2 or mode not in (*core.ORDERS, "AXIS_ANGLE"):
        return 1
    channels = np.asarray(values, dtype=np.float64)[:, :1 if mode == "AXIS_ANGLE" else 3]
    rate = np.degrees(np.abs(np.diff(channels, axis=0)).max(axis=1) / np.diff(frames)).max()
    return int(np.clip(np.ceil(rate / 20.0), 1, max(1, _SWEEP_SPAN // max(frames[-1] - frames[0], 1))))


def _sweep_times(mode, values, frames):
    """The times capture follows the animation at: every frame, and inside each key segment whose
    channels move faster than 20° a frame :func:`_per_frame` samples a frame (a recording keyed on
    every frame is read at its keys, not at 10 or more samples a frame over all of it)."""
    per = _per_frame(mode, values, frames)
    grid = core.sample_grid(frames, 1)
    if per == 1:
        return grid
    channels = np.asarray(values, dtype=np.float64)[:, :1 if mode == "AXIS_ANGLE" else 3]
    fast = np.degrees(np.abs(np.diff(channels, axis=0)).max(axis=1) / np.diff(frames)) > 20.0
    dense = core.sample_grid(frames, per)
    segment = np.clip(np.searchsorted(frames, dense, side="right") - 1, 0, len(frames) - 2)
    return np.union1d(grid, dense[fast[segment]])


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
    columns = [_key_columns(fc) for fc in target.own(curves, *keyed, "location")]
    frames = np.unique(np.concatenate(columns)).tolist() if columns else []
    if not frames:                   # everything pushed down into the NLA: its keys, in scene time
        frames = sources.nla_key_times(target, (path, "location"))
    return frames


def _key_columns(fc):
    """The frames of ``fc``'s keys (float32 as stored, read in one call)."""
    co = np.empty(2 * len(fc.keyframe_points), np.float32)
    fc.keyframe_points.foreach_get("co", co)
    return co[0::2].astype(np.float64)


def _readable(target, frames, times, basis, signs):
    """The samples whose local matrix has a rotation: a scale of 0 flattens it. Refused at a key
    time (its pose cannot be read); between keys those samples are left out of the turn sweep."""
    flat = (np.linalg.norm(basis[:, :3, :3], axis=1) < 1e-12).any(axis=1)
    if not flat.any():
        return times, basis, signs
    at_keys = flat[np.searchsorted(times, frames)]
    if at_keys.any():
        bad = frames[at_keys]
        more = f" (and {len(bad) - 1} more)" if len(bad) > 1 else ""
        raise Refused([refusal(f"the scale of '{target.name}' is 0 at frame {bad[0]:g}{more}, so its rotation "
                               "there cannot be read: key a scale that is not 0 (e.g. 0.001) at that key first",
                               *(f"{f:g}" for f in bad))])
    keep = ~flat
    signs = np.asarray(signs)
    return times[keep], basis[keep], signs[keep] if signs.ndim == 2 else signs


def capture(target, warnings=None):
    """Replace ``target``'s key poses by one per frame that holds a rotation or location key
    (in the active action; without one, in the NLA strips beneath).

    Each pose keeps how far and which way the animation turned from the previous one
    (:mod:`.turns`); turns the flight cannot keep, and quaternion flips, are appended to
    ``warnings`` (a list) when given. Returns the number of poses. Raises ``ValueError`` (``Refused``) when the
    target cannot be edited or read, has no such keys, or a keyed rotation is no rotation;
    the key poses are then left unchanged.
    """
    frames, times, keyed = _key_times(target)
    with evaluating_original(target):
        scaled = sources.animated(target, ("scale", "delta_scale"))
        signs = sources.signed_columns(target, times if scaled else None)
        basis = sources.evaluated_basis(target, times)
    times, basis, signs = _readable(target, frames, times, basis, signs)
    locs, quats = matrix_poses(basis, signs)
    return _store(target, frames, times, locs, quats, keyed, warnings)


def _key_times(target):
    """``(key frames (K,), sweep times (n,), (mode, keyed values (K, L), keyed mode))`` of ``target``,
    refused as :func:`capture` says."""
    raise_refusals(planner.capture_problems(target))
    curves, mode = user_curves(target), user_rotation_mode(target)
    path, length = target.rotation_path(mode)
    frames = _key_frames(target, curves, path)
    if not frames:
        raise Refused([refusal(f"'{target.name}' has no rotation or location keys to capture", target.name)])
    outside = [f for f in (min(frames), max(frames)) if not options.KEY_FRAME.lo <= f <= options.KEY_FRAME.hi]
    if outside:
        raise Refused([refusal(f"'{target.name}' has keys at frame {outside[0]:.10g}, outside the frames Blender "
                               f"plays ({options.KEY_FRAME.accepted}): move its keys inside", f"frame {outside[0]:.10g}")])
    values = evaluate_channel(target, path, length, frames, curves)
    rotations_to_quaternions(path, mode, values, np.array(frames))   # raises on no rotation
    frames = np.array(frames)
    span = frames[-1] - frames[0]
    times = _sweep_times(mode, values, frames) if span <= _SWEEP_SPAN else frames
    return frames, times, (mode, values, checks.keyed_mode(target, curves))


def _store(target, frames, times, locs, quats, keyed, warnings):
    """Store the key poses at ``frames`` from the local poses ``locs`` (n, 3), ``quats`` (n, 4) at
    ``times``; ``keyed`` as :func:`_key_times` gives it (what the user's keys encode)."""
    mode, values, keyed_mode = keyed
    quats = core.make_continuous(quats)
    at_keys = np.searchsorted(times, frames)
    turns, vectors = measure_turns(quats, at_keys)
    # the flight follows the turns the user's keys encode (quaternion keys: none; a flip is marked)
    flips = flipped_segments(values) if mode == "QUATERNION" else np.zeros(len(frames), bool)
    kept = encoded_turns(mode, values) & (not keyed_mode)
    vectors[~kept] = 0.0
    _set_poses(target.settings.keys, (frames, locs[at_keys], core.make_continuous(quats[at_keys]), turns,
                                      vectors, flips))
    target.settings.active_key = 0
    if warnings is not None:
        warnings += turn_warnings(frames, turns, quats[at_keys], vectors, flips)
        own = target.settings.original_action
        edited = hand_edit_warning(target, f"Capture reads your own animation{f' ({own.name!r})' if own else ''}, "
                                           "not those keys, and the next Bake replaces them")
        if edited:
            warnings.append(edited)
    return len(frames)


# The stored fields of a key pose and their widths, as foreach_get/foreach_set read and write them.
_FIELDS = (("frame", 1), ("location", 3), ("rotation", 4), ("turn_deg", 1), ("turn_vector", 3), ("flipped", 1))


def _set_poses(keys, columns):
    """Replace the key poses ``keys`` by ``columns`` (one array per :data:`_FIELDS` field, K rows),
    each field written in one call (a recording has a pose at every frame)."""
    keys.clear()
    k = len(columns[0])
    for _ in range(k):
        keys.add()
    for (name, _), values in zip(_FIELDS, columns):
        dtype = bool if name == "flipped" else np.float32
        keys.foreach_set(name, np.ascontiguousarray(values, dtype=dtype).ravel())


def _stored(target):
    keys = target.settings.keys
    columns = []
    for name, width in _FIELDS:
        values = np.empty(len(keys) * width, bool if name == "flipped" else np.float32)
        keys.foreach_get(name, values)
        columns.append(values.reshape(-1, width) if width > 1 else values)
    return columns, target.settings.active_key


def _put_back(target, stored):
    columns, active = stored
    _set_poses(target.settings.keys, columns)
    target.settings.active_key = active


def _one_sweep(targets):
    """Whether ``targets`` (several bones of one armature, none baked, no animated scale) can be read
    in one pass over the scene's frames."""
    return (len(targets) > 1 and all(t.kind == "BONE" and t.id == targets[0].id for t in targets)
            and not any(t.settings.is_baked or sources.animated(t, ("scale",)) for t in targets))


def _named(warnings, target, found):
    """``found`` (a target's warnings) added to ``warnings``, each sentence after the target's name
    (several bones' warnings say which bone, as the bake's do: a warning is said once)."""
    for w in found:
        p = w if isinstance(w, Problem) else warning(str(w))
        warnings.append(Problem(p.severity, f"'{target.name}': {p.sentence}", p.names))


def capture_all(targets, warnings=None, named=False):
    """:func:`capture` each of ``targets`` (several selected bones in one step, read in one pass over
    the frames where they can be); when one is refused, every target's key poses are put back as
    they were and the refusal is raised. Returns the counts. ``named``: each warning appended to
    ``warnings`` names its target (``'NAME': sentence``)."""
    # A linked target's key poses cannot be written (foreach_set leaves them as they are, silently):
    # refused before its list is touched.
    raise_refusals([checks.linked_problem(t) for t in targets])
    stored = [_stored(t) for t in targets]
    counts = []
    own = (lambda: []) if named and warnings is not None else (lambda: warnings)
    try:
        if _one_sweep(targets):
            keyed = [_key_times(t) for t in targets]              # every refusal before anything is read
            times = np.unique(np.concatenate([k[1] for k in keyed]))
            bases = depsgraph.evaluated_many(targets, times, "matrix_basis", (4, 4))
            for t, (frames, times_t, info), basis in zip(targets, keyed, bases):
                times_t, basis, signs = _readable(t, frames, times_t, basis[np.searchsorted(times, times_t)],
                                                  sources.signed_columns(t))
                locs, quats = matrix_poses(basis, signs)
                found = own()
                counts.append(_store(t, frames, times_t, locs, quats, info, found))
                if found is not warnings:
                    _named(warnings, t, found)
        else:
            for t in targets:
                found = own()
                counts.append(capture(t, found))
                if found is not warnings:
                    _named(warnings, t, found)
    except ValueError:
        for t, kept in zip(targets, stored):
            _put_back(t, kept)
        raise
    return counts

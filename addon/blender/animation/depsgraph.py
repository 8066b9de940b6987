"""What the depsgraph evaluates: world orientations and rotation channels over time.

The one place that steps the scene through sample times to read evaluated targets
(:mod:`.target`): world matrices after parents, constraints, drivers and NLA, and the
values of each target's own rotation channel (what its Euler gimbal or its quaternion
curves do).
"""

from contextlib import contextmanager

import bpy
import numpy as np

from ... import core
from ...problems import Refused, refusal

__all__ = ["evaluated_rotations", "evaluated_matrices", "evaluated_values", "evaluated_many"]


@contextmanager
def _stepping(times):
    """An iterator that sets the scene to each of ``times`` in turn (fractional and negative
    frames via ``frame_set(frame, subframe=)``) and yields its index; the scene's frame
    and subframe are put back when the block ends, also on error."""
    t = np.asarray(times, dtype=np.float64)
    whole = np.floor(t)
    frames, subs = whole.astype(int).tolist(), (t - whole).tolist()
    scene = bpy.context.scene
    keep = scene.frame_current, scene.frame_subframe

    def steps():
        for i, (f, sub) in enumerate(zip(frames, subs)):
            scene.frame_set(f, subframe=sub)
            yield i
    try:
        yield steps()
    finally:
        scene.frame_set(keep[0], subframe=keep[1])


def evaluated_rotations(targets, times):
    """World orientation and own rotation channel of each target at each time.

    One pass over ``times`` (fractional and negative frames included, via
    ``scene.frame_set(frame, subframe=)``), reading every target at each step; the
    scene's current frame and subframe are put back afterwards, also on error.

    Parameters
    ----------
    targets : sequence of :class:`~.target.Target`
    times : array_like, shape (n,), frames

    Returns
    -------
    list, one ``(quats (n, 4), channel (n, L), path)`` per object: the world rotation
    (scale removed, signs made continuous) and the raw values of the target's rotation
    channel ``path`` ('rotation_euler', 'rotation_quaternion' or 'rotation_axis_angle')
    """
    t = np.asarray(times, dtype=np.float64)
    paths = [tg.rotation_path()[0] for tg in targets]
    reader = _Bulk(targets, paths, len(t)) if _Bulk.shared(targets) else _OneByOne(targets, paths, len(t))
    with _stepping(t) as steps:
        for i in steps:
            reader.read(i)
    mats, chans = reader.result()                                   # (m, n, 4, 4), path -> (m, n, L)
    rot = mats[:, :, :3, :3]
    scale = np.linalg.norm(rot, axis=-2, keepdims=True)
    flat = (scale < 1e-12).any(axis=(-2, -1))
    if flat.any():                                                    # a scale of 0: no rotation to read
        j, i = np.argwhere(flat)[0]
        raise Refused([refusal(f"the world scale of '{targets[j].name}' is 0 at frame {t[i]:g}, so its rotation there "
                               "cannot be measured: key a scale that is not 0 (e.g. 0.001) there first",
                               targets[j].name, f"frame {t[i]:g}")])
    rot = rot / scale                                                 # columns: M = R S
    rot[..., :, 0] *= np.where(np.linalg.det(rot) < 0, -1.0, 1.0)[..., None]   # mirrored: S has a -1
    quats = core.make_continuous(core.from_matrix(rot)) if len(t) else np.empty((len(targets), 0, 4))
    return [(quats[j], chans[p][j], p) for j, p in enumerate(paths)]


_SIZES = {"rotation_euler": 3, "rotation_quaternion": 4, "rotation_axis_angle": 4}


class _Bulk:
    """Reads all object targets with one ``foreach_get`` per property and step, straight
    into preallocated rows, when they share a collection (the comparison's)."""

    @staticmethod
    def shared(targets):
        if not targets or any(tg.kind != "OBJECT" for tg in targets):
            return None
        objects = [tg.id for tg in targets]
        return next((c for c in objects[0].users_collection
                     if all(o.name in c.objects and c.objects[o.name] == o for o in objects)), None)

    def __init__(self, targets, paths, n):
        self.coll = self.shared(targets)
        objects = [tg.id for tg in targets]
        members = self.coll.objects[:]
        self.idx = np.array([next(k for k, m in enumerate(members) if m == o) for o in objects])
        self.size = len(members)
        self.paths = paths
        self.raw = {"matrix_world": np.empty((n, 16 * self.size), dtype=np.float32)}
        for p in set(paths):
            self.raw[p] = np.empty((n, _SIZES[p] * self.size), dtype=np.float32)

    def read(self, i):
        for p, rows in self.raw.items():
            self.coll.objects.foreach_get(p, rows[i])

    def result(self):
        n = len(self.raw["matrix_world"])
        # foreach_get gives matrix_world column-major (as stored): transpose to rows
        m = self.raw["matrix_world"].reshape(n, self.size, 4, 4)[:, self.idx].transpose(1, 0, 3, 2)
        chans = {p: np.swapaxes(self.raw[p].reshape(n, self.size, -1)[:, self.idx], 0, 1).astype(np.float64)
                 for p in set(self.paths)}
        return m.astype(np.float64), chans


class _OneByOne:
    """Reads each target's matrix and channel in turn (targets in no shared collection)."""

    def __init__(self, targets, paths, n):
        self.targets, self.paths = targets, paths
        self.mats = np.empty((len(targets), n, 4, 4))
        self.chans = {p: np.empty((len(targets), n, _SIZES[p])) for p in set(paths)}

    def read(self, i):
        for j, (tg, p) in enumerate(zip(self.targets, self.paths)):
            self.mats[j, i] = tg.world_matrix(tg.owner)
            self.chans[p][j, i] = getattr(tg.owner, p)

    def result(self):
        return self.mats, self.chans


def evaluated_matrices(target, times, attr="matrix_world"):
    """The evaluated 4×4 matrix ``attr`` of ``target`` at each time: array (n, 4, 4).

    ``attr`` is ``'matrix_world'`` or ``'matrix_basis'`` (the local transform from the
    target's own channels after action, NLA, drivers and deltas, before parent and
    constraints). Same stepping and frame restore as :func:`evaluated_rotations`.
    """
    return evaluated_values(target, times, attr, (4, 4))


def evaluated_values(target, times, attr, shape):
    """The evaluated property ``attr`` (of ``shape``) of ``target`` at each time: array (n, *shape)."""
    t = np.asarray(times, dtype=np.float64)
    out = np.empty((len(t), *shape))
    with _stepping(t) as steps:
        for i in steps:
            owner = target.evaluated(bpy.context.evaluated_depsgraph_get())
            out[i] = target.world_matrix(owner) if attr == "matrix_world" else getattr(owner, attr)
    return out


def evaluated_many(targets, times, attr, shape):
    """The evaluated property ``attr`` (of ``shape``) of each of ``targets`` at each time, in one pass
    over ``times``: list of arrays (n, *shape), one per target."""
    t = np.asarray(times, dtype=np.float64)
    out = [np.empty((len(t), *shape)) for _ in targets]
    with _stepping(t) as steps:
        for i in steps:
            dg = bpy.context.evaluated_depsgraph_get()
            for tg, rows in zip(targets, out):
                owner = tg.evaluated(dg)
                rows[i] = tg.world_matrix(owner) if attr == "matrix_world" else getattr(owner, attr)
    return out

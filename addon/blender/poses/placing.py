"""Key poses added by hand: the target's current transform, the 3D view's eye, an aim."""

import numpy as np

from ... import core
from ...problems import Refused, raise_refusals, refusal
from ..stack import checks, sources
from .capture import matrix_poses

__all__ = ["current_pose", "world_to_local", "view_pose", "aimed_rotation", "add_pose"]


def current_pose(target):
    """Local ``(location (3,), quaternion (4,))`` of ``target``'s current transform, deltas included."""
    locs, quats = matrix_poses(np.array(target.owner.matrix_basis, dtype=np.float64)[None],
                               sources.signed_columns(target))
    return locs[0], quats[0]


def world_to_local(target, world):
    """Local 4×4 matrix of ``target`` that gives ``world`` (4×4) under its parent."""
    return np.linalg.solve(target.parent_matrix(), np.asarray(world, dtype=np.float64))


def _pose_of_matrix(m):
    rot = m[:3, :3] / np.linalg.norm(m[:3, :3], axis=0)       # drop scale
    return m[:3, 3].copy(), core.from_matrix(rot)


def view_pose(target, region_3d):
    """Local pose that puts ``target`` where the 3D view's eye is, looking where it looks.

    The eye is built from the view's pivot, rotation and distance rather than read from
    ``view_matrix``, which is only refreshed on a redraw (never, in background mode).
    """
    rot = core.to_matrix(tuple(region_3d.view_rotation))
    world = np.eye(4)
    world[:3, :3] = rot
    world[:3, 3] = np.array(region_3d.view_location) + rot @ [0.0, 0.0, region_3d.view_distance]
    return _pose_of_matrix(world_to_local(target, world))


def aimed_rotation(target, location, aim):
    """Local rotation that aims ``target`` (at local ``location``) at the object ``aim`` with a level horizon."""
    world = np.eye(4)
    world[:3, 3] = location
    world = target.parent_matrix() @ world
    eye = world[:3, 3]
    goal = np.array(aim.matrix_world.translation, dtype=np.float64)
    if np.linalg.norm(goal - eye) < 1e-9:
        raise Refused([refusal(f"'{aim.name}' is at the camera's position: there is nothing to aim at", aim.name)])
    world[:3, :3] = core.to_matrix(core.look_at(goal - eye))
    return _pose_of_matrix(world_to_local(target, world))[1]


def add_pose(target, frame, location, quat):
    """Insert a key pose at ``frame`` (replacing one already there). Returns True if replaced.

    The new pose, and the one after it, keep no measured turn (the flight takes the short way
    into and out of it; Capture measures turns again).

    Raises ``ValueError`` before writing when ``target`` cannot be edited (linked data).
    """
    raise_refusals([checks.editable_problem(target)])
    keys = target.settings.keys
    q = core.normalize(quat)
    existing = [i for i, p in enumerate(keys) if abs(p.frame - frame) < 1e-6]
    if existing:
        pose, replaced = keys[existing[0]], True
    else:
        pose, replaced = keys.add(), False
    pose.frame, pose.location, pose.rotation = float(frame), tuple(map(float, location)), tuple(q)
    pose.turn_deg, pose.turn_vector, pose.flipped = 0.0, (0.0, 0.0, 0.0), False     # no turn measured
    # keep the list in frame order: move the new pose up to its place
    idx = existing[0] if replaced else len(keys) - 1
    while idx > 0 and keys[idx - 1].frame > keys[idx].frame:
        keys.move(idx, idx - 1)
        idx -= 1
    target.settings.active_key = idx
    if idx + 1 < len(keys):                  # the next pose's turn was measured from another pose
        keys[idx + 1].turn_deg, keys[idx + 1].turn_vector, keys[idx + 1].flipped = 0.0, (0.0, 0.0, 0.0), False
    return replaced

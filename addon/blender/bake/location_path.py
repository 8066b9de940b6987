"""The location path through the key poses, written as Bezier (SMOOTH) or LINEAR keys."""

from ...core.paths import key_velocities
from ..animation.keyframes import write_bezier_channels, write_channels

__all__ = ["key_poses_path", "write_key_pose_path"]


def key_poses_path(frames, locs, mode):
    """What the location curves need on the keys' timing: (mode, frames, locs, velocities)."""
    vel = key_velocities(locs, frames) if mode == "SMOOTH" else None
    return mode, frames, locs, vel


def write_key_pose_path(target, path):
    """Write the location path through the key poses (see :func:`key_poses_path`)."""
    mode, frames, locs, vel = path
    if mode == "SMOOTH":
        write_bezier_channels(target.id, target.path("location"), frames, locs, vel, target.group)
    else:
        write_channels(target.id, target.path("location"), frames, locs, target.group)

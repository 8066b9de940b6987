"""Is the user's own Euler animation near gimbal lock? (Cheap enough for a panel.)"""

import numpy as np

from ..stack.original import user_curves, user_rotation_mode

__all__ = ["near_gimbal_lock"]


def near_gimbal_lock(target, margin_deg=5.0):
    """A warning sentence when ``target``'s Euler keys come within ``margin_deg`` of the lock.

    Reads only the middle angle's keys (bulk): a key within the margin of ±90° (mod
    180°), or two neighbouring keys on either side of ±90°, which the curve between
    them must cross. Returns None when the animation is not Euler or stays clear.
    """
    curves, mode = user_curves(target), user_rotation_mode(target)
    if mode not in ("XYZ", "XZY", "YXZ", "YZX", "ZXY", "ZYX"):
        return None
    middle = "XYZ".index(mode[1])
    fc = next((c for c in target.own(curves, "rotation_euler") if c.array_index == middle), None)
    if fc is None or len(fc.keyframe_points) == 0:
        return None
    co = np.empty(2 * len(fc.keyframe_points), dtype=np.float32)
    fc.keyframe_points.foreach_get("co", co)
    deg = np.degrees(co[1::2].astype(np.float64))
    off = np.mod(deg - 90.0, 180.0)                    # 0 at ±90°, 90, 270 ...
    dist = np.minimum(off, 180.0 - off)
    crossing = np.floor((deg[1:] - 90.0) / 180.0) != np.floor((deg[:-1] - 90.0) / 180.0)
    if (dist <= margin_deg).any() or crossing.any():
        return f"Euler {mode}: the {mode[1]} angle reaches gimbal lock (±90°)"
    return None

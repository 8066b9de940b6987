"""The comparison's figures computed independently, for the tests: from the depsgraph's
world matrices sampled on the test's own grid, with the test's own numpy (rotation
matrices, no quaternions, none of the product's functions)."""

import math

import bpy
import numpy as np


def own_grid(key_frames, per_frame):
    """Every 1/per_frame step within the key range, and every key time."""
    kf = np.asarray(key_frames, dtype=np.float64)
    steps = np.arange(math.ceil(kf[0] * per_frame - 1e-9), math.floor(kf[-1] * per_frame + 1e-9) + 1) / per_frame
    steps = steps[np.abs(steps[:, None] - kf[None, :]).min(axis=1) > 1e-6]
    return np.union1d(steps, kf)


def depsgraph_samples(obj, times):
    """World rotation matrices (n, 3, 3) and the evaluated rotation channel (n, L) of
    ``obj`` at ``times``; the current frame is put back."""
    sc = bpy.context.scene
    keep = sc.frame_current, sc.frame_subframe
    path = {"QUATERNION": "rotation_quaternion", "AXIS_ANGLE": "rotation_axis_angle"}.get(
        obj.rotation_mode, "rotation_euler")
    mats, chans = [], []
    for t in times:
        f = math.floor(t)
        sc.frame_set(f, subframe=float(t - f))
        ev = obj.evaluated_get(bpy.context.evaluated_depsgraph_get())
        m = np.array(ev.matrix_world, dtype=np.float64)[:3, :3]
        mats.append(m / np.linalg.norm(m, axis=0))
        chans.append(list(getattr(ev, path)))
    sc.frame_set(keep[0], subframe=keep[1])
    return np.array(mats), np.array(chans)


def rotvec(m):
    """Rotation vectors (axis × angle in radians) of rotation matrices (..., 3, 3)."""
    v = 0.5 * np.stack([m[..., 2, 1] - m[..., 1, 2], m[..., 0, 2] - m[..., 2, 0], m[..., 1, 0] - m[..., 0, 1]], -1)
    s = np.linalg.norm(v, axis=-1)
    c = 0.5 * (np.trace(m, axis1=-2, axis2=-1) - 1.0)
    ang = np.arctan2(s, c)
    return v * np.where(s > 1e-15, ang / np.where(s > 1e-15, s, 1.0), 1.0)[..., None]


def angle_deg(a, b):
    """Angle (degrees) of the rotation taking matrices ``a`` to ``b`` (broadcasting)."""
    return np.degrees(np.linalg.norm(rotvec(b @ np.swapaxes(a, -1, -2)), axis=-1))


def figures(obj, key_frames, per_frame, reference=None, order="XYZ", margin_deg=5.0, norms=False):
    """The figures of one twin, as the test computes them. ``reference``: the SQUAD
    twin's matrices on the same grid; ``norms``: measure |q| of its quaternion channel."""
    kf = np.asarray(key_frames, dtype=np.float64)
    t = own_grid(kf, per_frame)
    m, ch = depsgraph_samples(obj, t)
    rel = m[1:] @ np.swapaxes(m[:-1], -1, -2)                        # world frame: R_{k+1} R_kᵀ
    w = np.degrees(rotvec(rel)) / np.diff(t)[:, None]               # °/frame
    speed = np.linalg.norm(w, axis=1)
    mid = 0.5 * (t[1:] + t[:-1])
    acc = np.diff(w, axis=0) / np.diff(mid)[:, None]
    key_m = m[[int(np.argmin(np.abs(t - f))) for f in kf]]
    steps = angle_deg(m[:-1], m[1:])
    geodesic = angle_deg(key_m[:-1], key_m[1:]).sum()
    out = {
        "times": t, "matrices": m, "channels": ch, "speeds": speed,
        "peak_speed_deg_per_frame": speed.max(),
        "peak_speed_frame": t[int(np.argmax(speed))],
        "mean_speed_deg_per_frame": speed.mean(),
        "rms_acceleration_deg_per_frame2": np.sqrt((acc ** 2).sum(axis=1).mean()),
        "key_velocity_jumps_deg_per_frame": key_jumps(obj, kf),
        "travelled_deg": steps.sum(),
        "geodesic_key_to_key_deg": geodesic,
        "travel_ratio": steps.sum() / geodesic,
    }
    a, c = "XYZ".index(order[0]), "XYZ".index(order[2])
    if obj.rotation_mode == order:                                   # the twin's own Euler gimbal
        off = np.mod(np.degrees(ch[:, "XYZ".index(order[1])]) - 90.0, 180.0)
        off = np.minimum(off, 180.0 - off)
        out["max_euler_channel_step_deg"] = np.degrees(np.abs(np.diff(ch, axis=0))).max()
    else:                                    # the middle angle of what the quaternion channels hold
        w, x, y, z = (ch / np.linalg.norm(ch, axis=1, keepdims=True)).T
        local = np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
                          [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
                          [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)]]).transpose(2, 0, 1)
        off = 90.0 - np.degrees(np.arcsin(np.minimum(np.abs(local[:, c, a]), 1.0)))
    out["gimbal_frames"] = sorted({float(f) for f in np.round(t[off <= margin_deg])})
    if norms:
        out["min_quaternion_norm"] = np.linalg.norm(ch, axis=1).min()
    if reference is not None:
        dev = angle_deg(m, reference)
        out["max_deviation_from_squad_deg"] = dev.max()
        out["mean_deviation_from_squad_deg"] = dev.mean()
    return out


def key_jumps(obj, key_frames, offsets=np.arange(1, 11) / 100.0):
    """|ω after − ω before| (°/frame) at each interior key: each side's velocity is the
    slope at the key of a cubic (with a free constant) fitted to the rotation vectors
    of R(t_k ± s) R(t_k)ᵀ, so no acceleration term remains."""
    out = []
    for f in np.asarray(key_frames, dtype=np.float64)[1:-1]:
        side = []
        for sign in (-1.0, 1.0):
            s = sign * offsets
            m, _ = depsgraph_samples(obj, np.concatenate([[f], f + s]))
            r = np.degrees(rotvec(m[1:] @ m[0].T))
            side.append(np.polyfit(np.concatenate([[0.0], s]), np.vstack([[0, 0, 0], r]), 3)[-2])
        out.append(float(np.linalg.norm(side[1] - side[0])))
    return out

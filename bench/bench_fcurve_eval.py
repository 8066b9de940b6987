"""Benchmark ``addon.core.fcurve_eval`` against Blender's own ways of evaluating F-curves.

Run with any bpy Python (``.venvs/bench/bin/python`` or ``.venvs/bpy-5.0.1/bin/python``):
``python bench/bench_fcurve_eval.py``. A bake-like quaternion curve, 4 channels x
10,000 Bezier keys (one a frame, FREE handles a third of the way along the slope),
is evaluated at 8 times a frame (about 80,000 times x 4 channels = 320,000 points),
all in this one process, medians of repeats timed in rounds (each method once a round):

- ``evaluate_shared``: the 4 channels at once, one parameter solve per time;
- ``evaluate`` per channel (4 solves per time); the key read-back (``foreach_get``) apart;
- the ``fcurve.evaluate`` loop, one call per point;
- the scratch-action bulk sampling of ``addon/blender/fcurves.py`` (``sample_curves``:
  keys copied with frames x 8 and ``convert_to_samples``), its lines copied here.

Every method's values are checked to be the same float32 as the ``fcurve.evaluate``
loop's before anything is timed.
"""

import argparse
import os
import statistics
import sys
import time

import bpy
import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
from addon.core import fcurve_eval as fe  # noqa: E402

_SLOTTED = hasattr(bpy.types, "ActionSlot")
_HANDLE_TYPES = bpy.types.Keyframe.bl_rna.properties["handle_left_type"].enum_items
_BEZIER = bpy.types.Keyframe.bl_rna.properties["interpolation"].enum_items["BEZIER"].value


def interleaved_medians(methods, repeats, slow, slow_repeats):
    """Median seconds of each method, timed in rounds (every method once a round), so
    that other work on the machine weighs on all of them alike; ``slow`` runs only in
    the first ``slow_repeats`` rounds."""
    times = {name: [] for name in methods}
    for r in range(repeats):
        for name, fn in methods.items():
            if name == slow and r >= slow_repeats:
                continue
            t0 = time.perf_counter()
            fn()
            times[name].append(time.perf_counter() - t0)
    return {name: statistics.median(ts) for name, ts in times.items()}


def bake_like_curves(n):
    """4 F-curves of a scratch object's action with ``n`` Bezier keys of a smooth flight."""
    obj = bpy.data.objects.new("bench", None)
    bpy.context.scene.collection.objects.link(obj)
    obj.rotation_mode = "QUATERNION"
    action = bpy.data.actions.new("bench")
    obj.animation_data_create().action = action
    x = np.arange(1.0, n + 1)
    s = x / n
    angle = 40.0 * s + 0.5 * np.sin(97 * s)
    axis = np.stack([np.cos(7 * s), np.sin(7 * s), 0.5 + 0.3 * np.sin(11 * s)], axis=1)
    axis /= np.linalg.norm(axis, axis=1, keepdims=True)
    q = np.concatenate([np.cos(angle / 2)[:, None], np.sin(angle / 2)[:, None] * axis], axis=1)
    slope = np.gradient(q, x, axis=0)
    curves = []
    for i in range(4):
        if hasattr(action, "fcurve_ensure_for_datablock"):
            fc = action.fcurve_ensure_for_datablock(obj, "rotation_quaternion", index=i)
        else:
            fc = action.fcurves.new("rotation_quaternion", index=i)
        kp = fc.keyframe_points
        kp.add(n)
        for name, (fx, fy) in (("co", (x, q[:, i])), ("handle_left", (x - 1 / 3, q[:, i] - slope[:, i] / 3)),
                               ("handle_right", (x + 1 / 3, q[:, i] + slope[:, i] / 3))):
            kp.foreach_set(name, np.stack([fx, fy], axis=1).astype(np.float32).ravel())
        for name in ("handle_left_type", "handle_right_type"):
            kp.foreach_set(name, np.full(n, _HANDLE_TYPES["FREE"].value, dtype=np.int32))
        kp.foreach_set("interpolation", np.full(n, _BEZIER, dtype=np.int32))
        fc.update()
        curves.append(fc)
    return curves


def read_keys(curves):
    """The curves' keys as stored, through ``foreach_get``."""
    out = []
    for fc in curves:
        kp = fc.keyframe_points
        n = len(kp)
        bufs = [np.empty(2 * n, dtype=np.float32) for _ in range(3)]
        for name, buf in zip(("co", "handle_left", "handle_right"), bufs):
            kp.foreach_get(name, buf)
        ipo = np.empty(n, dtype=np.int32)
        kp.foreach_get("interpolation", ipo)
        out.append(fe.CurveKeys.from_flat(*bufs, ipo, fc.extrapolation))
    return out


def shared(keys, times):
    k0 = keys[0]
    ys = [np.stack([getattr(k, a) for k in keys], axis=1) for a in ("y", "ly", "ry")]
    return fe.evaluate_shared(k0.x, k0.lx, k0.rx, *ys, k0.interpolation, k0.extrapolation, times)


# The scratch-action sampling, copied from addon/blender/fcurves.py (sample_curves and
# its helpers) so that this bench does not depend on that module's location.
_KEY_FIELDS = (("co", 2, np.float32), ("handle_left", 2, np.float32), ("handle_right", 2, np.float32),
               ("interpolation", 1, np.int32), ("handle_left_type", 1, np.int32),
               ("handle_right_type", 1, np.int32), ("easing", 1, np.int32))


def _scratch_collection(action):
    if not _SLOTTED:
        return action.fcurves
    slot = action.slots.new(id_type="OBJECT", name="Sampling")
    strip = action.layers.new("Sampling").strips.new(type="KEYFRAME")
    return strip.channelbag(slot, ensure=True).fcurves


def sample_curves(curves, per_frame, start, end):
    lo, hi = int(np.ceil(start * per_frame)), int(np.floor(end * per_frame))
    m = hi - lo + 1
    out = np.empty((m, len(curves)))
    action = bpy.data.actions.new("qflight sampling")
    try:
        scratch = _scratch_collection(action)
        pts = np.empty(2 * m, dtype=np.float32)
        for c, src in enumerate(curves):
            n = len(src.keyframe_points)
            dst = scratch.new("qflight_sampling", index=c)
            dst.keyframe_points.add(n)
            for name, width, dtype in _KEY_FIELDS:
                buf = np.empty(width * n, dtype=dtype)
                src.keyframe_points.foreach_get(name, buf)
                if width == 2:
                    buf[0::2] *= per_frame
                elif name.endswith("_type"):
                    buf[:] = _HANDLE_TYPES["FREE"].value
                dst.keyframe_points.foreach_set(name, buf)
            dst.extrapolation = src.extrapolation
            dst.update()
            dst.convert_to_samples(lo, hi + 1)
            dst.sampled_points.foreach_get("co", pts)
            out[:, c] = pts[1::2]
    finally:
        bpy.data.actions.remove(action)
    return np.arange(lo, hi + 1) / per_frame, out


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--keys", type=int, default=10_000)
    ap.add_argument("--per-frame", type=int, default=8)
    ap.add_argument("--repeats", type=int, default=7)
    args = ap.parse_args(argv)
    bpy.ops.wm.read_homefile(use_empty=True)
    curves = bake_like_curves(args.keys)
    keys = read_keys(curves)
    for k in keys[1:]:
        assert all(np.array_equal(getattr(k, a), getattr(keys[0], a)) for a in ("x", "lx", "rx"))
    times, sampled = sample_curves(curves, args.per_frame, 1.0, float(args.keys))
    points = times.size * len(curves)

    def loop():
        return np.array([[fc.evaluate(t) for t in times.tolist()] for fc in curves], dtype=np.float32).T

    methods = {
        "evaluate_shared (4 channels, one solve)": lambda: shared(keys, times),
        "evaluate, each channel": lambda: np.stack([fe.evaluate(k, times) for k in keys], axis=1),
        "key read-back (foreach_get) + evaluate_shared": lambda: shared(read_keys(curves), times),
        "fcurve.evaluate loop": loop,
        "scratch action + convert_to_samples": lambda: sample_curves(curves, args.per_frame, 1.0,
                                                                       float(args.keys))[1],
    }
    ref = loop()
    code = 0
    for name, fn in methods.items():
        got = np.asarray(fn(), dtype=np.float32)
        same = got.view(np.int32) == ref.view(np.int32)
        if not same.all():
            print(f"MISMATCH: {name}: {int((~same).sum())} of {same.size} values differ from fcurve.evaluate")
            code = 1
    assert np.array_equal(sampled.astype(np.float32), ref)
    timings = interleaved_medians(methods, args.repeats, "fcurve.evaluate loop", 3)
    base = timings["evaluate_shared (4 channels, one solve)"]
    print(f"\nBlender {bpy.app.version_string}, numpy {np.__version__}: {len(curves)} channels x "
          f"{args.keys:,} Bezier keys, {args.per_frame} times a frame: {times.size:,} times, "
          f"{points:,} points; every value equal to fcurve.evaluate's: {'yes' if code == 0 else 'NO'}")
    print(f"{'method':48s} {'ms':>9s} {'ns/point':>9s} {'vs shared':>10s}")
    for name, secs in timings.items():
        print(f"{name:48s} {secs * 1e3:9.2f} {secs / points * 1e9:9.1f} {secs / base:9.2f}x")
    return code


if __name__ == "__main__":
    code = main()
    sys.stdout.flush()
    os._exit(code)            # 4.2 and 4.5 may crash or hang at interpreter exit

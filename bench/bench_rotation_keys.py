"""Rotation keys against Blender's Graph Editor Decimate, on three flights, at 0.01° and 0.05°.

Run with any bpy Python (``.venvs/bpy-5.0.1/bin/python bench/bench_rotation_keys.py``).
All in one process, for each flight of ``bench/rotation_flights.py`` and tolerance:

- ours: ``qflight.bake`` at that tolerance (Bezier keys shared by the four channels,
  the key poses among them): keys per channel, the error it reports and time;
- Decimate: our dense Bezier bake (tolerance 0), then Graph Editor ▸ Key ▸ Decimate
  (Error Margin) with the largest margin, found by bisection, that keeps the same
  maximum angle; keys per channel (the most of the four) and time of one Decimate;
- LINEAR sparse: the fewest LINEAR keys (greedy, shared, candidates on the check
  grid) within the tolerance, as the bake wrote before Bezier keys.

Every error is measured the same way: Blender's ``fcurve.evaluate`` of the written
curves at 8 check times per frame against the exact curve.
"""

import os
import sys
import time

import bpy
import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path[:0] = [os.path.join(HERE, ".."), HERE]
import addon  # noqa: E402
from addon import core  # noqa: E402

from addon.core.sparse import reduce_keys, rotation_span_errors  # noqa: E402
from addon.blender.animation import actions
from addon.blender.animation import keyframes
from graph_editor import graph_op  # noqa: E402
from rotation_flights import FLIGHTS  # noqa: E402

CHECK = 8
TOLERANCES = (0.01, 0.05)


def op(name, obj, **kw):
    with bpy.context.temp_override(active_object=obj, object=obj, selected_objects=[obj]):
        return getattr(bpy.ops.qflight, name)("EXEC_DEFAULT", **kw)


def camera(frames, quats):
    bpy.ops.wm.read_homefile(use_empty=True)
    cam = bpy.data.objects.new("Cam", bpy.data.cameras.new("Cam"))
    bpy.context.scene.collection.objects.link(cam)
    cam.rotation_mode = "QUATERNION"
    keyframes.key_property(cam, "rotation_quaternion", frames, quats)
    op("capture_keys", cam)
    return cam


def rotation_curves(obj):
    return {fc.array_index: fc for fc in actions.object_fcurves(obj) if fc.data_path == "rotation_quaternion"}


def error_deg(obj, tc, exact):
    curves = rotation_curves(obj)
    held = np.array([list(map(curves[i].evaluate, tc.tolist())) for i in range(4)]).T
    return float(np.degrees(core.angle_between(held, exact).max()))


def key_count(obj):
    return max(len(fc.keyframe_points) for fc in rotation_curves(obj).values())


def decimate(obj, margin):
    """Graph Editor ▸ Key ▸ Decimate (Error Margin) on obj's rotation curves, headless; its time."""
    return graph_op(obj, "decimate", "rotation_quaternion", mode="ERROR", remove_error_margin=margin)


def best_decimate(cam, tol, tc, exact, steps=14):
    """Fewest keys Decimate reaches within ``tol``: bisection on log(margin)."""
    lo, hi = np.log(1e-7), np.log(1e-1)
    best = None
    for _ in range(steps):
        mid = 0.5 * (lo + hi)
        op("bake", cam, tolerance_deg=0.0)
        seconds = decimate(cam, float(np.exp(mid)))
        err, keys = error_deg(cam, tc, exact), key_count(cam)
        if err <= tol:
            lo = mid
            if best is None or keys < best[0]:
                best = (keys, err, seconds, float(np.exp(mid)))
        else:
            hi = mid
    return best


def linear_sparse(cam, frames, quats, tol, tc, exact):
    t0 = time.perf_counter()
    keep = reduce_keys(len(tc), rotation_span_errors(tc, exact), 0.98 * tol - 1e-5, np.searchsorted(tc, frames))
    seconds = time.perf_counter() - t0
    keyframes.write_channels(cam, "rotation_quaternion", tc[keep], exact[keep])
    return len(keep), error_deg(cam, tc, exact), seconds


def main():
    addon.register()
    rows = []
    for flight in FLIGHTS:
        name, frames, quats = flight()
        cam = camera(frames, quats)
        poses = np.array([tuple(p.rotation) for p in cam.qflight.keys])        # float32, as captured
        tc = core.sample_grid(frames, CHECK)
        exact = core.sample(poses, frames, tc)
        for tol in TOLERANCES:
            t0 = time.perf_counter()
            op("bake", cam, tolerance_deg=tol)
            ours_s = time.perf_counter() - t0
            ours = (key_count(cam), error_deg(cam, tc, exact), cam.qflight.last_error_deg, ours_s)
            dec = best_decimate(cam, tol, tc, exact)
            lin = linear_sparse(cam, frames, poses, tol, tc, exact)
            rows.append((name, int(frames[-1] - frames[0]), len(frames), tol, ours, dec, lin))
            print(f"{name:12s} {tol:.2f}°  ours {ours[0]:3d} keys ({ours[1]:.4f}°, reported {ours[2]:.4f}°, "
                  f"{ours[3] * 1e3:.0f} ms)  Decimate {dec[0]:3d} keys ({dec[1]:.4f}°, margin {dec[3]:.2e}, "
                  f"{dec[2] * 1e3:.1f} ms)  LINEAR {lin[0]:4d} keys ({lin[1]:.4f}°, {lin[2] * 1e3:.0f} ms)",
                  flush=True)
    print("\n| flight | frames | key poses | tolerance | ours (keys per channel) | Decimate | LINEAR sparse "
          "| ours / Decimate | ours / LINEAR |")
    print("|---|---|---|---|---|---|---|---|---|")
    for name, span, k, tol, ours, dec, lin in rows:
        print(f"| {name} | {span} | {k} | {tol}° | {ours[0]} ({ours[1]:.4f}°) | {dec[0]} ({dec[1]:.4f}°) "
              f"| {lin[0]} ({lin[1]:.4f}°) | {ours[0] / dec[0]:.2f} | {ours[0] / lin[0]:.3f} |")
    print("\n| flight | tolerance | ours: whole sparse bake | Decimate: one call | LINEAR: the selection |")
    print("|---|---|---|---|---|")
    for name, span, k, tol, ours, dec, lin in rows:
        print(f"| {name} | {tol}° | {ours[3] * 1e3:.0f} ms | {dec[2] * 1e3:.0f} ms | {lin[2] * 1e3:.0f} ms |")
    addon.unregister()


if __name__ == "__main__":
    main()

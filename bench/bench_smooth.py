"""Smoothing recorded cameras: ours against Blender's Graph Editor Smooth Keys and Butterworth Smooth.

Run with any bpy Python (``.venvs/bpy-5.0.1/bin/python bench/bench_smooth.py``). All in one
process, for each synthetic recording (``addon.samples.flights.recording``: a known smooth path
plus jitter, one pose a frame, keyed in Euler XYZ as auto-keying records it):

- ours: ``qflight.bake`` with Smooth :data:`DEG` (SLERP between the recorded frames);
- Smooth Keys (``graph.smooth``) on the recorded Euler curves, 1 to 40 passes;
- Butterworth Smooth (``graph.butterworth_smooth``, 4.2+), order 4, at 30 cutoff frequencies
  from 0.1 to 12 Hz (24 fps).

Of each, the setting kept is the one closest to the truth among those whose largest departure
from the recording stays within ours (their departure is not monotone in the passes or the
cutoff, and choosing by the truth is the most generous choice for them). So all three are
compared at the same largest departure from the recording, measured alike: Blender's own evaluation of the curves
(``convert_to_samples`` in bulk) at 8 check times a frame against the recording SLERPed
between its frames. Figures: RMS distance to the truth at the frames, RMS angular
acceleration at the frames (the jitter), keys per channel, and the time of the call(s).
The Graph Editor operators run headless in a Graph Editor area (blender-api-notes.md § 12).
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
from addon.blender.animation import actions, keyframes  # noqa: E402
from addon.blender.animation.curves import evaluate_bulk  # noqa: E402
from addon.blender.compare.native import euler_keys  # noqa: E402
from addon.core.smoothing import rms_angular_acceleration  # noqa: E402
from addon.samples.flights import recording  # noqa: E402
from graph_editor import graph_op  # noqa: E402

DEG = 1.0
CHECK = 8
RUNS = [(kind, seed) for kind in ("slow_pan", "handheld", "gimbal") for seed in (0, 1, 2)]
_FIELDS = (("co", 2), ("handle_left", 2), ("handle_right", 2))


def op(name, obj, **kw):
    with bpy.context.temp_override(active_object=obj, object=obj, selected_objects=[obj]):
        return getattr(bpy.ops.qflight, name)("EXEC_DEFAULT", **kw)


def curves(obj, path):
    found = {fc.array_index: fc for fc in actions.object_fcurves(obj) if fc.data_path == path}
    return [found[i] for i in sorted(found)]


def held(obj, path, f):
    steps = np.arange(int(np.ceil(f[0] * CHECK)), int(np.floor(f[-1] * CHECK)) + 1) / CHECK
    v = evaluate_bulk(curves(obj, path), steps)
    return core.normalize(v) if path == "rotation_quaternion" else core.from_euler(v, "XYZ")


def snapshot(obj):
    out = []
    for fc in curves(obj, "rotation_euler"):
        n = len(fc.keyframe_points)
        bufs = {}
        for name, width in _FIELDS:
            bufs[name] = np.empty(width * n, np.float32)
            fc.keyframe_points.foreach_get(name, bufs[name])
        out.append(bufs)
    return out


def put_back(obj, snap):
    for fc, bufs in zip(curves(obj, "rotation_euler"), snap):
        for name, _ in _FIELDS:
            fc.keyframe_points.foreach_set(name, bufs[name])
        fc.update()


def figures(q_tc, tc, rec, qc, seconds, keys):
    f = rec.frames
    at = np.searchsorted(tc, f)
    to_truth = np.degrees(core.angle_between(q_tc[at], rec.truth_quaternions))
    return dict(departure=float(np.degrees(core.angle_between(q_tc, qc)).max()),
                truth=float(np.sqrt(np.mean(to_truth ** 2))), jitter=rms_angular_acceleration(q_tc[at], f),
                keys=keys, ms=seconds * 1e3)


def recorded_camera(rec):
    bpy.ops.wm.read_homefile(use_empty=True)
    bpy.context.scene.render.fps = 24
    cam = bpy.data.objects.new("Rec", bpy.data.cameras.new("Rec"))
    bpy.context.scene.collection.objects.link(cam)
    cam.rotation_mode = "XYZ"
    keyframes.key_property(cam, "rotation_euler", rec.frames, euler_keys(rec.quaternions, "XYZ"))
    op("capture_keys", cam)
    return cam


def _better(best, fig, limit):
    return fig["departure"] <= limit and (best is None or fig["truth"] < best["truth"])


def smooth_keys(cam, snap, limit, tc, rec, qc, most=40):
    best, seconds = None, 0.0
    put_back(cam, snap)
    for passes in range(1, most + 1):
        seconds += graph_op(cam, "smooth", "rotation_euler")
        fig = dict(figures(held(cam, "rotation_euler", rec.frames), tc, rec, qc, seconds, len(rec.frames)),
                   passes=passes)
        if _better(best, fig, limit):
            best = fig
    return best


def butterworth(cam, snap, limit, tc, rec, qc):
    best = None
    for cutoff in np.geomspace(0.1, 12.0, 30):          # Hz at 24 fps: low smooths more
        put_back(cam, snap)
        seconds = graph_op(cam, "butterworth_smooth", "rotation_euler", cutoff_frequency=float(cutoff), filter_order=4,
                           samples_per_frame=1, blend=1.0, blend_in_out=1)
        fig = dict(figures(held(cam, "rotation_euler", rec.frames), tc, rec, qc, seconds, len(rec.frames)),
                   cutoff=float(cutoff))
        if _better(best, fig, limit):
            best = fig
    return best


def long_bake(n=10_000):
    """Ours on a 10,000-frame recording: the whole qflight.bake with Smooth (median of 3)."""
    rec = recording("handheld", n, 0)
    cam = recorded_camera(rec)
    times = []
    for _ in range(3):
        t0 = time.perf_counter()
        op("bake", cam, smooth_deg=DEG)
        times.append(time.perf_counter() - t0)
    return float(np.median(times)), cam.qflight.last_keys, cam.qflight.last_error_deg


def main():
    addon.register()
    rows = []
    for kind, seed in RUNS:
        rec = recording(kind, 240, seed)
        cam = recorded_camera(rec)
        f = rec.frames
        tc = core.sample_grid(f, CHECK)
        qc = core.sample(rec.quaternions, f, tc, "SLERP")
        recorded = figures(held(cam, "rotation_euler", f), tc, rec, qc, 0.0, len(f))
        snap = snapshot(cam)
        t0 = time.perf_counter()
        op("bake", cam, smooth_deg=DEG, method="SLERP")
        ours = figures(held(cam, "rotation_quaternion", f), tc, rec, qc, time.perf_counter() - t0, cam.qflight.last_keys)
        op("restore_keys", cam)
        limit = ours["departure"]
        sk = smooth_keys(cam, snap, limit, tc, rec, qc)
        bw = butterworth(cam, snap, limit, tc, rec, qc)
        rows.append((kind, seed, recorded, ours, sk, bw))
        print(f"{kind:9s} {seed}  recording {recorded['truth']:.3f}° from the truth, jitter {recorded['jitter']:.3f} | "
              f"ours {ours['truth']:.3f}° {ours['jitter']:.4f} {ours['keys']} keys dep {ours['departure']:.3f}° | "
              f"Smooth Keys {sk} | Butterworth {bw}", flush=True)
    print(f"\nBlender {bpy.app.version_string}, Smooth {DEG:g}°, 240 frames, each method at most ours' largest "
          "departure from the recording\n")
    print("| recording | seed | largest departure (ours / Smooth Keys / Butterworth) | distance to the truth, RMS "
          "(recording / ours / Smooth Keys / Butterworth) | RMS angular acceleration, °/frame² | keys per channel "
          "| time (ours: whole bake / Smooth Keys: all passes / Butterworth: one call) |")
    print("|---|---|---|---|---|---|---|")

    def fmt(d, key, spec, group=()):
        if d is None:
            return "–"
        text = format(d[key], spec)
        best = min(g[key] for g in group if g is not None) if group else None
        return f"**{text}**" if group and d[key] == best else text
    for kind, seed, rec, o, sk, bw in rows:
        g = (o, sk, bw)
        print(f"| {kind.replace('_', ' ')} | {seed} | {o['departure']:.3f}° / {fmt(sk, 'departure', '.3f')}° "
              f"({fmt(sk, 'passes', 'd')} passes) / {fmt(bw, 'departure', '.3f')}° ({fmt(bw, 'cutoff', '.2f')} Hz) "
              f"| {rec['truth']:.3f}° / {fmt(o, 'truth', '.3f', g)}° / {fmt(sk, 'truth', '.3f', g)}° / "
              f"{fmt(bw, 'truth', '.3f', g)}° "
              f"| {rec['jitter']:.3f} / {fmt(o, 'jitter', '.4f', g)} / {fmt(sk, 'jitter', '.4f', g)} / "
              f"{fmt(bw, 'jitter', '.4f', g)} "
              f"| {fmt(o, 'keys', 'd', g)} / {fmt(sk, 'keys', 'd')} / {fmt(bw, 'keys', 'd')} "
              f"| {o['ms']:.0f} / {fmt(sk, 'ms', '.0f')} / {fmt(bw, 'ms', '.0f')} ms |")
    seconds, keys, err = long_bake()
    print(f"\n10,000 recorded frames (handheld): the whole smoothed qflight.bake in {seconds * 1e3:.0f} ms "
          f"(median of 3), {keys} rotation keys, largest departure {err:.3f}°")
    addon.unregister()


if __name__ == "__main__":
    main()

"""Benchmark ``qflight.bake`` against the bare bulk write and Blender's own Bake Action.

Run with ``make bench-bake`` (the bpy 5.0.1 venv), or any bpy Python:
``python bench/bench_bake.py``. A 10,000-frame flight with 50 key poses, SQUAD,
every frame; medians of 5 repeats, all in this one process:

- bare bulk write: ``keyframe_points.add`` + ``foreach_set`` (+ ``update``) of the same
  keys the bake writes (Bezier rotation keys with handles at every frame on 4 channels;
  location at the 50 key poses on 3, Bezier for SMOOTH), precomputed, into a fresh
  action: the floor for any bake;
- the rotation keying alone (the curve and its derivative, the handles, the write);
- the measurement alone: Blender's own evaluation of the written rotation curves at
  8 check times a frame (80,000 times, 4 channels) against the exact curve;
- ``qflight.bake`` (EXEC_DEFAULT, tolerance 0), for both location modes: all of it;
- ``nla.bake`` (Bake Action) over the same frames and channels, of the user's own
  Euler animation: what Blender offers instead;
- the sparse selection of key frames over the 10,000 frames (``fit_keys``) at 0.01° and
  0.05°, and the whole sparse bake: keys written, Blender-evaluated error and time.
"""

import os
import statistics
import sys
import time

import bpy
import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
import addon  # noqa: E402
from addon import core  # noqa: E402
from addon.core.paths import key_velocities  # noqa: E402
from addon.core.bezier_fit import fit_keys  # noqa: E402

from addon.blender.bake import rotation_keys as br
from addon.operation_options import BakeOptions as BakeRequest
from addon.blender.animation import keyframes
from addon.blender.animation.target import Target  # noqa: E402

FRAMES, POSES, REPEATS = 10_000, 50, 5


def median(fn, repeats=REPEATS, setup=None):
    times = []
    for _ in range(repeats):
        if setup:
            setup()
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return statistics.median(times)


def paired(fa, fb, repeats=9, setup=None):
    """Medians of ``fa`` and ``fb`` timed alternately, and the median of their ratios
    ``fb / fa`` (robust when other work shares the machine)."""
    ta, tb = [], []
    for _ in range(repeats):
        for fn, out in ((fa, ta), (fb, tb)):
            if setup:
                setup()
            t0 = time.perf_counter()
            fn()
            out.append(time.perf_counter() - t0)
    return statistics.median(ta), statistics.median(tb), statistics.median(np.array(tb) / np.array(ta))


def scene():
    bpy.ops.wm.read_homefile(use_empty=True)
    rng = np.random.default_rng(3)
    frames = np.linspace(1, FRAMES + 1, POSES).round()
    euler = np.cumsum(rng.uniform(-0.3, 0.3, (POSES, 3)), axis=0) + [1.3, 0, 0]
    locs = np.cumsum(rng.uniform(-2, 2, (POSES, 3)), axis=0)
    cam = bpy.data.objects.new("Cam", bpy.data.cameras.new("Cam"))
    bpy.context.scene.collection.objects.link(cam)
    keyframes.key_property(cam, "rotation_euler", frames, euler)
    keyframes.key_property(cam, "location", frames, locs)
    bpy.context.scene.frame_start, bpy.context.scene.frame_end = 1, FRAMES + 1
    return cam


def op(name, obj, **kw):
    with bpy.context.temp_override(active_object=obj, object=obj, selected_objects=[obj],
                                   selected_editable_objects=[obj]):
        return getattr(bpy.ops.qflight, name)("EXEC_DEFAULT", **kw)


def main():
    addon.register()
    try:
        cam = scene()
        op("capture_keys", cam)
        s = cam.qflight
        kf = np.array([p.frame for p in s.keys])
        kq = np.array([tuple(p.rotation) for p in s.keys])
        kl = np.array([tuple(p.location) for p in s.keys])
        t = core.sample_grid(kf, 1)
        dense = BakeRequest(method="SQUAD", tolerance_deg=0.0)
        flight = core.Flight(kq, kf, "SQUAD")
        plan = br.plan_keys(flight, t, dense)

        bare_obj = bpy.data.objects.new("Bare", None)
        bpy.context.scene.collection.objects.link(bare_obj)

        def fresh_action():
            ad = bare_obj.animation_data or bare_obj.animation_data_create()
            old = ad.action
            ad.action = bpy.data.actions.new("Bare")
            if old is not None:
                bpy.data.actions.remove(old)

        vel = key_velocities(kl, kf)

        def bare(mode):
            """The same keys as the bake writes, written bare: rotation every sample,
            location at the key poses (Bezier handles for SMOOTH, LINEAR otherwise)."""
            keyframes.write_bezier_keys(bare_obj, "rotation_quaternion", plan.keys, plan.aligned)
            if mode == "SMOOTH":
                keyframes.write_bezier_channels(bare_obj, "location", kf, kl, vel)
            else:
                keyframes.write_channels(bare_obj, "location", kf, kl)
        t_bare = {m: median(lambda m=m: bare(m), setup=fresh_action) for m in ("SMOOTH", "LINEAR")}
        t_bare_rot, t_keying, r_keying = paired(
            lambda: keyframes.write_bezier_keys(bare_obj, "rotation_quaternion", plan.keys, plan.aligned),
            lambda: br.write_keys(Target(bare_obj), br.plan_keys(flight, t, dense)), setup=fresh_action)
        tc, qc = br.check_values(flight, t, dense.subframes)
        plan.tc, plan.qc = tc, qc
        br.write_keys(Target(bare_obj), plan)
        t_measure = median(lambda: br.measure_error_deg(Target(bare_obj), plan))
        t_measure_check = median(lambda: br.check_values(flight, t, dense.subframes))
        fits = {}
        for tol in (0.01, 0.05):
            curve = br.exact_curve(flight, t, 1)
            keyed = np.searchsorted(t, kf)
            fits[tol] = (median(lambda: fit_keys(curve, tol, keyed), repeats=3),
                         len(fit_keys(curve, tol, keyed)[0]))
        t_bake = {m: median(lambda m=m: op("bake", cam, method="SQUAD", tolerance_deg=0.0,
                                            location_interpolation=m)) for m in ("SMOOTH", "LINEAR")}
        # the whole bake and its measuring part, timed alternately (their ratio is robust)
        t_meas_p, t_bake_p, _ = paired(lambda: br.measure_error_deg(Target(bare_obj), plan),
                                       lambda: op("bake", cam, method="SQUAD", tolerance_deg=0.0))
        keys = s.last_keys

        def restore():
            if s.is_baked:
                op("restore_keys", cam)
            for o in bpy.data.objects:
                o.select_set(o == cam)
            bpy.context.view_layer.objects.active = cam
        kw = dict(frame_start=int(kf[0]), frame_end=int(kf[-1]), only_selected=True,
                  visual_keying=False, bake_types={"OBJECT"})
        kw_same = dict(kw)
        if "channel_types" in bpy.ops.nla.bake.get_rna_type().properties:
            kw_same["channel_types"] = {"LOCATION", "ROTATION"}
        nla_copy = {}

        def nla_setup():
            restore()
            if "copy" in nla_copy:
                bpy.data.objects.remove(nla_copy.pop("copy"))
            c = cam.copy()
            c.animation_data.action = cam.animation_data.action.copy()
            bpy.context.scene.collection.objects.link(c)
            for o in bpy.data.objects:
                o.select_set(o == c)
            bpy.context.view_layer.objects.active = c
            nla_copy["copy"] = c

        def nla(options):
            with bpy.context.temp_override(active_object=nla_copy["copy"], selected_objects=[nla_copy["copy"]],
                                           selected_editable_objects=[nla_copy["copy"]]):
                bpy.ops.nla.bake(**options)
        t_nla = median(lambda: nla(kw_same), repeats=3, setup=nla_setup)
        t_nla_default = median(lambda: nla(kw), repeats=3, setup=nla_setup)

        restore()
        t_sparse = median(lambda: op("bake", cam, method="SQUAD", tolerance_deg=0.01), repeats=3)
        print(f"\nBlender {bpy.app.version_string}: {FRAMES:,}-frame flight, {POSES} key poses, SQUAD, every frame")
        print(f"  ({keys} rotation keys on 4 channels; location exact with {len(kf)} keys on 3 channels)")
        print(f"  rotation: bare bulk write of the Bezier keys {t_bare_rot * 1e3:6.1f} ms, keying (curve, derivative, "
              f"handles, write) {t_keying * 1e3:6.1f} ms: {r_keying:4.2f}x (median of paired ratios; target <= 1.5x)")
        print(f"  measuring Blender's evaluation at {len(tc):,} check times x 4 channels {t_measure * 1e3:6.1f} ms "
              f"back to back (+ the exact curve there {t_measure_check * 1e3:5.1f} ms): {t_measure / t_bare_rot:4.2f}x "
              "the bare write (target about 0.5x)")
        print(f"  timed alternately: the whole dense qflight.bake {t_bake_p * 1e3:6.1f} ms, and measuring "
              f"{t_meas_p * 1e3:6.1f} ms: {t_meas_p / t_bare_rot:4.2f}x the bare write")
        for tol, (secs, nk) in fits.items():
            print(f"  sparse selection of the 10,000 frames at {tol} deg: {secs * 1e3:6.1f} ms, {nk} keys "
                  f"(target < 150 ms)")
        for m in ("SMOOTH", "LINEAR"):
            print(f"  location {m}: bare bulk write of the same keys {t_bare[m] * 1e3:6.1f} ms, qflight.bake "
                  f"{t_bake[m] * 1e3:6.1f} ms = {t_bake[m] / t_bare[m]:4.2f}x (target <= 1.5x); "
                  f"nla.bake {t_nla / t_bake[m]:5.1f}x slower (target >= 10x); nla.bake / keying alone "
                  f"{t_nla / t_keying:5.1f}x")
        print(f"  nla.bake (Bake Action), location+rotation {t_nla * 1e3:.1f} ms; "
              f"its default channels {t_nla_default * 1e3:.1f} ms")
        print(f"  sparse bake at 0.01 deg       {t_sparse * 1e3:8.1f} ms  {s.last_keys} rotation keys, "
              f"max error {s.last_error_deg:.4f} deg (evaluated on the written F-curves)")
        _print_profile(lambda: op("bake", cam, method="SQUAD", tolerance_deg=0.0), t_bare["SMOOTH"])
    finally:
        addon.unregister()
    return 0


# The phases of a dense bake, by the library function that does each (cumulative profile times).
_PHASES = (("reading the key poses, the stack's plan, the Flight", "bake.py", "prepare"),
           ("the exact curve and slopes at the samples, the handles", "rotation_keys.py", "plan_keys"),
           ("writing the rotation keys (the bare write's work)", "rotation_keys.py", "write_keys"),
           ("the exact curve at the check times", "rotation_keys.py", "check_values"),
           ("Blender's evaluation of the written curves there, the error", "rotation_keys.py", "measure_error_deg"),
           ("noticing hand edits (the flight action's fingerprint, before and after)", "fingerprint.py",
            "flight_fingerprint"))


def _print_profile(bake, bare_ms, repeats=5):
    """Where a dense bake's time goes, from a cProfile of ``repeats`` bakes: each phase in ms a bake
    and as a multiple of the bare write (``bare_ms`` seconds), so the ratio's rest is named."""
    import cProfile
    import pstats
    prof = cProfile.Profile()
    prof.enable()
    for _ in range(repeats):
        bake()
    prof.disable()
    stats = pstats.Stats(prof).stats
    whole = sum(v[3] for k, v in stats.items() if k[2] == "bake" and k[0].endswith("bake.py")) / repeats
    print(f"  where a dense bake's time goes (cProfile, {repeats} bakes, {whole * 1e3:.1f} ms each with the "
          f"profiler's overhead):")
    for label, file, fn in _PHASES:
        secs = sum(v[3] for k, v in stats.items() if k[2] == fn and k[0].endswith(file)) / repeats
        print(f"    {label:74s} {secs * 1e3:6.1f} ms  {secs / bare_ms:4.2f}x the bare write")


if __name__ == "__main__":
    code = main()
    sys.stdout.flush()
    os._exit(code)

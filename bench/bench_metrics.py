"""Benchmark the comparison metrics: a 10,000-frame flight, four twins.

Run with ``make bench`` (or any bpy Python: ``python bench/bench_metrics.py``).
The figures are measured on what the depsgraph evaluates, so their floor is Blender
stepping the scene through the sample times. Target, as a ratio against that peer
measured in the same run: ``measure_twins`` (stepping, reading four twins, all the
numpy) within 1.5× of a bare ``frame_set`` loop over the same times; the numpy part
printed on its own.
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

from addon.core.metrics import flight_metrics, key_probe_times  # noqa: E402
from addon.blender.compare import measure as compare_measure
from addon.blender.compare import build as compare_build
from addon.operation_options import CompareOptions
from addon.blender.animation.target import Target  # noqa: E402
from bench_bake import FRAMES, op, scene  # noqa: E402


def bare_steps(times):
    sc = bpy.context.scene
    for t in times:
        f = int(np.floor(t))
        sc.frame_set(f, subframe=float(t - f))


def main():
    addon.register()
    try:
        cam = scene()
        op("capture_keys", cam)
        req = CompareOptions(subframes=1)
        twins = compare_build.build_twins(Target(cam), req)
        kf = np.array(sorted(p.frame for p in cam.qflight.keys))
        t = core.sample_grid(kf, req.subframes)
        probes = key_probe_times(kf)
        all_t = np.concatenate([t, probes.ravel()])
        ev = compare_measure.evaluate_twins(twins, all_t)
        n = len(t)
        bare, comp, totals = [], [], []
        for _ in range(5):
            t0 = time.perf_counter()
            bare_steps(all_t)
            t1 = time.perf_counter()
            ref = ev["SQUAD"][0][:n]
            for k, (q, e, r) in ev.items():
                flight_metrics(q[:n], t, kf, ref, req.euler_order, req.margin_deg, None if e is None else e[:n],
                               None if r is None else r[:n], key_probes=q[n:].reshape(probes.shape + (4,)))
            t2 = time.perf_counter()
            compare_measure.measure_twins(twins, kf, req)
            t3 = time.perf_counter()
            bare.append(t1 - t0)
            comp.append(t2 - t1)
            totals.append(t3 - t2)
        med = statistics.median
        ratio = med(totals) / med(bare)
        print(f"\nBlender {bpy.app.version_string}: metrics of {len(twins)} twins over {FRAMES:,} frames "
              f"({len(all_t):,} sample times)")
        print(f"  bare frame_set loop (the peer)   {med(bare) * 1e3:7.1f} ms")
        print(f"  computation (numpy)              {med(comp) * 1e3:7.1f} ms")
        print(f"  measure_twins, all of it         {med(totals) * 1e3:7.1f} ms  = {ratio:.2f}× the peer "
              f"(target ≤ 1.5×: {'met' if ratio <= 1.5 else 'MISSED'})")
    finally:
        addon.unregister()
    return 0


if __name__ == "__main__":
    code = main()
    sys.stdout.flush()
    os._exit(code)

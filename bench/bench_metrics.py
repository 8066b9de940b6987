"""Benchmark the comparison metrics: a 10,000-frame flight, four twins.

Run with ``make bench`` (or any bpy Python: ``python bench/bench_metrics.py``).
Target: metrics for all four twins, Blender's evaluation included, in under 0.2 s;
printed split into evaluation (reading Blender's F-curves) and computation (numpy).
"""

import os
import statistics
import sys
import time

import bpy
import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
import addon  # noqa: E402
from addon.blender import compare  # noqa: E402
from addon.core.metrics import flight_metrics  # noqa: E402
from bench_bake import FRAMES, op, scene  # noqa: E402


def main():
    addon.register()
    try:
        cam = scene()
        op("capture_keys", cam)
        req = compare.CompareRequest(subframes=1)
        twins = compare.build_twins(cam, req)
        kf = np.array(sorted(p.frame for p in cam.qflight.keys))
        t = np.arange(kf[0], kf[-1] + 0.5)
        ev_times, comp_times, totals = [], [], []
        for _ in range(5):
            t0 = time.perf_counter()
            ev = {k: compare.evaluate_twin(tw, t) for k, tw in twins.items()}
            t1 = time.perf_counter()
            ref = ev["SQUAD"][0]
            for k, (q, e, n) in ev.items():
                flight_metrics(q, t, kf, ref, req.euler_order, req.margin_deg, e, n)
            t2 = time.perf_counter()
            compare.measure_twins(twins, kf, req)
            t3 = time.perf_counter()
            ev_times.append(t1 - t0)
            comp_times.append(t2 - t1)
            totals.append(t3 - t2)
        med = statistics.median
        print(f"\nBlender {bpy.app.version_string}: metrics of {len(twins)} twins over {FRAMES:,} frames")
        print(f"  evaluation (Blender's F-curves)  {med(ev_times) * 1e3:7.1f} ms")
        print(f"  computation (numpy)              {med(comp_times) * 1e3:7.1f} ms")
        print(f"  measure_twins, all of it         {med(totals) * 1e3:7.1f} ms  (target < 200 ms: "
              f"{'met' if med(totals) < 0.2 else 'MISSED'})")
    finally:
        addon.unregister()
    return 0


if __name__ == "__main__":
    code = main()
    sys.stdout.flush()
    os._exit(code)

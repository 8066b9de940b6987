"""Benchmark ``addon.core.sample`` against scipy, numpy-quaternion and mathutils.

Run with ``make bench``. Everything is timed in this one process (the bench venv holds
bpy 5.0.1, so mathutils is Blender's own): medians of at least 5 repeats, for K = 10
and 1000 keys at n = 1e5 and 1e6 sample times, and the ratios printed. Results are
checked against a float64 reference before they are timed.

Peers:
- scipy ``Slerp`` (piecewise SLERP; scipy has no SQUAD),
- numpy-quaternion ``slerp_vectorized`` called per segment, and its ``squad``
  (SQUAD is compared at uniform key times, where numpy-quaternion's formula is
  Shoemake's and both codes compute the same curve),
- a ``mathutils.Quaternion.slerp`` loop (n ≤ 1e5 only: it is a Python loop).
"""

import argparse
import os
import statistics
import sys
import time

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
from addon import core  # noqa: E402

TARGETS = {"SLERP": {"numpy-quaternion": 4.0, "scipy": 10.0}, "SQUAD": {"numpy-quaternion": 5.0}}


def median_time(fn, repeats):
    fn()                                          # warm-up (imports, page faults)
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return statistics.median(times)


def flight(K, rng):
    """K keys of a smooth camera flight: 20-30° turns about a slowly drifting axis."""
    i = np.arange(K)
    axis = np.stack([np.ones(K), 0.4 * np.sin(i / 5.0), 0.4 * np.cos(i / 7.0)], axis=-1)
    steps = core.from_axis_angle(axis, np.radians(rng.uniform(20, 30, K)))
    keys = np.empty((K, 4))
    keys[0] = [1.0, 0.0, 0.0, 0.0]
    for j in range(1, K):                          # K small products: setup, not timed
        keys[j] = core.multiply(keys[j - 1], steps[j])
    return core.make_continuous(keys)


def peers(keys, kt, times):
    out = {}
    try:
        import quaternion
        Q = quaternion.as_quat_array(keys)
        edges = np.searchsorted(times, kt, side="left")
        edges[-1] = len(times)

        def nq_slerp():
            res = np.empty(len(times), dtype=np.quaternion)
            for i in range(len(kt) - 1):
                s0, s1 = edges[i], edges[i + 1]
                if s1 > s0:
                    tau = (times[s0:s1] - kt[i]) / (kt[i + 1] - kt[i])
                    res[s0:s1] = np.slerp_vectorized(Q[i], Q[i + 1], tau)
            return quaternion.as_float_array(res)

        out[("SLERP", "numpy-quaternion")] = nq_slerp
        out[("SQUAD", "numpy-quaternion")] = lambda: quaternion.as_float_array(
            quaternion.squad(Q, kt, times))
    except ImportError as exc:
        print(f"numpy-quaternion not available: {exc}")
    try:
        from scipy.spatial.transform import Rotation, Slerp
        sl = Slerp(kt, Rotation.from_quat(keys[:, [1, 2, 3, 0]]))
        out[("SLERP", "scipy")] = lambda: sl(times).as_quat()[:, [3, 0, 1, 2]]
    except ImportError as exc:
        print(f"scipy not available: {exc}")
    if len(times) <= 100_000:
        try:
            import bpy  # noqa: F401  (mathutils needs bpy imported first)
            from mathutils import Quaternion
            mq = [Quaternion(k) for k in keys]
            seg = np.clip(np.searchsorted(kt, times, side="right") - 1, 0, len(kt) - 2)
            u = (times - kt[seg]) / (kt[seg + 1] - kt[seg])
            pairs = list(zip(seg.tolist(), u.tolist()))

            def mu_loop():
                return np.array([tuple(mq[i].slerp(mq[i + 1], x)) for i, x in pairs])
            out[("SLERP", "mathutils loop")] = mu_loop
        except ImportError:
            print("mathutils not available (run through `make bench`)")
    return out


def reference_slerp(keys, kt, times):
    seg = np.clip(np.searchsorted(kt, times, side="right") - 1, 0, len(kt) - 2)
    u = (times - kt[seg]) / (kt[seg + 1] - kt[seg])
    return core.slerp(keys[seg], keys[seg + 1], u)


def same_rotation_err(a, b):
    return float(np.max(np.minimum(np.abs(a - b).max(-1), np.abs(a + b).max(-1))))


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeats", type=int, default=5)
    ap.add_argument("--sizes", default="100000,1000000")
    ap.add_argument("--keys", default="10,1000")
    args = ap.parse_args(argv)
    rng = np.random.default_rng(7)
    rows, misses = [], []
    for K in map(int, args.keys.split(",")):
        keys = flight(K, rng)
        kt = np.linspace(0.0, 10_000.0, K)          # uniform: numpy-quaternion's squad is Shoemake's there
        for n in map(int, args.sizes.split(",")):
            times = np.linspace(kt[0], kt[-1], n)
            ours = {m: (lambda m=m: core.sample(keys, kt, times, m)) for m in ("SLERP", "SQUAD")}
            ref = {"SLERP": reference_slerp(keys, kt, times)}
            t_ours = {m: median_time(f, args.repeats) for m, f in ours.items()}
            peer_fns = peers(keys, kt, times)
            for (method, peer), fn in peer_fns.items():
                res = fn()
                base = ref.get(method, ours[method]())
                err = same_rotation_err(res, base)
                if method == "SLERP":
                    err = max(err, same_rotation_err(ours[method](), base))
                t_peer = median_time(fn, args.repeats if n <= 100_000 or peer != "mathutils loop" else 1)
                ratio = t_peer / t_ours[method]
                target = TARGETS.get(method, {}).get(peer)
                ok = "" if target is None else ("ok" if ratio >= target else f"BELOW {target:g}x")
                if target is not None and ratio < target:
                    misses.append((method, peer, K, n, ratio, target))
                rows.append((method, K, n, t_ours[method] * 1e3, peer, t_peer * 1e3, ratio, err, ok))
    print(f"\n{'method':6s} {'K':>5s} {'n':>8s} {'ours ms':>9s}  {'peer':16s} {'peer ms':>10s} "
          f"{'ratio':>8s} {'max err':>9s}  target")
    for method, K, n, to, peer, tp, ratio, err, ok in rows:
        print(f"{method:6s} {K:5d} {n:8d} {to:9.2f}  {peer:16s} {tp:10.2f} {ratio:7.1f}x {err:9.1e}  {ok}")
    print(f"\nnumpy {np.__version__}; {os.cpu_count()} CPUs")
    if misses:
        print("targets missed:", misses)
    return 0


if __name__ == "__main__":
    sys.exit(main())

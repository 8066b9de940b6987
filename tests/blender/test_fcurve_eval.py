"""``addon.core.fcurve_eval`` against Blender's own ``fcurve.evaluate``, value for value.

Thousands of random F-curves are written to a scratch action (slotted on 4.4+) in bulk,
read back as Blender stores them (after ``fcurve.update()`` has recalculated the
handles, or exactly as written for the curves that skip it), and evaluated both ways
at keys, within and just beyond the 1e-4-frame key threshold, between keys and
outside the range. Every value must be the same float32, bit for bit, with the kernels numpy
dispatches to on this CPU and, in a subprocess, with its baseline kernels.
"""

import os

import bpy
import numpy as np
import pytest

from addon.core import fcurve_eval as fe
from tests import dispatch

_HANDLE = bpy.types.Keyframe.bl_rna.properties["handle_left_type"].enum_items
_IPO = bpy.types.Keyframe.bl_rna.properties["interpolation"].enum_items
HANDLE_TYPES = np.array([_HANDLE[h].value for h in ("FREE", "ALIGNED", "VECTOR", "AUTO", "AUTO_CLAMPED")],
                        dtype=np.int32)
FREE = _HANDLE["FREE"].value
CONSTANT, LINEAR, BEZIER = (_IPO[i].value for i in ("CONSTANT", "LINEAR", "BEZIER"))
F32 = np.float32


def scratch_curves(count):
    """``count`` empty F-curves of a scratch object's action (a slotted action on 4.4+)."""
    obj = bpy.data.objects.new("qflight eval", None)
    bpy.context.scene.collection.objects.link(obj)
    obj.rotation_mode = "QUATERNION"
    action = bpy.data.actions.new("qflight eval")
    obj.animation_data_create().action = action
    if hasattr(action, "fcurve_ensure_for_datablock"):
        return [action.fcurve_ensure_for_datablock(obj, "rotation_quaternion", index=i) for i in range(count)]
    return [action.fcurves.new("rotation_quaternion", index=i) for i in range(count)]


def _flat(a, b):
    out = np.empty(2 * len(a), dtype=np.float32)
    out[0::2], out[1::2] = a, b
    return out


def write(fc, x, y, lx, ly, rx, ry, ipo, types, extrapolation, update=True):
    """Replace ``fc``'s keys in bulk; ``types`` (2, n) handle types (left, right)."""
    fc.extrapolation = extrapolation          # first: its RNA update recalculates handles
    kp = fc.keyframe_points
    kp.clear()
    kp.add(len(x))
    kp.foreach_set("co", _flat(x, y))
    kp.foreach_set("handle_left_type", np.asarray(types[0], dtype=np.int32))
    kp.foreach_set("handle_right_type", np.asarray(types[1], dtype=np.int32))
    kp.foreach_set("handle_left", _flat(lx, ly))
    kp.foreach_set("handle_right", _flat(rx, ry))
    kp.foreach_set("interpolation", np.asarray(ipo, dtype=np.int32))
    if update:
        fc.update()


def read(fc):
    """The keys as Blender stores them now."""
    kp = fc.keyframe_points
    n = len(kp)
    bufs = [np.empty(2 * n, dtype=np.float32) for _ in range(3)]
    for name, buf in zip(("co", "handle_left", "handle_right"), bufs):
        kp.foreach_get(name, buf)
    ipo = np.empty(n, dtype=np.int32)
    kp.foreach_get("interpolation", ipo)
    return fe.CurveKeys.from_flat(*bufs, ipo, fc.extrapolation)


def blender(fc, times):
    return np.array([fc.evaluate(float(t)) for t in times], dtype=np.float32)


def assert_same(got, ref, what):
    """Bit-identical float32 (any NaN equals any NaN)."""
    got = np.asarray(got).astype(np.float32)
    same = (got.view(np.int32) == ref.view(np.int32)) | (np.isnan(got) & np.isnan(ref))
    if not same.all():
        i = np.flatnonzero(~same)[:4]
        pytest.fail(f"{what}: {int((~same).sum())} of {same.size} values differ; at "
                    f"{i.tolist()}: ours {got[i].tolist()}, Blender's {ref[i].tolist()}")


def probe_times(rng, keys):
    """At keys, around the 1e-4 threshold (float32 steps either side), near handles,
    between keys, outside the range, far outside and NaN."""
    x = keys.x.astype(np.float64)
    thr = np.float64(F32(1e-4))
    edge = np.concatenate([x + thr, x - thr]).astype(np.float32)
    steps = [np.nextafter(edge, np.float32(np.inf)), np.nextafter(edge, np.float32(-np.inf))]
    span = max(x[-1] - x[0], 1.0)
    return np.concatenate([
        x, np.nextafter(x.astype(np.float32), F32(np.inf)), edge, *steps,
        x + rng.uniform(-1.5e-4, 1.5e-4, len(x)), x + rng.uniform(-0.02, 0.02, len(x)),
        keys.lx, keys.rx, rng.uniform(x[0], x[-1], 40),
        rng.uniform(x[0] - span, x[0], 4), rng.uniform(x[-1], x[-1] + span, 4),
        [x[0] - 1e4, x[-1] + 1e5, -1e30, 1e30, np.inf, -np.inf, np.nan]])


def random_curve(rng, raw=False):
    """Keys, handles, handle types, interpolation and extrapolation of one random curve.

    ``raw`` curves are stored without ``update()``: keys closer than the threshold or
    on the same frame, handles on the wrong side of their key or beyond the neighbours.
    """
    n = int(rng.choice([1, 2, 3, 5, 8, 20]))
    if raw:
        gaps = rng.choice([0.0, 3e-5, 1e-4, 1.5e-4, 2e-4, 3e-4, 0.01, 0.4, 1.0, 3.0], size=n)
    else:
        gaps = rng.choice([0.011, 0.3, 1.0, 1.0, 7.0], size=n) * rng.uniform(1, 3, n)
    x = np.round(rng.uniform(-50, 50)) + np.cumsum(gaps) * rng.choice([1, 10])
    scale = rng.choice([0.0, 1e-7, 1.0, 1.0, 300.0], size=n)
    y = rng.normal(0, 1, n) * scale + rng.choice([0.0, 1.0])
    reach = np.mean(gaps) * rng.choice([0.3, 1.0, 3.0], size=(2, n))      # long handles overlap
    side = rng.choice([1.0, 1.0, -1.0], size=(2, n)) if raw else np.ones((2, n))
    lx, rx = x - side[0] * reach[0] * rng.random(n), x + side[1] * reach[1] * rng.random(n)
    slope = rng.normal(0, 2, (2, n)) * rng.choice([0.0, 1.0, 50.0], size=(2, n))
    ly, ry = y - slope[0] * (x - lx), y + slope[1] * (rx - x)
    types = rng.choice(HANDLE_TYPES, size=(2, n))
    ipo = rng.choice([CONSTANT, LINEAR, BEZIER, BEZIER, BEZIER], size=n)
    return x, y, lx, ly, rx, ry, ipo, types, str(rng.choice(["CONSTANT", "LINEAR"]))


def check_curves(count, seed, raw):
    rng = np.random.default_rng(seed)
    (fc,) = scratch_curves(1)
    for c in range(count):
        x, y, lx, ly, rx, ry, ipo, types, ext = random_curve(rng, raw)
        write(fc, x, y, lx, ly, rx, ry, ipo, types, ext, update=not raw)
        keys = read(fc)
        times = probe_times(rng, keys)
        assert_same(fe.evaluate(keys, times), blender(fc, times),
                    f"curve {c} (seed {seed}, {len(keys.x)} keys, {ext}, interpolation {keys.interpolation.tolist()})")


def test_enum_values_are_blenders():
    assert fe.INTERPOLATIONS == {"CONSTANT": CONSTANT, "LINEAR": LINEAR, "BEZIER": BEZIER}
    assert set(fe.EXTRAPOLATIONS) == set(bpy.types.FCurve.bl_rna.properties["extrapolation"].enum_items.keys())


@pytest.mark.parametrize("seed", [1, 2])
def test_random_updated_curves(seed):
    """Every handle type, as fcurve.update() recalculates them; mixed interpolation."""
    check_curves(700, seed, raw=False)


def test_raw_curves():
    """Stored as written: close and coincident keys, wrong-side and overlapping handles."""
    check_curves(500, 3, raw=True)


def test_each_solver_branch():
    """Curves that reach each branch of Blender's cubic solve and the special cases."""
    (fc,) = scratch_curves(1)
    free = np.full((2, 2), FREE)
    cases = {   # x, y, lx, ly, rx, ry of two keys; the segment uses rx[0] and lx[1]
        "thirds (linear in the parameter)": ([0, 3], [1, 4], [-1, 2], [0.5, 3], [1, 4], [2, 5]),
        "quadratic in the parameter": ([0, 3], [0, 2], [-1, 1.5], [0, 1], [0.5, 5], [1, 2]),
        "triple root (d = 0) at frame 1": ([0, 2], [0, 1], [-1, 0], [0, 2], [2, 3], [3, 1]),
        "flat within FLT_EPSILON": ([0, 2], [0, 1e-8], [-1, 2 - 1e-3], [0, 5e-8], [1, 3], [-3e-8, 0]),
        "handles longer than the segment": ([0, 1], [0, 1], [-1, -4], [0, 5], [6, 2], [-3, 1]),
    }
    rng = np.random.default_rng(4)
    for name, (x, y, lx, ly, rx, ry) in cases.items():
        for ext in fe.EXTRAPOLATIONS:
            write(fc, x, y, lx, ly, rx, ry, [BEZIER, BEZIER], free, ext)
            keys = read(fc)
            times = np.concatenate([probe_times(rng, keys), np.linspace(-1, 4, 81)])
            assert_same(fe.evaluate(keys, times), blender(fc, times), f"{name}, {ext}")


def bake_like_keys(frames, rng, first=1):
    """A smooth quaternion flight keyed at every frame from ``first``: Bezier keys with
    handles a third of the way along the slope (FREE), rounded to float32 as stored: the
    frame cubics are near-degenerate (c3 a rounding leftover, larger at later frames)."""
    x = np.arange(first, first + frames, dtype=np.float64)
    s = (x - first) / frames
    angle = 6.0 * s + 0.3 * np.sin(17 * s) + rng.normal(0, 1e-3, frames)
    axis = np.stack([np.cos(3 * s), np.sin(3 * s), 0.5 + 0.2 * np.sin(5 * s)], axis=1)
    axis /= np.linalg.norm(axis, axis=1, keepdims=True)
    q = np.concatenate([np.cos(angle / 2)[:, None], np.sin(angle / 2)[:, None] * axis], axis=1)
    slope = np.gradient(q, x, axis=0)
    return x, q, x - 1 / 3, q - slope / 3, x + 1 / 3, q + slope / 3


@pytest.mark.parametrize("first", [1, 9601])
def test_bake_like_shared_solve(first):
    """Four channels sharing key and handle frames, through evaluate_shared."""
    frames = 400
    x, q, lx, lq, rx, rq = bake_like_keys(frames, np.random.default_rng(5), first)
    curves = scratch_curves(4)
    for i, fc in enumerate(curves):
        write(fc, x, q[:, i], lx, lq[:, i], rx, rq[:, i], np.full(frames, BEZIER), np.full((2, frames), FREE),
              "CONSTANT")
    keys = [read(fc) for fc in curves]
    for k in keys[1:]:
        assert np.array_equal(k.x, keys[0].x) and np.array_equal(k.lx, keys[0].lx) and np.array_equal(k.rx, keys[0].rx)
    times = np.concatenate([np.arange(8 * first, 8 * (first + frames) - 7) / 8.0, x + 1e-4, x - 1.5e-4,
                            [first - 3.0, first + frames + 2.0]])
    inside = (times > x[0]) & (times < x[-1])
    k0 = keys[0]
    ys = [np.stack([getattr(k, a) for k in keys], axis=1) for a in ("y", "ly", "ry")]
    got = fe.evaluate_shared(k0.x, k0.lx, k0.rx, *ys, k0.interpolation, "CONSTANT", times)
    got_inside = fe.evaluate_shared(k0.x, k0.lx, k0.rx, *ys, k0.interpolation, "CONSTANT", times[inside])
    assert got.shape == (len(times), 4)
    for i, (fc, k) in enumerate(zip(curves, keys)):
        ref = blender(fc, times)
        assert_same(got[:, i], ref, f"shared solve, channel {i}")
        assert_same(got_inside[:, i], ref[inside], f"shared solve, times inside the keys only, channel {i}")
        assert_same(fe.evaluate(k, times), ref, f"single curve, channel {i}")


@pytest.mark.parametrize("first", [1, 9601])
def test_sorted_times_repeated_solves(first):
    """Sorted times, as a bake measures: every segment of one float32 binade has the same frame
    cubic and the checks sit at the same offsets in each, so the evaluator solves once per block
    of segments. Also near-key times, a flat channel, one long handle and two segments with times
    at offsets of their own, all sorted, against ``fcurve.evaluate``."""
    frames = 400
    x, q, lx, lq, rx, rq = bake_like_keys(frames, np.random.default_rng(6), first)
    q[:, 3] = lq[:, 3] = rq[:, 3] = 0.25                       # a flat channel
    rx[frames // 2] = x[frames // 2] + 1.7                     # a handle longer than its segment
    curves = scratch_curves(4)
    for i, fc in enumerate(curves):
        write(fc, x, q[:, i], lx, lq[:, i], rx, rq[:, i], np.full(frames, BEZIER), np.full((2, frames), FREE),
              "CONSTANT")
    keys = [read(fc) for fc in curves]
    k0 = keys[0]
    ys = [np.stack([getattr(k, a) for k in keys], axis=1) for a in ("y", "ly", "ry")]
    grid = np.arange(8 * first, 8 * (first + frames) - 7) / 8.0
    thr = np.float64(F32(1e-4))
    near = np.concatenate([x + thr, x - thr, np.nextafter((x + thr).astype(np.float32), F32(np.inf)),
                           x[:50] + 1.5e-4])
    odd = np.concatenate([x[100] + np.random.default_rng(7).uniform(0.01, 0.99, 5),    # two neighbours, each
                          x[101] + np.random.default_rng(8).uniform(0.01, 0.99, 5)])   # at offsets of its own
    for name, times in (("the check grid", grid), ("grid and near-key times", np.concatenate([grid, near, odd]))):
        times = np.sort(times)
        got = fe.evaluate_shared(k0.x, k0.lx, k0.rx, *ys, k0.interpolation, "CONSTANT", times)
        for i, fc in enumerate(curves):
            assert_same(got[:, i], blender(fc, times), f"{name}, channel {i}")


@pytest.mark.skipif(os.environ.get(dispatch.MARK) == "1", reason="already the baseline run")
def test_every_value_is_blenders_with_numpys_baseline_kernels(request):
    """This file's tests again in a subprocess with numpy's optional CPU features off: the values
    are Blender's whichever kernels numpy runs (on an AVX-512 CPU the run above used numpy's own
    AVX-512 exp, log, cos and acos; here every machine also checks the baseline)."""
    here = [item for item in request.session.items if item.path == request.path and item.name != request.node.name]
    run = dispatch.baseline_run(str(request.path), "-k", "not baseline_kernels", blender=bpy.app.binary_path or None)
    dispatch.assert_baseline_passes(run, len(here))

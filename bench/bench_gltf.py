"""glTF export of every sample flight: Blender's own exporter against Quaternion Flight's (issue 25).

Run with ``make bench`` (the bench venv), or any bpy Python: ``.venvs/bpy-5.0.1/bin/python
bench/bench_gltf.py``. Every sample the add-on ships (``addon/samples/flights.py`` ``SAMPLES``) is
built and baked with its defaults (as ``tests/blender/test_gltf_export.py`` bakes them: the sample's
flown object, a rig sample's bones), then the scene is exported four ways, all in this one process:

- **stock**: Blender's glTF exporter (io_scene_gltf2) with its defaults (Always Sample Animations on);
- **stock, Always Sample off**: the same exporter writing the Bezier keys as CUBICSPLINE;
- **ours**: Quaternion Flight's export (the exporter with the add-on's extension): CUBICSPLINE from
  the flight's own keys;
- **ours, Linear**: slerp samples within the bake's tolerance.

All four go through ``addon.blender.operations.gltf.op`` (``exact=False`` is the stock exporter with the
extension off). Each written file is then played by the add-on's own checker
(``addon.blender.gltf.checker``: the specification's STEP, slerped LINEAR, CUBICSPLINE Hermite then
normalized, at 10 samples a frame) against Blender's world rotation of the flight's node, and of the
objects a bone carries. Per flight and way:

- rotation keys of the flight's rotation sampler, and per second of animation (the keys over the
  flight's first to last key frame at the scene's frame rate);
- bytes of the animation accessors in the file (every sampler's input and output, all channels);
- the largest angle to Blender's playback and the pairs of neighbouring keys on opposite hemispheres;
- export time: the median of ``REPEATS`` exports, the four ways taken in turn each round (robust when
  other work shares the machine). Ours checks the file it wrote before it replaces the output; that
  check is timed apart (in brackets) and included in the figure.

Counts, bytes and angles do not move between runs; the times do (shared 2-core machines: ±20 %).
"""

import os
import statistics
import sys
import tempfile
import time

os.environ.setdefault("BLENDER_USER_RESOURCES", tempfile.mkdtemp(prefix="qflight_bench_user_"))

import bpy  # noqa: E402

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
import addon  # noqa: E402
from addon.blender.gltf import checker  # noqa: E402
from addon.blender.operations import bake as bake_op, gltf as gltf_op, targets as targets_lib  # noqa: E402
from addon.samples.flights import SAMPLES  # noqa: E402
from addon.samples.scenes import build_sample  # noqa: E402

REPEATS = 5
# (label, GltfOptions keywords)
WAYS = (("stock", dict(exact=False)),
        ("stock, Always Sample off", dict(exact=False, always_sample=False)),
        ("ours (CUBICSPLINE)", dict()),
        ("ours, Linear", dict(linear=True)))


def baked(name):
    """Sample ``name`` built into an empty file and baked with its defaults: the scene and the bake's result."""
    bpy.ops.wm.read_homefile(use_empty=True)
    flight = SAMPLES[name]()
    scene, obj = build_sample(name, bpy.context.scene)
    bpy.context.window.scene = scene
    if hasattr(flight, "bones"):                       # arm_wave: its two bones, baked in one step
        bones = list(flight.bones)
    elif obj.type == "ARMATURE":                       # shoulder_swing: the keyed bone
        bones = [flight.bone]
    else:                                              # a camera (camera_crane's: the bone that carries it)
        bones = []
    targets = targets_lib.resolve(obj, bones)
    result = bake_op.op(targets, None)
    if result.refused:
        raise SystemExit(f"{name}: the bake was refused: {result.refusal.sentence}")
    return scene


class _CheckClock:
    """Times ``checker.check`` while it is installed: the part of our export that checks the file."""

    def __init__(self):
        self.seconds = 0.0
        self._check = checker.check

    def __enter__(self):
        def timed(*args, **kw):
            t0 = time.perf_counter()
            try:
                return self._check(*args, **kw)
            finally:
                self.seconds += time.perf_counter() - t0
        checker.check = timed
        return self

    def __exit__(self, *exc):
        checker.check = self._check


def export_all(folder, name):
    """Each way's file path, its export result, and its median times (whole export, of which the check)."""
    paths = {label: os.path.join(folder, f"{name}_{i}.glb") for i, (label, _) in enumerate(WAYS)}
    times = {label: ([], []) for label, _ in WAYS}
    results = {}
    for _ in range(REPEATS):
        for label, kw in WAYS:
            with _CheckClock() as clock:
                t0 = time.perf_counter()
                result = gltf_op.op([], gltf_op.GltfOptions(paths[label], **kw))
                whole = time.perf_counter() - t0
            if result.refused:
                raise SystemExit(f"{name}, {label}: the export was refused: {result.refusal.sentence}")
            times[label][0].append(whole)
            times[label][1].append(clock.seconds)
            results[label] = result
    medians = {label: (statistics.median(w), statistics.median(c)) for label, (w, c) in times.items()}
    return paths, results, medians


def _deg(v):
    return "–" if v is None else f"{v:.4g}°"


def _ms(whole, check):
    return f"{whole * 1e3:.0f} ms" + (f" ({check * 1e3:.0f})" if check > 0 else "")


def _cpu():
    try:
        with open("/proc/cpuinfo", encoding="utf-8") as f:
            return next((line.split(":", 1)[1].strip() for line in f if line.startswith("model name")), "?")
    except OSError:
        return "?"


def main():
    import io_scene_gltf2
    exporter = ".".join(map(str, io_scene_gltf2.bl_info["version"]))
    addon.register()
    rows, totals = [], {label: [0, 0, 0.0] for label, _ in WAYS}     # bytes, rotation keys, worst angle
    try:
        with tempfile.TemporaryDirectory(prefix="qflight_bench_gltf_") as folder:
            for name in SAMPLES:
                scene = baked(name)
                fps = scene.render.fps / scene.render.fps_base
                paths, results, medians = export_all(folder, name)
                for label, _ in WAYS:
                    checked = gltf_op.check_op([], gltf_op.CheckOptions(paths[label]))
                    if checked.refused:
                        raise SystemExit(f"{name}, {label}: the check was refused: {checked.refusal.sentence}")
                    written = {w["name"]: w for w in results[label].written}
                    totals[label][0] += checked.animation_bytes
                    for c in checked.checks:
                        seconds = (c.samples - 1) / checker.PER_FRAME / fps if c.samples else 0.0
                        w = written.get(c.name, {}) if label.startswith("ours") else {}
                        # ours says where it could not write a flight exactly, or refitted its keys
                        note = w.get("note", "") if w and (not w["written"] or w["note"].startswith("refitted")) else ""
                        if c.largest_deg is None:
                            note = c.note
                        else:
                            totals[label][1] += c.keys
                            totals[label][2] = max(totals[label][2], c.largest_deg)
                        rows.append((name, c.name, label, c.keys, c.interpolation,
                                     c.keys / seconds if seconds else 0.0, checked.animation_bytes,
                                     c.largest_deg, c.opposite, medians[label], note))
    finally:
        addon.unregister()
    print(f"\nBlender {bpy.app.version_string}, its glTF exporter {exporter}; {_cpu()}, {os.cpu_count()} cores; "
          f"every sample baked with its defaults; angles by the add-on's checker at {checker.PER_FRAME} samples "
          f"a frame; export times: median of {REPEATS} (ours: the check of the written file in brackets, "
          "included)\n")
    print("| sample | flight | export | rotation keys | keys/s | animation bytes | largest angle to Blender "
          "| opposite pairs | export time |")
    print("|---|---|---|---|---|---|---|---|---|")
    for name, flight, label, keys, ipo, per_s, size, deg, opposite, (whole, check), note in rows:
        extra = f" ({note})" if note else ""
        print(f"| `{name}` | {flight} | {label} | {keys} {ipo}{extra} | {per_s:.1f} | {size:,} | {_deg(deg)} "
              f"| {opposite} | {_ms(whole, check)} |")
    print("\nAll samples together: " + "; ".join(
        f"{label} {b:,} bytes, {k:,} rotation keys, at most {_deg(w)}" for label, (b, k, w) in totals.items()))
    return 0


if __name__ == "__main__":
    code = main()
    sys.stdout.flush()
    os._exit(code)

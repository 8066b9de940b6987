"""Sample scenes, built by code: an environment that makes rotation visible, and a
camera keyed at a sample flight's poses the way an animator keys them (Euler XYZ,
Blender's keying) with its key poses captured."""

import math

import bpy
import numpy as np

from ..blender.animation.keyframes import key_property
from ..blender.animation.target import Target
from ..blender.compare.native import euler_keys
from ..blender.poses.capture import capture
from .flights import RIGS, SAMPLES
from .rigs import build_rig

__all__ = ["build_sample", "build_environment"]

_LANDMARK_COLORS = ((0.85, 0.2, 0.15), (0.95, 0.6, 0.05), (0.2, 0.45, 0.85), (0.15, 0.65, 0.3),
                    (0.6, 0.25, 0.7), (0.9, 0.85, 0.2), (0.1, 0.7, 0.75), (0.95, 0.45, 0.6))


def _box(name, center, size, color, coll):
    sx, sy, sz = (s / 2 for s in size)
    verts = [(x, y, z) for x in (-sx, sx) for y in (-sy, sy) for z in (-sz, sz)]
    faces = [(0, 1, 3, 2), (4, 6, 7, 5), (0, 4, 5, 1), (2, 3, 7, 6), (0, 2, 6, 4), (1, 5, 7, 3)]
    me = bpy.data.meshes.new(name)
    me.from_pydata(verts, [], faces)
    ob = bpy.data.objects.new(name, me)
    ob.location = center
    ob.color = tuple(color) + (1.0,)
    coll.objects.link(ob)
    return ob


def _grid(name, half, step, width, color, coll):
    """Ground grid lines as thin quads, one mesh (built with numpy, no per-line objects)."""
    ticks = np.arange(-half, half + step / 2, step)
    quads = []
    for t in ticks:
        quads.append([(t - width, -half, 0.01), (t + width, -half, 0.01), (t + width, half, 0.01), (t - width, half, 0.01)])
        quads.append([(-half, t - width, 0.01), (half, t - width, 0.01), (half, t + width, 0.01), (-half, t + width, 0.01)])
    verts = np.array(quads).reshape(-1, 3)
    faces = np.arange(len(verts)).reshape(-1, 4)
    me = bpy.data.meshes.new(name)
    me.from_pydata(verts.tolist(), [], faces.tolist())
    ob = bpy.data.objects.new(name, me)
    ob.color = tuple(color) + (1.0,)
    coll.objects.link(ob)
    return ob


def build_environment(scene, subject=False):
    """Ground, grid, horizon-reaching floor, coloured landmarks; Workbench set to show them."""
    coll = bpy.data.collections.new("Environment")
    scene.collection.children.link(coll)
    ground = _box("Ground", (0, 0, -0.5), (2000, 2000, 1), (0.45, 0.47, 0.45), coll)
    ground.color = (0.45, 0.47, 0.45, 1.0)
    _grid("Grid", 100, 5, 0.08, (0.2, 0.22, 0.2), coll)
    for i in range(16):
        a = 2 * math.pi * i / 16
        r = 32 if i % 2 else 48
        h = 4 + 6 * (i % 3)
        _box(f"Landmark {i + 1}", (r * math.cos(a), r * math.sin(a), h / 2), (3, 3, h),
             _LANDMARK_COLORS[i % len(_LANDMARK_COLORS)], coll)
    for i, (x, y) in enumerate([(10, 6), (-12, -8), (6, -16), (-6, 14), (18, -4), (-20, 2)]):
        _box(f"Post {i + 1}", (x, y, 1.5), (1, 1, 3), _LANDMARK_COLORS[(i + 3) % 8], coll)
    if subject:
        _box("Subject", (0, 0, 3), (4, 4, 6), (0.85, 0.2, 0.15), coll)
        _box("Subject Top", (0, 0, 6.5), (2, 2, 1), (0.95, 0.85, 0.2), coll)
        _box("Subject Arrow", (0, 3, 3), (1, 2, 1), (0.2, 0.45, 0.85), coll)
    world = bpy.data.worlds.new("Sky")
    world.color = (0.55, 0.68, 0.85)
    scene.world = world
    sh = scene.display.shading
    sh.light, sh.color_type = "STUDIO", "OBJECT"
    scene.render.engine = "BLENDER_WORKBENCH"
    scene.view_settings.view_transform = "Standard"
    return coll


def build_sample(name, scene=None):
    """Build sample ``name`` into ``scene`` (a new scene named after it by default).

    Returns ``(scene, camera)`` (a rig sample: the object it flies, see :func:`.rigs.build_rig`); the camera is keyed at the flight's key poses in its
    key mode (Euler XYZ for most) with Blender's own keying, and its key poses captured.
    """
    if name not in SAMPLES:
        raise ValueError(f"unknown sample {name!r}: use one of {', '.join(SAMPLES)}")
    flight = SAMPLES[name]()
    if scene is None:
        scene = bpy.data.scenes.new(name)
    if name in RIGS:
        return scene, _build_rig_sample(name, flight, scene)
    build_environment(scene, subject=(name == "orbit"))
    cam = bpy.data.objects.new("Camera", bpy.data.cameras.new("Camera"))
    cam.data.lens = 28
    cam.data.clip_end = 3000
    scene.collection.objects.link(cam)
    scene.camera = cam
    cam.rotation_mode = flight.key_mode
    if flight.key_mode == "QUATERNION":
        key_property(cam, "rotation_quaternion", flight.frames, flight.raw_quaternions)
    else:
        key_property(cam, "rotation_euler", flight.frames,
                             euler_keys(flight.quaternions, flight.key_mode))
    key_property(cam, "location", flight.frames, flight.locations)
    # Capture reads what the depsgraph evaluates, which is the window's scene's: show the
    # sample's scene for the call (a new scene is in no depsgraph until it is shown).
    window = bpy.context.window
    shown = window.scene if window is not None else None
    if window is not None and shown != scene:
        window.scene = scene
    try:
        capture(Target(cam))
    finally:
        if window is not None and shown != scene:
            window.scene = shown
    if getattr(flight, "smooth_deg", 0):     # a recorded camera: its bake smooths the recording
        cam.qflight.smooth_deg, cam.qflight.location_tolerance = flight.smooth_deg, flight.location_tolerance
    scene.frame_start, scene.frame_end = int(flight.frames[0]), int(flight.frames[-1])
    scene.render.fps = 24
    scene["qflight_sample"] = name
    return scene, cam


def _build_rig_sample(name, flight, scene):
    """A rig sample (:data:`.flights.RIGS`) with the environment, built in its scene shown in the window."""
    build_environment(scene)
    window = bpy.context.window
    shown = window.scene if window is not None else None
    if window is not None and shown != scene:
        window.scene = scene
    try:
        flown = build_rig(flight, scene, _box)
    finally:
        if window is not None and shown != scene:
            window.scene = shown
    scene.frame_start, scene.frame_end = int(flight.frames[0]), int(flight.frames[-1])
    scene.render.fps = 24
    scene["qflight_sample"] = name
    return flown

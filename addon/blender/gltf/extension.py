"""The glTF-Blender-IO user extension: each baked flight's rotation sampler from the flight's own keys.

The exporter instantiates :class:`glTF2ExportUserExtension` per export (it finds the class on the
add-on's top-level module, :mod:`addon`) and calls ``gather_animation_channel_hook`` for every
sampled channel ("Always Sample Animations", the default). For a flight's ``rotation_quaternion``
channel of its flight action, the exporter's own samples ``r(f)`` at its frames say how it maps
Blender's rotation ``q(f)`` (the four curves, normalized) to the glTF node's: ``r = A · q · B``, ``B`` the
exporter's fixed right factor (+Y up: the conversion's inverse, times the camera/light correction
for those), ``A`` the fixed left one, read off the samples and checked constant. The map is
orthogonal on R⁴, so the flight's Bezier keys with handles at thirds, mapped key by key and tangent
by tangent, are the exported curve as a CUBICSPLINE (glTF's Hermite, normalized): what Blender plays.
Keys whose handles are not at thirds are refitted within the bake's tolerance; LINEAR writes slerp
samples within it. Every other channel stays as the exporter wrote it. What was done per flight is
in :data:`REPORT` (the export operation reads it)."""

import math

import bpy
import numpy as np

from ... import core
from ...core import gltf_curves as gc
from . import flights as flight_lib

__all__ = ["glTF2ExportUserExtension", "Request", "REPORT", "requested", "draw_panel"]

_H = math.sqrt(0.5)
YUP = np.array([_H, -_H, 0.0, 0.0])        # the +Y up conversion: −90° about X (on the left, its inverse on the right)
CAMERA = np.array([_H, -_H, 0.0, 0.0])     # the exporter's camera and light correction (on the right)
_RIGHT = {"identity": np.array([1.0, 0, 0, 0]), "yup": core.conjugate(YUP),
          "yup camera": core.multiply(core.conjugate(YUP), CAMERA), "camera": CAMERA}
# The exporter's samples are float32: a fixed A is constant within this (degrees).
SPREAD_DEG = 1e-3
REFIT_SHARE = 0.8                           # a refit keeps within this share of the tolerance on its own grid
LINEAR_PER_FRAME = 20                       # the grid a LINEAR export's samples are chosen on


class Request:
    """What the export is asked: ``enabled`` (write the flights exactly), ``linear`` (slerp samples
    instead of CUBICSPLINE)."""

    def __init__(self, enabled=True, linear=False):
        self.enabled, self.linear = enabled, linear


_REQUEST = []
REPORT = {"flights": [], "done": False}


class requested:
    """``with requested(Request(...)):`` the exports inside use it (else the scene's panel settings)."""

    def __init__(self, request):
        self.request = request

    def __enter__(self):
        _REQUEST.append(self.request)
        return self.request

    def __exit__(self, *exc):
        _REQUEST.remove(self.request)


def _current_request():
    if _REQUEST:
        return _REQUEST[-1]
    props = getattr(bpy.context.scene, "qflight_gltf", None)
    return Request(props.enabled, props.linear) if props is not None else Request()


def _floats(accessor):
    return np.frombuffer(accessor.buffer_view.data, dtype="<f4").astype(np.float64)


def _accessor(like, array, with_bounds=False):
    """A new accessor of ``like``'s kind (the exporter's own classes) holding ``array`` as float32."""
    data = np.ascontiguousarray(array, dtype="<f4")
    rows = data.reshape(len(data), -1)
    view = type(like.buffer_view)(data.tobytes(), getattr(like.buffer_view, "bufferViewTarget", None))
    return type(like)(buffer_view=view, byte_offset=None, component_type=like.component_type, count=len(rows),
                      extensions=None, extras=None, max=rows.max(0).tolist() if with_bounds else None,
                      min=rows.min(0).tolist() if with_bounds else None, name=None, normalized=None, sparse=None,
                      type=like.type)


class glTF2ExportUserExtension:
    """Quaternion Flight's glTF export hooks (see the module docstring)."""

    def __init__(self):
        self.request = _current_request()
        self.flights = None
        REPORT["flights"], REPORT["done"] = [], False

    def _flights(self):
        if self.flights is None:
            self.flights = flight_lib.scene_flights() if self.request.enabled else []
            REPORT["flights"] = [{"name": f.name, "written": None, "mode": None, "keys": 0, "added": 0,
                                  "stock_samples": 0, "note": ""} for f in self.flights]
        return self.flights

    def gather_animation_channel_hook(self, animation_channel, channel, blender_object, bone, action_name,
                                      node_channel_is_animated, export_settings):
        if channel != "rotation_quaternion" or blender_object is None:
            return
        flights = self._flights()
        flight = flight_lib.find(flights, blender_object.name, bone)
        if flight is None or action_name != flight.action_name:
            return
        entry = REPORT["flights"][flights.index(flight)]
        try:
            self._rewrite(flight, animation_channel.sampler, entry, export_settings)
        except Exception as exc:              # the exporter would log and go on: say it in the report too
            entry.update(written=False, note=f"left as the exporter wrote it: {exc}")
            raise

    def gather_gltf_hook(self, active_scene_idx, scenes, animations, export_settings):
        for entry in REPORT["flights"]:
            if entry["written"] is None:
                entry.update(written=False, note="not exported as a sampled rotation channel (Always Sample "
                                                 "Animations off, or the node or its action not exported)")
        REPORT["done"] = True

    # the rewrite -------------------------------------------------------------------------------
    def _rewrite(self, flight, sampler, entry, export_settings):
        if not flight.plain():
            entry.update(written=False, note="its rotation is not four plain Bezier quaternion curves")
            return
        scene = bpy.context.scene
        fps = scene.render.fps / scene.render.fps_base
        times = _floats(sampler.input)
        out = _floats(sampler.output).reshape(-1, 4)
        if sampler.interpolation == "CUBICSPLINE":
            out = out.reshape(-1, 3, 4)[:, 1]
        entry["stock_samples"] = len(times)
        frames = times * fps
        q = core.normalize(flight.played(frames))
        r = core.normalize(gc.from_gltf_order(out))
        best = None
        for name, right in _RIGHT.items():
            a = core.multiply(core.multiply(r, core.conjugate(right)), core.conjugate(q))
            spread = float(gc.angle_deg(a, a[:1]).max())
            if best is None or spread < best[0]:
                best = (spread, name, core.make_continuous(a)[0], right)
        spread, name, left, right = best
        if spread > SPREAD_DEG:
            entry.update(written=False, note=f"left as the exporter wrote it: its rotation is no fixed turn of "
                                             f"the flight's keys ({spread:.3g}° apart)")
            return
        turn = lambda v: core.multiply(core.multiply(np.broadcast_to(left, v.shape), v), np.broadcast_to(right, v.shape))
        if self.request.linear:
            self._linear(flight, sampler, entry, turn, fps)
        else:
            self._cubic(flight, sampler, entry, turn, fps)

    def _cubic(self, flight, sampler, entry, turn, fps):
        x, y, lx, ly, rx, ry, bez = flight.stacked()
        added = 0
        if gc.handles_at_thirds(x, lx, rx, bez):
            t, v, a, b = gc.bezier_to_cubicspline(x, y, lx, ly, rx, ry, fps, bez)
        elif bez.all():
            tol = flight.tolerance_deg if flight.tolerance_deg > 0 else 0.001
            kf, v, a, b, worst = gc.refit_at_thirds(x, y, lx.mean(1), ly, rx.mean(1), ry, REFIT_SHARE * tol)
            t, a, b, added = kf / fps, a * fps, b * fps, len(kf) - len(x)
            entry["note"] = f"refitted with handles at thirds within {tol:g}° ({worst:.4f}°): {added} keys more"
        else:
            return self._linear(flight, sampler, entry, turn, fps, "its keys mix Bezier and other handles: ")
        v, a, b = gc.make_continuous_keys(turn(v), turn(a), turn(b))
        data = np.stack([gc.to_gltf_order(a), gc.to_gltf_order(v), gc.to_gltf_order(b)], axis=1)
        self._replace(sampler, t, data, "CUBICSPLINE")
        entry.update(written=True, mode="CUBICSPLINE", keys=len(t), added=added)

    def _linear(self, flight, sampler, entry, turn, fps, why=""):
        x = flight.stacked()[0]
        tol = flight.tolerance_deg if flight.tolerance_deg > 0 else 0.001
        frames = np.union1d(np.linspace(x[0], x[-1], int(round((x[-1] - x[0]) * LINEAR_PER_FRAME)) + 1), x)
        values = core.normalize(flight.played(frames))
        # a bone's world rotation carries its parent flights' sample errors too: each keeps its share
        keep = gc.linear_samples(frames, values, 0.9 * tol / _chain(flight, self._flights()),
                                 np.searchsorted(frames, x))
        v, _, _ = gc.make_continuous_keys(turn(values[keep]))
        self._replace(sampler, frames[keep] / fps, gc.to_gltf_order(v), "LINEAR")
        entry.update(written=True, mode="LINEAR", keys=len(keep),
                     note=why + f"slerp samples within {tol:g}° of Blender's curve")

    @staticmethod
    def _replace(sampler, times, data, interpolation):
        sampler.input = _accessor(sampler.input, np.asarray(times).reshape(-1, 1), with_bounds=True)
        sampler.output = _accessor(sampler.output, np.asarray(data).reshape(-1, 4))
        sampler.interpolation = interpolation


def _chain(flight, flights):
    """How many of ``flights`` turn ``flight``'s world rotation: itself and those of its parent bones."""
    t = flight.target
    if t.kind != "BONE":
        return 1
    nodes = {f.node for f in flights}
    return 1 + sum((t.id.name, p.name) in nodes for p in t.id.pose.bones[t.bone_name].parent_recursive)


def draw_panel(context, layout):
    """The "Quaternion Flight" section of the exporter's sidebar."""
    props = getattr(context.scene, "qflight_gltf", None)
    if props is None:
        return
    box = layout.box()
    box.label(text="Quaternion Flight")
    count = len(flight_lib.scene_flights(context.scene))
    row = box.row()
    row.prop(props, "enabled", text=f"Exact Flights ({count})" if count else "Exact Flights (none baked)")
    row = box.row()
    row.enabled = props.enabled and count > 0
    row.prop(props, "linear")

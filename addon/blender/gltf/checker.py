"""Check a written .gltf/.glb against Blender: each flight's node (and the objects a bone flight
carries) played by the specification (:mod:`.gltf_file`, time = frame / fps as the exporter maps it)
at :data:`PER_FRAME` samples a frame, held against the depsgraph's world rotation converted to the
exporter's axes (+Y up: −90° about X; cameras and lights turned by the exporter's correction)."""

from dataclasses import dataclass

import bpy
import numpy as np

from ... import core
from ...core import gltf_curves as gc
from ..animation.depsgraph import evaluated_many
from ..animation.target import Target
from . import gltf_file
from .extension import CAMERA, YUP
from .flights import scene_flights

__all__ = ["FlightCheck", "check", "to_gltf_world", "PER_FRAME"]

PER_FRAME = 10


@dataclass
class FlightCheck:
    """One flight in the file: ``largest_deg`` off Blender's playback (None: not in the file),
    ``keys`` and ``interpolation`` of its rotation sampler, ``opposite`` neighbouring keys on
    opposite hemispheres, the ``animation`` played, ``samples`` compared, ``note``."""

    name: str
    largest_deg: float = None
    keys: int = 0
    interpolation: str = ""
    opposite: int = 0
    animation: str = ""
    samples: int = 0
    worst_frame: float = None
    note: str = ""

    def line(self):
        if self.largest_deg is None:
            return f"{self.name}: {self.note}"
        return (f"{self.name}: {self.keys} {self.interpolation} rotation keys, largest angle to Blender "
                f"{self.largest_deg:.5f}° (frame {self.worst_frame:g}), {self.opposite} opposite-hemisphere "
                f"neighbours")


def to_gltf_world(matrices, corrected=False, yup=True):
    """Blender world rotations (m, 4, 4) as the exporter's glTF world rotations: quaternions (m, 4)."""
    q = core.from_matrix(np.asarray(matrices)[:, :3, :3])
    if yup:
        q = core.multiply(core.multiply(np.broadcast_to(YUP, q.shape), q), np.broadcast_to(core.conjugate(YUP), q.shape))
    if corrected:
        q = core.multiply(q, np.broadcast_to(CAMERA, q.shape))
    return q


def _frames(flight, scene):
    if flight.keys is not None:
        x = flight.keys[0].x
        lo, hi = float(x[0]), float(x[-1])
    else:
        lo, hi = float(scene.frame_start), float(scene.frame_end)
    return np.linspace(lo, hi, int(round((hi - lo) * PER_FRAME)) + 1)


def _nodes(g, flight):
    """``[(node index, Target)]``: the flight's own node, then the objects it carries."""
    obj = flight.target.id
    if flight.target.kind == "BONE":
        top = g.find_node(obj.name)
        own = g.find_node(flight.target.bone_name, under=top) if top is not None else g.find_node(flight.target.bone_name)
    else:
        own = g.find_node(obj.name)
    out = [(own, flight.target)]
    out += [(g.find_node(o.name), Target(o)) for o in flight.carried]
    return out


def check(path, flights=None, scene=None):
    """Each flight of ``scene`` (or ``flights``) in the file ``path``: a list of :class:`FlightCheck`.
    Raises ``ValueError`` (one line) where the file is no glTF."""
    scene = scene or bpy.context.scene
    g = gltf_file.read(path)
    fps = scene.render.fps / scene.render.fps_base
    out = []
    for flight in (scene_flights(scene) if flights is None else flights):
        row = FlightCheck(flight.name)
        out.append(row)
        nodes = _nodes(g, flight)
        if nodes[0][0] is None:
            row.note = "not in the file (its object or bone was not exported)"
            continue
        anim = g.animation_of(nodes[0][0], flight.action_name)
        if anim is None:
            row.note = "its node is in the file but no animation turns it"
            continue
        nodes = [(i, t) for i, t in nodes if i is not None]
        frames = _frames(flight, scene)
        blender = evaluated_many([t for _, t in nodes], frames, "matrix_world", (4, 4))
        worst, at = 0.0, frames[0]
        for (i, t), m in zip(nodes, blender):
            # the exporter turns cameras, lights and bones by the same fixed correction on the right
            corrected = t.kind == "BONE" or t.id.type in ("CAMERA", "LIGHT")
            ours = core.from_matrix(g.world_matrices(i, anim, frames / fps)[:, :3, :3])
            err = gc.angle_deg(ours, to_gltf_world(m, corrected))
            if err.max() > worst:
                worst, at = float(err.max()), float(frames[int(np.argmax(err))])
        times, values, ipo = g.channel(anim, nodes[0][0])
        keys = values.reshape(len(times), 3, 4)[:, 1] if ipo == "CUBICSPLINE" else values
        row.largest_deg, row.worst_frame, row.keys, row.interpolation = worst, at, len(times), ipo
        row.opposite = len(gc.opposite_neighbours(keys))
        row.animation, row.samples = g.animations[anim].get("name", str(anim)), len(frames)
    return out

"""Export glTF with the flights exact, and check a written .gltf/.glb against Blender (issue 25).

:func:`op` exports the scene with Blender's glTF exporter (``bpy.ops.export_scene.gltf``) and the
user extension active (:mod:`addon.blender.gltf.extension`), then checks the written file
(:mod:`addon.blender.gltf.checker`) before it replaces ``filepath`` (written atomically: the old file,
or the whole new one). :func:`check_op` checks a file already written."""

import contextlib
import logging
import os
import sys
from dataclasses import dataclass, field

import bpy

from ... import files
from ...problems import Refused, refusal, warning
from ..gltf import checker, extension, gltf_file
from ..gltf.flights import scene_flights
from .result import REFUSED, Result, refused

__all__ = ["GltfOptions", "GltfResult", "CheckOptions", "op", "check_op"]

SUFFIXES = (".glb", ".gltf")


@dataclass(frozen=True)
class GltfOptions:
    """``filepath``: the .glb or .gltf (one file, buffers embedded) to write; ``linear``: slerp samples
    within each bake's tolerance instead of the flight's own keys; ``exact``: the extension on (off:
    the stock exporter); ``always_sample``: the exporter's "Always Sample Animations"; ``option``
    names the path in a refusal."""

    filepath: str
    linear: bool = False
    exact: bool = True
    always_sample: bool = True
    option: str = "File Path"


@dataclass
class GltfResult(Result):
    """``path`` written, ``checks`` (one :class:`~addon.blender.gltf.checker.FlightCheck` per flight),
    ``written`` (the extension's report per flight), ``animation_bytes`` of the file."""

    path: str = None
    checks: list = field(default_factory=list)
    written: list = field(default_factory=list)
    animation_bytes: int = 0


@dataclass(frozen=True)
class CheckOptions:
    filepath: str
    option: str = "File"


def _chosen(targets):
    """The scene's flights, those of ``targets`` where given; a target without a bake is refused."""
    flights = scene_flights()
    if not targets:
        return flights
    picked = [f for f in flights if f.target in targets]
    missing = [t for t in targets if t not in [f.target for f in picked]]
    if missing:
        raise Refused([refusal(f"'{missing[0].name}' has no baked flight to export: bake it first", missing[0].name)])
    return picked


def _quiet(record):
    return record.levelno >= logging.WARNING


@contextlib.contextmanager
def _exporter_quiet():
    """The exporter's INFO lines (one per mesh) held back: its warnings and errors still show."""
    logger = logging.getLogger("glTFImporter")
    logger.addFilter(_quiet)
    try:
        yield
    finally:
        logger.removeFilter(_quiet)


@contextlib.contextmanager
def _extension_found():
    """The exporter finds ``glTF2ExportUserExtension`` on enabled add-ons' modules only; where this
    package is loaded without being enabled (the CLI, tests), enable its name for the export."""
    prefs = bpy.context.preferences.addons
    ours = extension.glTF2ExportUserExtension
    if any(getattr(sys.modules.get(n), "glTF2ExportUserExtension", None) is ours for n in prefs.keys()):
        yield
        return
    package = __name__.rsplit(".blender.", 1)[0]
    entry = prefs.new()
    entry.module = package
    try:
        yield
    finally:
        prefs.remove(entry)


def op(targets, options):
    """Export the scene to ``options.filepath`` with ``targets``' flights (all the scene's where
    empty) written exactly, and check the file."""
    try:
        path = files.blend_relative(options.filepath, bpy.data.filepath, options.option)
        path = files.check_output(path, options.option, SUFFIXES)
        flights = _chosen(targets) if options.exact else []
    except REFUSED as exc:
        return refused(GltfResult, exc)
    problems = []
    if options.exact and not flights:
        problems.append(warning("the scene has no baked flights: exported as the stock glTF exporter would"))
    names = [f.name for f in flights]
    try:
        with files.atomic_path(path) as tmp, _extension_found(), _exporter_quiet(), \
                extension.requested(extension.Request(bool(flights), options.linear)):
            glb = tmp if tmp.lower().endswith(".glb") else tmp + ".glb"
            try:
                bpy.ops.export_scene.gltf(filepath=glb, export_format="GLB", export_cameras=True,
                                          export_force_sampling=options.always_sample)
                if glb != tmp:                  # one .gltf, its buffer embedded (5.0 offers no embedded format)
                    gltf_file.glb_to_embedded_gltf(glb, tmp)
            finally:
                if glb != tmp and os.path.exists(glb):
                    os.remove(glb)
            written = [dict(e) for e in extension.REPORT["flights"] if e["name"] in names]
            checks = checker.check(tmp, flights) if flights else []
            size = gltf_file.read(tmp).animation_bytes()
    except REFUSED + (RuntimeError, TypeError) as exc:
        return refused(GltfResult, exc)
    for entry in written:
        if not entry["written"] or entry["note"].startswith("refitted"):
            problems.append(warning(f"'{entry['name']}': {entry['note']}"))
    problems += _off(flights, written, checks)
    return GltfResult(problems=problems, path=path, checks=checks, written=written, animation_bytes=size)


# CUBICSPLINE from the flight's own keys plays Blender's curve to float32 rounding: above this, say so.
EXACT_DEG = 0.001


def _off(flights, written, checks):
    """A warning for each flight the written file plays farther from Blender than promised: Linear
    above the bake's tolerance, CUBICSPLINE above :data:`EXACT_DEG` (never a silent difference)."""
    tolerance = {f.name: (f.tolerance_deg if f.tolerance_deg > 0 else EXACT_DEG) for f in flights}
    # Linear samples and refitted keys keep within the bake's tolerance; the flight's own keys are exact
    within = {e["name"]: tolerance[e["name"]] if e.get("mode") == "LINEAR" or e["note"].startswith("refitted")
              else EXACT_DEG for e in written if e["written"]}
    out = []
    for c in checks:
        if c.largest_deg is None or c.name not in within:
            continue
        bound = within[c.name]
        if c.largest_deg > bound:
            out.append(warning(f"'{c.name}': the file plays up to {c.largest_deg:.4f}° off Blender at frame "
                               f"{c.worst_frame:g}, above {bound:g}°", c.name, f"frame {c.worst_frame:g}"))
    return out


def check_op(targets, options):
    """Play ``options.filepath`` against Blender for ``targets``' flights (the scene's where empty)."""
    try:
        path = files.check_input(files.blend_relative(options.filepath, bpy.data.filepath, options.option),
                                 options.option)
        flights = _chosen(targets)
        if not flights:
            return refused(GltfResult, refusal("the scene has no baked flights to check the file against"))
        checks = checker.check(path, flights)
        size = gltf_file.read(path).animation_bytes()
    except REFUSED as exc:
        return refused(GltfResult, exc)
    except (KeyError, IndexError, TypeError) as exc:
        return refused(GltfResult, refusal(f"{options.option} {path}: is no readable glTF ({type(exc).__name__})"))
    return GltfResult(path=path, checks=checks, animation_bytes=size)

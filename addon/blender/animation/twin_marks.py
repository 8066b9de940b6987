"""The comparison twin marker: one home for how a twin is marked, recognized and removed.

A twin is a copy of the user's object made by Compare (:mod:`..compare.twins`); it
carries the ID properties ``qflight_twin`` (its kind) and ``qflight_twin_of`` (its
source's name), and the actions made for it carry ``qflight_twin_action``. Every layer
that must tell a twin from the user's own object asks here.
"""

from contextlib import contextmanager

import bpy

from ...problems import Refused, refusal

__all__ = ["COLLECTION", "TWIN_ACTION", "TWIN_BONE", "mark_twin", "mark_part", "mark_view", "is_twin", "twin_kind", "source_name",
           "source_of", "twins_in", "remove_comparison", "render_only", "render_alone", "TWIN_RIG", "parts_of",
           "carried_camera", "panel_camera"]

COLLECTION = "Flight Comparison"
TWIN_ACTION = "qflight_twin_action"          # ID property marking actions made for twins
_KIND, _OF = "qflight_twin", "qflight_twin_of"
TWIN_BONE = "qflight_twin_bone"              # on a twin armature: the bone that is compared
_PART = "qflight_twin_part_of"               # on a copy a twin armature carries: that twin's name
TWIN_RIG = "qflight_twin_rig"                # on a twin armature: the user's armature's name
_COPY_OF = "qflight_twin_copy_of"            # on a copy a twin armature carries: the user's object's name
_VIEW = "qflight_twin_view"                  # on a twin armature: the camera compared through, if any


def mark_twin(twin, source, kind):
    """Mark the object ``twin`` as the ``kind`` twin of ``source`` (an object, or a target's name)."""
    twin[_OF], twin[_KIND] = source if isinstance(source, str) else source.name, kind


def mark_part(part, twin, original):
    """Mark ``part`` (a copy of the object ``original`` a twin armature carries) as part of ``twin``: a twin
    of the same source (removed with it), of no kind of its own."""
    part[_OF], part[_KIND], part[_PART], part[_COPY_OF] = twin[_OF], f"{twin[_KIND]} PART", twin.name, original.name


def mark_view(twin, camera):
    """Mark the bone twin ``twin`` as compared through ``camera`` (a camera the user's rig carries): its
    panel and view figures are those of its copy of that camera (:func:`carried_camera`)."""
    twin[_VIEW] = camera.name


def is_twin(idb):
    """Whether ``idb`` (any ID, or None) is a comparison twin."""
    return idb is not None and bool(idb.get(_KIND))


def twin_kind(obj):
    """The kind (``'EULER'`` …) of the twin ``obj``, or None."""
    return obj.get(_KIND) if obj is not None else None


def source_name(obj):
    """The name of the object ``obj`` is a twin of, or None."""
    return obj.get(_OF) if obj is not None else None


def source_of(obj):
    """The flight's own object for ``obj`` (itself, or the source of a twin)."""
    name = source_name(obj)
    return bpy.data.objects.get(name) if name else obj


def twins_in(source=None):
    """Twin objects in the comparison collection (of the object named ``source`` only, when given)."""
    coll = bpy.data.collections.get(COLLECTION)
    return [o for o in (coll.objects if coll else ()) if is_twin(o)
            and (source is None or o.get(_OF) == source)]


def remove_comparison(source=None):
    """Remove the comparison twins (of the object named ``source`` only, when given) and their actions;
    the collection goes with its last twin. The user's own actions are never removed."""
    coll = bpy.data.collections.get(COLLECTION)
    if coll is None:
        return
    doomed = twins_in(source)
    actions = set()
    for o in doomed:
        ad = o.animation_data
        for s in [o.qflight, *(pb.qflight for pb in (o.pose.bones if o.pose else ()))]:
            actions |= {a for a in (s.flight_action, s.original_action) if a is not None}
        actions |= {ad.action} if ad is not None and ad.action is not None else set()
        bpy.data.objects.remove(o)
    for a in actions:
        if a.get(TWIN_ACTION) and a.users - int(a.use_fake_user) <= 0:
            bpy.data.actions.remove(a)
    if not coll.objects and not coll.children:
        bpy.data.collections.remove(coll)


def parts_of(twin):
    """The copies a twin armature carries (:func:`mark_part`)."""
    return [o for o in twins_in() if o.get(_PART) == twin.name]


def _user_parts(twin):
    """The user's objects a bone twin stands in for: the armature's children and the meshes it deforms."""
    rig = bpy.data.objects.get(twin.get(TWIN_RIG) or "")
    if rig is None:
        return []
    return [o for o in bpy.data.objects if not is_twin(o) and (o.parent == rig or any(
        m.type == "ARMATURE" and m.object == rig for m in getattr(o, "modifiers", ())))]


def carried_camera(twin, scene=None):
    """The camera a bone twin carries (its copy of a camera on the user's rig), else None: the copy of
    the camera it was compared through (:func:`mark_view`), else of ``scene``'s camera (default: the
    context's), else the first."""
    if not twin.get(TWIN_RIG):
        return None
    cameras = [o for o in parts_of(twin) if o.type == "CAMERA"]
    scene = scene or bpy.context.scene
    for name in (twin.get(_VIEW), scene.camera.name if scene and scene.camera else None):
        found = next((o for o in cameras if name and o.get(_COPY_OF) == name), None)
        if found is not None:
            return found
    return cameras[0] if cameras else None


def panel_camera(twin, scene):
    """The camera a twin's clip panel renders from: the twin itself (a camera twin), the camera a bone
    twin carries, else ``scene``'s camera (a bone twin seen as the user sees the rig)."""
    if not twin.get(TWIN_RIG):
        return twin
    camera = carried_camera(twin, scene) or scene.camera
    if camera is None:
        raise Refused([refusal("the scene has no camera to show the bone's twins from: set the scene camera first",
                               twin.name)])
    return camera


def _shown_and_hidden(twin):
    """What renders in ``twin``'s clip panel (the twin and the copies it carries) and what must not (every
    other twin and copy, and, for a bone twin, the user's own objects it stands in for)."""
    shown = [twin, *parts_of(twin)]
    return shown, [o for o in twins_in() + _user_parts(twin) if o not in shown]


@contextmanager
def render_only(twin):
    """While in the block, ``twin`` (with the copies it carries) is the one comparison twin that renders
    (for a clip panel); for a bone twin, the user's own copies of what it carries do not render."""
    shown, hidden = _shown_and_hidden(twin)
    coll = bpy.data.collections.get(COLLECTION)
    keep = {o.name: o.hide_render for o in shown + hidden}, coll is not None and coll.hide_render
    try:
        if coll is not None:                     # a file render_alone prepared hides the collection itself
            coll.hide_render = False
        for o in hidden:
            o.hide_render = True
        for o in shown:
            o.hide_render = False
        yield twin
    finally:
        for o in shown + hidden:
            o.hide_render = keep[0][o.name]
        if coll is not None:
            coll.hide_render = keep[1]


def render_alone(panels):
    """Make each panel scene of ``panels`` (scene -> its twin) render, for good, what :func:`render_only`
    renders there for a while: for a file a farm renders with plain Blender, which has no
    ``render_only``. The twins and their copies are made renderable, but only through a collection of
    their own panel scene ("<scene> Twin"): the comparison collection is hidden from render. The
    user's objects a bone twin stands in for are hidden from render (in that file's own scenes too)."""
    coll = bpy.data.collections.get(COLLECTION)
    if coll is not None:
        coll.hide_render = True
    for scene, twin in panels.items():
        shown, hidden = _shown_and_hidden(twin)
        own = bpy.data.collections.new(f"{scene.name} Twin")
        scene.collection.children.link(own)
        for o in shown:
            own.objects.link(o)
            o.hide_render = False
        for o in hidden:
            if not is_twin(o):
                o.hide_render = True

"""The copy every comparison twin starts from: the user's ID copied, marked, hidden from render,
with its own copy of the user's original action (an object's twin, or a bone's rig twin)."""

import bpy

from ..animation.actions import assign_action
from ..animation.twin_marks import TWIN_ACTION, mark_twin
from ..stack.original import user_action

__all__ = ["copy_with_own_action"]


def _own_action(action, name):
    """A copy of ``action`` (or a new empty action) marked as the twin's own."""
    own = action.copy() if action is not None else bpy.data.actions.new(name)
    own.name, own.use_fake_user = name, False
    own[TWIN_ACTION] = True
    return own


def copy_with_own_action(target, kind, label, coll):
    """``Object.copy()`` of ``target``'s ID named ``"<target> <label>"`` in ``coll``, marked as its ``kind``
    twin and hidden from render, animated by its own copy of the user's original action and slot
    (an action the copy duplicated is removed). Returns ``(twin, its animation data)``."""
    s = target.settings
    twin = target.id.copy()
    twin.name = f"{target.name} {label}"
    coll.objects.link(twin)
    mark_twin(twin, target.name, kind)
    twin.hide_render = True
    ad = twin.animation_data or twin.animation_data_create()
    copied = ad.action
    source, slot = user_action(target)
    own = _own_action(source, f"{twin.name} Action")
    assign_action(twin, own, slot)
    if copied is not None and copied not in (source, s.flight_action, own) and copied.users == 0:
        bpy.data.actions.remove(copied)           # an action Object.copy() duplicated
    return twin, ad

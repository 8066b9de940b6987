"""The copy every comparison twin starts from: the user's ID copied, marked, hidden from render,
with its own copy of the user's original action (an object's twin, or a bone's rig twin)."""

import bpy

from ...core import ORDERS
from ..animation.actions import assign_action
from ..animation.twin_marks import TWIN_ACTION, mark_twin
from ..stack.checks import BORROWED_ORDER
from ..stack.original import user_action

__all__ = ["copy_with_own_action", "own_rotation"]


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


def own_rotation(ad, twin, source, driven, changed, constraints, mode):
    """Make the twin's rotation its interpolation's own: on its animation data ``ad`` drop the
    drivers of the rotation paths ``driven``, point copied drivers that read ``twin``'s ``changed``
    channels (path prefixes) back at the user's ID ``source``, play its action alone (REPLACE, full
    influence), and keep the user's Euler order ``mode`` on ``constraints`` that borrow it."""
    for d in [d for d in ad.drivers if d.data_path in driven]:
        ad.drivers.remove(d)
    for d in ad.drivers:                         # copied drivers read the user's rotation, not the twin's
        for t in (v.targets[0] for v in d.driver.variables if v.type == "SINGLE_PROP"):
            if t.id == twin and t.data_path.startswith(changed):
                t.id = source
    ad.action_blend_type, ad.action_influence = "REPLACE", 1.0
    if mode in ORDERS:
        for con in constraints:
            attr = BORROWED_ORDER.get(con.type)
            if attr and getattr(con, attr) == "AUTO":
                setattr(con, attr, mode)

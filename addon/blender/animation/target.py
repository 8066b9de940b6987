"""What is animated: a *target*, the one concept every layer of the library takes.

A target is an object, or a pose bone (:mod:`.bone_target`): it knows the ID whose action animates
it (:attr:`Target.id`), the struct that holds its transform channels
(:attr:`Target.owner`), the data path of each channel in that action, its rotation
mode, its action and slot, its Flight settings and key poses (``qflight``), and its
evaluated local and world matrices at given times (through :mod:`.depsgraph`). Layers
below the UI never reach ``rotation_quaternion`` on a ``bpy.types.Object`` themselves:
they ask the target for the path, the owner or the evaluated values.
"""

import numpy as np

from ...problems import Refused, refusal
from .actions import action_fcurves, rotation_path, slot_identifier

__all__ = ["Target", "target_of"]


class Target:
    """An animated object: its channels, rotation mode, action, settings and evaluation.

    Parameters
    ----------
    obj : bpy.types.Object
    """

    kind = "OBJECT"
    has_deltas = True           # delta_location, delta_rotation_*, delta_scale (pose bones have none)
    group = "Object Transforms"  # the F-curve group of the target's transform channels
    via = None                  # the object the user reached it through (a camera the bone carries), if any

    def __init__(self, obj):
        if obj is None:
            raise Refused([refusal("no object to animate: select one")])
        self.id = obj           # the ID whose animation data (action, NLA, drivers) animates the target
        self.owner = obj        # the struct holding location, rotation_* and the deltas

    def __eq__(self, other):
        return isinstance(other, Target) and other.kind == self.kind and other.owner == self.owner

    def __hash__(self):
        return hash((self.kind, self.owner.name))

    def __repr__(self):
        return f"<Target {self.kind} {self.name!r}>"

    @property
    def name(self):
        """The name the user knows the target by (the object's)."""
        return self.id.name

    @property
    def settings(self):
        """The target's Flight settings, key poses and bake state (``qflight``)."""
        return self.owner.qflight

    # channels -----------------------------------------------------------------------------
    def path(self, prop):
        """The data path of the target's channel ``prop`` (e.g. ``'rotation_quaternion'``) in its action."""
        return prop

    def prop_of(self, fcurve):
        """The channel (``'location'``, ``'rotation_euler'`` …) ``fcurve`` animates on this target, or None
        when it animates something else of the ID (a pose bone's channel, for an object)."""
        path = fcurve.data_path
        return None if path.startswith("pose.bones[") else path

    def channels(self, curves):
        """``(prop, index)`` of the unmuted ``curves`` that animate this target: a set."""
        return {(self.prop_of(fc), fc.array_index) for fc in curves
                if not fc.mute and self.prop_of(fc) is not None}

    def own(self, curves, *props):
        """The ``curves`` that animate this target (only those on ``props``, when given): a list."""
        return [fc for fc in curves if self.prop_of(fc) is not None and (not props or self.prop_of(fc) in props)]

    @property
    def rotation_mode(self):
        return self.owner.rotation_mode

    def rotation_path(self, mode=None):
        """``(prop, length)`` of the rotation channel that rotation ``mode`` (default: the target's) uses."""
        return rotation_path(mode or self.owner.rotation_mode)

    def set_rotation_mode(self, mode):
        """Switch the rotation mode without converting (and so losing) the static rotation values."""
        o = self.owner
        if o.rotation_mode != mode:
            values = tuple(o.rotation_euler), tuple(o.rotation_quaternion), tuple(o.rotation_axis_angle)
            o.rotation_mode = mode
            o.rotation_euler, o.rotation_quaternion, o.rotation_axis_angle = values

    # action -------------------------------------------------------------------------------
    @property
    def animation_data(self):
        return self.id.animation_data

    @property
    def action(self):
        ad = self.id.animation_data
        return ad.action if ad is not None else None

    def slot_identifier(self):
        """Identifier of the action slot the ID uses (None on 4.2 or when unassigned)."""
        return slot_identifier(self.id)

    def curves(self):
        """The F-curves of the assigned action that animate the target."""
        return self.own(action_fcurves(self.action, self.slot_identifier()))

    # evaluation ---------------------------------------------------------------------------
    def evaluated(self, depsgraph):
        """The target's evaluated owner in ``depsgraph`` (its transform as Blender computed it)."""
        return self.id.evaluated_get(depsgraph)

    def is_evaluated(self, depsgraph):
        return self.id.evaluated_get(depsgraph).is_evaluated

    def world_matrix(self, evaluated):
        """The world matrix of an evaluated owner (from :meth:`evaluated`)."""
        return evaluated.matrix_world

    def parent_matrix(self):
        """The 4×4 matrix (ndarray) that takes the target's local transform to world space, now."""
        o = self.owner
        if o.parent is None:
            return np.eye(4)
        return np.array(o.parent.matrix_world) @ np.array(o.matrix_parent_inverse)


def target_of(thing):
    """The :class:`Target` of ``thing`` (an object, or a target already)."""
    return thing if isinstance(thing, Target) else Target(thing)

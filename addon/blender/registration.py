"""Explicit registration: one ``classes`` tuple, reverse order on unregister."""

import bpy

from .operators import QFLIGHT_OT_measure
from .properties import QFLIGHT_PG_object
from .ui import QFLIGHT_PT_flight

__all__ = ["classes", "register", "unregister"]

# PropertyGroups first: the pointer property below refers to them.
classes = (
    QFLIGHT_PG_object,
    QFLIGHT_OT_measure,
    QFLIGHT_PT_flight,
)

_register_classes, _unregister_classes = bpy.utils.register_classes_factory(classes)


def register():
    _register_classes()
    bpy.types.Object.qflight = bpy.props.PointerProperty(type=QFLIGHT_PG_object)


def unregister():
    del bpy.types.Object.qflight
    _unregister_classes()

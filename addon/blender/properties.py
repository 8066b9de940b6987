"""Per-object settings, stored in the .blend as ``Object.qflight``."""

import bpy

from .. import core

__all__ = ["QFLIGHT_PG_object"]

_METHOD_ITEMS = (
    ("SQUAD", "SQUAD", "Smooth spherical cubic through the key poses: even angular speed, "
     "no jumps at the keys"),
    ("SLERP", "SLERP", "Great-circle arcs at constant speed between key poses; "
     "the speed changes abruptly at each key"),
)
assert {i[0] for i in _METHOD_ITEMS} == set(core.METHODS), "method menu out of step with core.METHODS"


class QFLIGHT_PG_object(bpy.types.PropertyGroup):
    method: bpy.props.EnumProperty(
        name="Method", items=_METHOD_ITEMS, default="SQUAD",
        description="How Quaternion Flight interpolates the orientation between key poses")
    subframes: bpy.props.IntProperty(
        name="Subframes", default=4, min=1, max=64,
        description="Samples per frame when measuring (more show short spikes)")
    last_report: bpy.props.StringProperty(
        name="Last Measurement", default="",
        description="What the last Measure Flight found")

"""Per-object Flight settings and key poses, saved in the .blend as ``Object.qflight``."""

import bpy

from .. import core
from ..core.paths import LOCATION_INTERPOLATIONS
from ..core.timing import TIMINGS

__all__ = ["QFLIGHT_PG_key_pose", "QFLIGHT_PG_object", "METHOD_ITEMS", "TIMING_ITEMS", "LOCATION_ITEMS"]

METHOD_ITEMS = (
    ("SQUAD", "SQUAD", "Smooth spherical cubic through the key poses: even angular speed, "
     "no jumps at the keys"),
    ("SLERP", "SLERP", "Great-circle arcs at constant speed between key poses; "
     "the speed changes abruptly at each key"),
)
TIMING_ITEMS = (
    ("KEYED", "Keyed", "Reach each key pose at its own frame"),
    ("CONSTANT_SPEED", "Constant Speed", "Re-time the whole flight to turn at one steady angular "
     "speed over the same duration (key poses are passed at other frames)"),
)
LOCATION_ITEMS = (
    ("SMOOTH", "Smooth", "C1 spline through the key locations, on the same timing"),
    ("LINEAR", "Linear", "Straight lines between key locations"),
)
assert {i[0] for i in METHOD_ITEMS} == set(core.METHODS), "method menu out of step with core"
assert {i[0] for i in TIMING_ITEMS} == set(TIMINGS), "timing menu out of step with core"
assert {i[0] for i in LOCATION_ITEMS} == set(LOCATION_INTERPOLATIONS), "location menu out of step"


class QFLIGHT_PG_key_pose(bpy.types.PropertyGroup):
    frame: bpy.props.FloatProperty(name="Frame", description="Frame at which the pose is reached")
    location: bpy.props.FloatVectorProperty(name="Location", size=3, subtype="TRANSLATION")
    rotation: bpy.props.FloatVectorProperty(name="Rotation", size=4, subtype="QUATERNION",
                                            default=(1.0, 0.0, 0.0, 0.0))
    turn_deg: bpy.props.FloatProperty(
        name="Turn", default=0.0, min=0.0,
        description="Degrees the source animation turned from the previous key pose to this one "
                    "(above 180°, a key pose keeps only the short way)")


class QFLIGHT_PG_object(bpy.types.PropertyGroup):
    # Key poses: the sparse, editable source of the flight.
    keys: bpy.props.CollectionProperty(type=QFLIGHT_PG_key_pose)
    active_key: bpy.props.IntProperty(name="Active Key Pose", default=0, min=0)
    aim_target: bpy.props.PointerProperty(
        name="Aim At", type=bpy.types.Object,
        description="When set, Add Key Pose aims the camera at this object with a level horizon")

    # Bake settings (the defaults of qflight.bake).
    method: bpy.props.EnumProperty(name="Method", items=METHOD_ITEMS, default="SQUAD",
                                   description="How the orientation is interpolated between key poses")
    timing: bpy.props.EnumProperty(name="Timing", items=TIMING_ITEMS, default="KEYED")
    ease_in: bpy.props.FloatProperty(name="Ease In", default=0.0, min=0.0, max=0.5, subtype="FACTOR",
                                     description="Fraction of the flight spent speeding up (Constant Speed)")
    ease_out: bpy.props.FloatProperty(name="Ease Out", default=0.0, min=0.0, max=0.5, subtype="FACTOR",
                                      description="Fraction of the flight spent slowing down (Constant Speed)")
    tolerance_deg: bpy.props.FloatProperty(
        name="Tolerance", default=0.0, min=0.0, max=10.0, precision=3,
        description="0 keys every sample; above 0, write the fewest keys that keep Blender's own "
                    "evaluation within this many degrees of the exact curve")
    location_tolerance: bpy.props.FloatProperty(
        name="Location Tolerance", default=0.001, min=0.0, precision=4, subtype="DISTANCE",
        description="With Tolerance above 0: largest position error of the sparse location keys")
    subframes: bpy.props.IntProperty(name="Subframes", default=1, min=1, max=16,
                                     description="Samples per frame (more than 1 for motion blur)")
    location_interpolation: bpy.props.EnumProperty(name="Location", items=LOCATION_ITEMS, default="SMOOTH")

    # What the bake changed, so that Restore can put it back exactly.
    flight_action: bpy.props.PointerProperty(type=bpy.types.Action, name="Flight Action")
    original_action: bpy.props.PointerProperty(type=bpy.types.Action, name="Original Action")
    original_slot: bpy.props.StringProperty(name="Original Slot")
    original_rotation_mode: bpy.props.StringProperty(name="Original Rotation Mode")
    original_fake_user: bpy.props.BoolProperty(name="Original Fake User")
    original_delta_quaternion: bpy.props.FloatVectorProperty(
        name="Original Delta Quaternion", size=4, default=(1.0, 0.0, 0.0, 0.0),
        description="delta_rotation_quaternion before the bake carried the delta rotation over into it")
    original_rotation_quaternion: bpy.props.FloatVectorProperty(
        name="Original Quaternion", size=4, default=(1.0, 0.0, 0.0, 0.0),
        description="rotation_quaternion before the bake")
    original_location: bpy.props.FloatVectorProperty(
        name="Original Location", size=3, subtype="TRANSLATION",
        description="location before the bake (a static location the bake may animate)")
    is_baked: bpy.props.BoolProperty(name="Baked", default=False)

    # Results shown in the panel.
    last_keys: bpy.props.IntProperty(name="Keys Written")
    last_samples: bpy.props.IntProperty(name="Samples")
    last_error_deg: bpy.props.FloatProperty(name="Max Error", precision=5)
    last_time_ms: bpy.props.FloatProperty(name="Time", precision=1)
    last_report: bpy.props.StringProperty(name="Last Measurement", default="")
    comparison: bpy.props.StringProperty(name="Comparison", default="",
                                         description="JSON record of the last Compare (metrics per twin)")

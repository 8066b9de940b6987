"""Per-object (and per-pose-bone) Flight settings and key poses, saved in the .blend as ``Object.qflight``
and ``PoseBone.qflight``."""

import bpy

from ..operation_options import BakeOptions, CompareOptions, settings

__all__ = ["QFLIGHT_PG_key_pose", "QFLIGHT_PG_object", "QFLIGHT_PG_bone_name", "QFLIGHT_PG_problem", "BAKE_SETTINGS",
           "bake_setting", "compare_setting", "setting_property", "METHOD_ITEMS", "TIMING_ITEMS", "LOCATION_ITEMS"]

# The bake settings: each declared once, as the metadata of its BakeOptions field (label,
# description, default, range or menu); the Flight tab's (Object.qflight) and qflight.bake's
# properties are made from it.
BAKE_SETTINGS = settings(BakeOptions)
METHOD_ITEMS, TIMING_ITEMS, LOCATION_ITEMS = (BAKE_SETTINGS[n].items
                                              for n in ("method", "timing", "location_interpolation"))


def setting_property(options_type, name, operator=False):
    """A new property definition (for a class annotation) of the setting declared by field ``name``
    of ``options_type`` (``BakeOptions``, ``CompareOptions``).

    Numeric limits are hard on a PropertyGroup (the Flight tab's fields clamp what is typed,
    as every Blender field does); ``operator=True`` gives the operator's form: soft limits
    only, so that an out-of-range value from a script reaches ``execute`` and is refused there.
    """
    kind, kw = settings(options_type)[name].rna(operator)
    return getattr(bpy.props, kind)(**kw)


def bake_setting(name, operator=False):
    """A new property definition of bake setting ``name`` (see :func:`setting_property`)."""
    return setting_property(BakeOptions, name, operator)


def compare_setting(name, operator=False):
    """A new property definition of Compare setting ``name`` (see :func:`setting_property`)."""
    return setting_property(CompareOptions, name, operator)


class QFLIGHT_PG_bone_name(bpy.types.PropertyGroup):
    """A bone named for an operator (``bones=[{"name": "Shoulder"}]``; the CLI's ``--bone``)"""


class QFLIGHT_PG_key_pose(bpy.types.PropertyGroup):
    """One key pose: the frame, location and orientation the flight passes through"""

    frame: bpy.props.FloatProperty(name="Frame", description="Frame at which the pose is reached "
                                   "(fractional frames allowed)")
    location: bpy.props.FloatVectorProperty(name="Location", size=3, subtype="TRANSLATION",
                                            description="Location of the pose in the object's own (parent) space")
    rotation: bpy.props.FloatVectorProperty(name="Rotation", size=4, subtype="QUATERNION",
                                            default=(1.0, 0.0, 0.0, 0.0),
                                            description="Orientation of the pose in the object's own "
                                                        "(parent) space, as a quaternion W, X, Y, Z")
    turn_deg: bpy.props.FloatProperty(
        name="Turn (°)", default=0.0, min=0.0,
        description="Degrees the source animation turned from the previous key pose to this one "
                    "(every step's angle added up)")
    turn_vector: bpy.props.FloatVectorProperty(
        name="Turn", size=3, default=(0.0, 0.0, 0.0),
        description="The turn the source animation made from the previous key pose to this one: axis "
                    "times angle (radians, full revolutions included) in the previous pose's own axes; "
                    "past half a turn the flight follows it")
    flipped: bpy.props.BoolProperty(
        name="Quaternion Flip", default=False,
        description="The source's quaternion keys sit on opposite hemispheres here, so Blender's own "
                    "curves take the long way round; the flight takes the short way")


class QFLIGHT_PG_problem(bpy.types.PropertyGroup):
    """A refusal or warning of the last operation on a target, as the Flight tab shows it"""

    severity: bpy.props.StringProperty(name="Severity", description="REFUSAL (not done) or WARNING (done)")
    sentence: bpy.props.StringProperty(name="Sentence", description="What the user reads")
    names: bpy.props.StringProperty(name="Names", description="The bones, objects, constraints, channels or "
                                    "frames it names, one a line")


class QFLIGHT_PG_object(bpy.types.PropertyGroup):
    """Quaternion Flight settings, key poses and results of one object"""

    # Key poses: the sparse, editable source of the flight.
    keys: bpy.props.CollectionProperty(type=QFLIGHT_PG_key_pose, name="Key Poses",
                                       description="The poses the flight passes through, one per key frame")
    active_key: bpy.props.IntProperty(name="Active Key Pose", default=0, min=0,
                                      description="Index of the key pose selected in the list")
    aim_target: bpy.props.PointerProperty(
        name="Aim At", type=bpy.types.Object,
        description="When set, Add Key Pose aims the camera at this object with a level horizon")

    # Bake settings, one per BakeOptions field (the defaults of qflight.bake, declared there).
    method: bake_setting("method")
    clamp: bake_setting("clamp")
    timing: bake_setting("timing")
    ease_in: bake_setting("ease_in")
    ease_out: bake_setting("ease_out")
    tolerance_deg: bake_setting("tolerance_deg")
    location_tolerance: bake_setting("location_tolerance")
    subframes: bake_setting("subframes")
    location_interpolation: bake_setting("location_interpolation")
    smooth_deg: bake_setting("smooth_deg")

    # What the bake changed, so that Restore can put it back exactly.
    flight_action: bpy.props.PointerProperty(type=bpy.types.Action, name="Flight Action",
                                             description="The action the last bake wrote")
    original_action: bpy.props.PointerProperty(type=bpy.types.Action, name="Original Action",
                                               description="The action the bake replaced (Restore puts it back)")
    original_slot: bpy.props.StringProperty(name="Original Slot",
                                            description="The action slot the bake replaced (Blender 4.4 and later)")
    original_rotation_mode: bpy.props.StringProperty(name="Original Rotation Mode",
                                                     description="The rotation mode before the bake")
    original_fake_user: bpy.props.BoolProperty(name="Original Fake User",
                                               description="Whether the replaced action had a fake user")
    original_delta_quaternion: bpy.props.FloatVectorProperty(
        name="Original Delta Quaternion", size=4, default=(1.0, 0.0, 0.0, 0.0), subtype="QUATERNION",
        description="delta_rotation_quaternion before the bake carried the delta rotation over into it")
    original_rotation_quaternion: bpy.props.FloatVectorProperty(
        name="Original Quaternion", size=4, default=(1.0, 0.0, 0.0, 0.0), subtype="QUATERNION",
        description="rotation_quaternion before the bake")
    original_location: bpy.props.FloatVectorProperty(
        name="Original Location", size=3, subtype="TRANSLATION",
        description="location before the bake (a static location the bake may animate)")
    flight_fingerprint: bpy.props.StringProperty(
        name="Flight Fingerprint", default="", options={"HIDDEN"},
        description="Digest of the rotation and location keys the last bake wrote (to notice keys set by hand)")
    is_baked: bpy.props.BoolProperty(name="Baked", default=False,
                                     description="The flight is baked and Restore can put the original back")
    live: bpy.props.BoolProperty(name="Live", default=False,
                                 description="Key as usual: your keys stay in your action and the flight, "
                                             "playing from the NLA, is re-baked shortly after each edit")
    live_fingerprint: bpy.props.StringProperty(
        name="Live Fingerprint", default="", options={"HIDDEN"},
        description="Digest of the keys and settings the live flight was last re-baked from")

    # Results shown in the panel.
    last_keys: bpy.props.IntProperty(name="Keys Written", description="Rotation keys per channel of the last bake")
    last_samples: bpy.props.IntProperty(name="Samples", description="Samples the last bake evaluated")
    last_error_deg: bpy.props.FloatProperty(name="Max Error (°)", precision=5,
                                            description="Largest angle between the last bake as Blender "
                                                        "evaluates it and the exact curve (with Smooth: the "
                                                        "recording)")
    last_time_ms: bpy.props.FloatProperty(name="Time (ms)", precision=1,
                                          description="How long the last bake took, in milliseconds")
    last_jitter_before: bpy.props.FloatProperty(
        name="Jitter Before (°/frame²)", precision=4,
        description="Smooth: RMS angular acceleration of the recording, in degrees per frame squared")
    last_jitter_after: bpy.props.FloatProperty(
        name="Jitter After (°/frame²)", precision=4,
        description="Smooth: RMS angular acceleration of the smoothed flight as Blender evaluates it")
    last_report: bpy.props.StringProperty(name="Last Measurement", default="",
                                          description="Figures of the last Measure")
    comparison: bpy.props.StringProperty(name="Comparison", default="",
                                         description="JSON record of the last Compare (metrics per twin)")
    last_problems: bpy.props.CollectionProperty(type=QFLIGHT_PG_problem, name="Last Problems",
                                                description="The refusal or warnings of the last operation")
    last_operation: bpy.props.StringProperty(name="Last Operation", default="",
                                             description="The operation the last problems are of")

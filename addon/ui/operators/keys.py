"""Key pose operators: capture, add, remove, jump to."""

import bpy

from ... import options
from ...blender.operations import capture as capture_op
from ...blender.operations.result import problem_of
from ...blender.poses import placing
from ...blender.stack.checks import editable_problem
from . import SelectedBonesOperator, TargetOperator, poll_active_object, report_problems, report_result

__all__ = ["QFLIGHT_OT_capture_keys", "QFLIGHT_OT_add_key", "QFLIGHT_OT_remove_key",
           "QFLIGHT_OT_jump_to_key"]


def _view_region(context):
    """The 3D view to read: the one the operator runs in, else the window's first."""
    space = context.space_data
    if space is not None and space.type == "VIEW_3D":
        return space.region_3d
    screen = context.window.screen if context.window else None
    for area in (screen.areas if screen else ()):
        if area.type == "VIEW_3D":
            return area.spaces.active.region_3d
    return None


def _index(op, settings):
    """The key pose ``op.index`` names (-1: the active one), or None after an ERROR report."""
    try:
        i = options.check_index(op.index, len(settings.keys))
        i = settings.active_key if i == -1 else i
        return options.check_index(i, len(settings.keys), "The active key pose")
    except ValueError as exc:
        op.report({"ERROR"}, str(exc))
        return None


class QFLIGHT_OT_capture_keys(SelectedBonesOperator, bpy.types.Operator):
    """Turn the object's existing animation into key poses: one per frame holding a rotation or location key"""
    bl_idname = "qflight.capture_keys"
    bl_label = "Capture Key Poses"
    bl_options = {"REGISTER", "UNDO"}
    target_what = "the object to capture"
    poll = classmethod(poll_active_object)

    def execute(self, context):
        targets = self.targets(context)
        if targets is None:
            return {"CANCELLED"}
        result = capture_op.op(targets)
        cancelled = report_result(self, result)
        if cancelled:
            return cancelled
        for target, n in zip(result.targets, result.counts):
            self.report({"INFO"}, f"Captured {n} key pose{'s' if n != 1 else ''} from '{target.name}'")
        return {"FINISHED"}


class QFLIGHT_OT_add_key(TargetOperator, bpy.types.Operator):
    """Add a key pose at the current frame from the object's transform or from the 3D view"""
    bl_idname = "qflight.add_key"
    bl_label = "Add Key Pose"
    bl_options = {"REGISTER", "UNDO"}

    source: bpy.props.EnumProperty(
        name="From", default="OBJECT", description="Where the pose is read from",
        items=(("OBJECT", "Object", "The object's current location and rotation"),
               ("VIEW", "3D View", "Where the 3D view's eye is and where it looks: fly there, then add")))
    aim: bpy.props.BoolProperty(
        name="Aim at Target", default=False,
        description="Aim at the Flight tab's Aim At object with a level horizon")
    frame: bpy.props.FloatProperty(**options.KEY_FRAME.op_prop(
        name="Frame", description=f"Frame of the pose (default: the current frame); {options.KEY_FRAME.accepted}"))
    target_what = "the object to add a key pose to"
    poll = classmethod(poll_active_object)

    def execute(self, context):
        targets = self.targets(context)
        if targets is None:
            return {"CANCELLED"}
        frame = self.frame if self.properties.is_property_set("frame") else context.scene.frame_current
        target = targets[0]
        try:
            frame = options.KEY_FRAME.check(frame)
            if self.source == "VIEW":
                region = _view_region(context)
                if region is None:
                    raise ValueError("no 3D view to read the pose from")
                location, quat = placing.view_pose(target, region)
            else:
                location, quat = placing.current_pose(target)
            if self.aim:
                aim = target.settings.aim_target
                if aim is None or aim == target.id:
                    raise ValueError("set an Aim At object (other than this one) in the Flight tab first")
                quat = placing.aimed_rotation(target, location, aim)
            replaced = placing.add_pose(target, frame, location, quat)
        except ValueError as exc:
            report_problems(self, [problem_of(exc)])
            return {"CANCELLED"}
        verb = "Replaced the key pose" if replaced else "Added a key pose"
        self.report({"INFO"}, f"{verb} at frame {frame:g} ({len(target.settings.keys)} in all)")
        return {"FINISHED"}


class QFLIGHT_OT_remove_key(TargetOperator, bpy.types.Operator):
    """Remove the selected key pose"""
    bl_idname = "qflight.remove_key"
    bl_label = "Remove Key Pose"
    bl_options = {"REGISTER", "UNDO"}

    index: bpy.props.IntProperty(name="Index", default=-1, description="Pose to remove (-1: the active one)")
    target_what = "the object whose key pose to remove"
    poll = classmethod(poll_active_object)

    def execute(self, context):
        targets = self.targets(context)
        if targets is None:
            return {"CANCELLED"}
        problem = editable_problem(targets[0])
        if problem:
            report_problems(self, [problem])
            return {"CANCELLED"}
        s = targets[0].settings
        i = _index(self, s)
        if i is None:
            return {"CANCELLED"}
        frame = s.keys[i].frame
        s.keys.remove(i)
        s.active_key = max(0, min(i, len(s.keys) - 1))
        self.report({"INFO"}, f"Removed the key pose at frame {frame:g}")
        return {"FINISHED"}


class QFLIGHT_OT_jump_to_key(TargetOperator, bpy.types.Operator):
    """Go to the frame of the selected key pose"""
    bl_idname = "qflight.jump_to_key"
    bl_label = "Jump to Key Pose"
    bl_options = {"REGISTER"}

    index: bpy.props.IntProperty(name="Index", default=-1, description="Pose to go to (-1: the active one)")
    target_what = "the object whose key pose to go to"
    poll = classmethod(poll_active_object)

    def execute(self, context):
        targets = self.targets(context)
        if targets is None:
            return {"CANCELLED"}
        s = targets[0].settings
        i = _index(self, s)
        if i is None:
            return {"CANCELLED"}
        frame = s.keys[i].frame
        context.scene.frame_set(int(frame), subframe=frame - int(frame))
        return {"FINISHED"}

"""Add ▸ Quaternion Flight Sample: build a sample scene by code."""

import bpy

from ...samples.flights import SAMPLES

__all__ = ["QFLIGHT_OT_add_sample", "QFLIGHT_MT_add_sample", "menu_func"]


class QFLIGHT_OT_add_sample(bpy.types.Operator):
    """Build a Quaternion Flight sample scene (environment and keyed camera) in a new scene"""
    bl_idname = "qflight.add_sample"
    bl_label = "Add Quaternion Flight Sample"
    bl_options = {"REGISTER", "UNDO"}

    sample: bpy.props.EnumProperty(
        name="Sample", description="Which sample flight to build", items=[(k, k.replace("_", " ").title(), fn().description) for k, fn in SAMPLES.items()])

    def execute(self, context):
        from ...samples.rigs import sample_key_count
        from ...samples.scenes import build_sample
        scene, cam = build_sample(self.sample)
        if context.window is not None:
            context.window.scene = scene
        scene.view_layers[0].objects.active = cam
        self.report({"INFO"}, f"Built the {self.sample} sample in scene '{scene.name}' "
                              f"({sample_key_count(cam)} key poses)")
        return {"FINISHED"}


class QFLIGHT_MT_add_sample(bpy.types.Menu):
    """Build one of Quaternion Flight's sample scenes"""
    bl_idname = "QFLIGHT_MT_add_sample"
    bl_label = "Quaternion Flight Sample"

    def draw(self, context):
        for key in SAMPLES:
            self.layout.operator("qflight.add_sample", text=key.replace("_", " ").title()).sample = key


def menu_func(self, context):
    self.layout.menu("QFLIGHT_MT_add_sample", icon="CAMERA_DATA")

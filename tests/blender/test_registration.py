"""Register, unregister, register: exactly one of each class and property."""

import bpy
import pytest

from addon.ui import registration

NAMES = [cls.__name__ for cls in registration.classes]


def registered_names():
    return [cls.__name__ for cls in registration.classes if cls.is_registered]


def test_register_cycle_leaves_one_of_each():
    import addon
    assert registered_names() == []
    for _ in range(3):
        addon.register()
        assert registered_names() == NAMES
        assert "qflight" in bpy.types.Object.bl_rna.properties
        assert bpy.ops.qflight.measure.poll() is False            # no active object
        with pytest.raises(ValueError):                           # a second copy is refused
            bpy.utils.register_class(registration.classes[1])
        addon.unregister()
        assert registered_names() == []
        assert "qflight" not in bpy.types.Object.bl_rna.properties


def test_one_prefix_everywhere():
    for cls in registration.classes:
        assert cls.__name__.startswith("QFLIGHT_")
        idname = getattr(cls, "bl_idname", "")
        assert not idname or idname.startswith(("qflight.", "QFLIGHT_"))


def test_settings_are_saved_with_the_object(registered, tmp_path):
    obj = bpy.data.objects.new("Cam", bpy.data.cameras.new("Cam"))
    bpy.context.scene.collection.objects.link(obj)
    obj.qflight.method = "SLERP"
    obj.qflight.subframes = 8
    path = str(tmp_path / "settings.blend")
    bpy.ops.wm.save_as_mainfile(filepath=path)
    bpy.ops.wm.read_homefile(use_empty=True)
    bpy.ops.wm.open_mainfile(filepath=path)
    obj = bpy.data.objects["Cam"]
    assert (obj.qflight.method, obj.qflight.subframes) == ("SLERP", 8)

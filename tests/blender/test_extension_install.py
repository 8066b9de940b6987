"""The extension zip: built and validated by Blender's own tool, installed into an
isolated user directory, enabled, disabled and enabled again."""

import os
import subprocess
import sys

import addon_utils
import bpy
import pytest

from conftest import ROOT

MODULE = "bl_ext.user_default.quaternion_flight"


def extension_cli():
    path = os.path.join(bpy.utils.system_resource("SCRIPTS"), "addons_core", "bl_pkg", "cli", "blender_ext.py")
    assert os.path.isfile(path), path
    return path


def run_cli(*args):
    proc = subprocess.run([sys.executable, extension_cli(), *args], capture_output=True, text=True)
    assert proc.returncode == 0, proc.stdout + proc.stderr
    return proc.stdout


@pytest.fixture(scope="module")
def built_zip(tmp_path_factory):
    out = tmp_path_factory.mktemp("dist")
    run_cli("build", "--source-dir", ROOT, "--output-dir", str(out))
    (zip_path,) = [os.path.join(out, f) for f in os.listdir(out) if f.endswith(".zip")]
    return zip_path


def test_zip_validates_and_holds_only_the_extension(built_zip):
    import zipfile
    assert os.path.basename(built_zip).startswith("quaternion_flight-")
    assert "Success" in run_cli("validate", built_zip)
    names = zipfile.ZipFile(built_zip).namelist()
    assert "blender_manifest.toml" in names and "__init__.py" in names and "LICENSE" in names
    assert "addon/core/sampling.py" in names
    assert "addon/farm/comparison_job.yaml" in names        # the farm job ships with the extension
    assert not [n for n in names if n.startswith(("tests/", "bench/", "tools/", ".")) or n.endswith(".pyc")]


def qflight_present():
    return (hasattr(bpy.types, "QFLIGHT_OT_measure")
            and "qflight" in bpy.types.Object.bl_rna.properties)


def test_install_enable_disable_enable(built_zip):
    user_ext = bpy.utils.user_resource("EXTENSIONS")
    assert os.path.realpath(user_ext).startswith(os.path.realpath(os.environ["BLENDER_USER_RESOURCES"]))
    assert not qflight_present()
    bpy.ops.extensions.package_install_files(filepath=built_zip, repo="user_default", enable_on_install=True)
    try:
        assert MODULE in bpy.context.preferences.addons
        assert qflight_present()
        assert os.path.isfile(os.path.join(user_ext, "user_default", "quaternion_flight", "blender_manifest.toml"))

        bpy.ops.preferences.addon_disable(module=MODULE)
        assert MODULE not in bpy.context.preferences.addons
        assert not qflight_present()

        bpy.ops.preferences.addon_enable(module=MODULE)
        assert qflight_present()
        # the installed copy works: measure a keyed object through it
        obj = bpy.data.objects.new("Cam", None)
        bpy.context.scene.collection.objects.link(obj)
        for f, z in ((1, 0.0), (11, 1.0)):
            obj.rotation_euler = (0, 0, z)
            obj.keyframe_insert("rotation_euler", frame=f)
        with bpy.context.temp_override(active_object=obj, object=obj):
            assert bpy.ops.qflight.measure(method="SLERP") == {"FINISHED"}
        assert obj.qflight.last_report.startswith("SLERP through 2 keys")
    finally:
        addon_utils.disable(MODULE, default_set=True)
        repos = [r.module for r in bpy.context.preferences.extensions.repos]
        bpy.ops.extensions.package_uninstall(repo_index=repos.index("user_default"), pkg_id="quaternion_flight")
    assert not qflight_present()

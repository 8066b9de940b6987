"""No CLI command leaves a folder in the temporary directory (issue 27): the CLI ends with
``os._exit``, which skips Blender's removal of its own ``blender_XXXXXX`` folder (bpy.app.tempdir)."""

import os

from conftest import run_cli


def test_no_folder_left_in_the_temporary_directory(tmp_path, monkeypatch):
    temp = tmp_path / "temp"
    temp.mkdir()
    for name in ("TMPDIR", "TEMP", "TMP"):
        monkeypatch.setenv(name, str(temp))
    blend = tmp_path / "orbit.blend"
    runs = {
        "samples build": ["samples", "build", "orbit", "--output", str(blend)],
        "bake": ["bake", "--blend", str(blend), "--save", str(tmp_path / "baked.blend")],
        "a refused bake": ["bake", "--blend", str(blend), "--object", "NoSuchObject"],
        "a refused command line": ["bake", "--tolerance", "-1"],
    }
    for what, args in runs.items():
        out = run_cli(args, tmp_path / "cli_user")
        assert out.returncode == (0 if what in ("samples build", "bake") else (2 if "line" in what else 1)), \
            (what, out.stderr)
        assert os.listdir(temp) == [], f"{what} left {os.listdir(temp)} in the temporary directory"

"""``export-gltf`` and ``check-gltf`` run headless as a user runs them (conftest.run_cli)."""

import re

import pytest

from conftest import run_cli


@pytest.fixture(scope="module")
def baked_blend(tmp_path_factory):
    d = tmp_path_factory.mktemp("gltf_cli")
    user = d / "user"
    built, baked = d / "crane.blend", d / "crane_baked.blend"
    assert run_cli(["samples", "build", "camera_crane", "--output", str(built)], user).returncode == 0
    r = run_cli(["bake", "--blend", str(built), "--save", str(baked)], user)
    assert r.returncode == 0, r.stderr
    return d, user, built, baked


def _one_line(r):
    lines = [ln for ln in r.stderr.splitlines() if ln.startswith("qflight ")]
    assert len(lines) == 1 and len(lines[0]) <= 200, r.stderr
    return lines[0]


def test_export_then_check(baked_blend):
    d, user, built, baked = baked_blend
    out = d / "crane.glb"
    r = run_cli(["export-gltf", "--blend", str(baked), "--output", str(out)], user)
    assert r.returncode == 0, r.stderr
    m = re.search(r"exported Rig:Arm: (\d+) CUBICSPLINE rotation keys, largest angle to Blender ([\d.]+)°.*"
                  r" 0 opposite-hemisphere neighbours \(the stock exporter: (\d+) samples\)", r.stdout)
    assert m, r.stdout
    assert all(line.startswith("exported ") for line in r.stdout.splitlines()), r.stdout   # only the results
    assert int(m.group(1)) == 12 and float(m.group(2)) < 0.001 and int(m.group(3)) == 97
    assert out.read_bytes()[:4] == b"glTF" and "wrote" in r.stderr and "Extracting primitive" not in r.stdout + r.stderr
    c = run_cli(["check-gltf", str(out), "--blend", str(baked)], user)
    assert c.returncode == 0 and "Rig:Arm: 12 CUBICSPLINE rotation keys" in c.stdout, c.stderr
    lin = d / "crane.gltf"
    r = run_cli(["export-gltf", "--blend", str(baked), "--output", str(lin), "--object", "Camera", "--linear"], user)
    assert r.returncode == 0 and "LINEAR rotation keys" in r.stdout, r.stderr


def test_bad_input_is_one_line_and_writes_nothing(baked_blend):
    d, user, built, baked = baked_blend
    folder = d / "a_folder.glb"
    folder.mkdir()
    r = run_cli(["export-gltf", "--blend", str(baked), "--output", str(folder)], user)
    assert r.returncode == 1 and "is a folder" in _one_line(r)
    r = run_cli(["export-gltf", "--blend", str(baked), "--output", str(d / "x.obj")], user)
    assert r.returncode == 1 and ".glb or .gltf" in _one_line(r) and not (d / "x.obj").exists()
    r = run_cli(["export-gltf", "--blend", str(baked), "--output", str(d / "y.glb"), "--bone", "Arm"], user)
    assert r.returncode == 1 and "--object" in _one_line(r) and not (d / "y.glb").exists()
    r = run_cli(["check-gltf", str(built), "--blend", str(baked)], user)
    assert r.returncode == 1 and "neither a .glb nor a .gltf" in _one_line(r)
    r = run_cli(["check-gltf", str(d / "none.glb"), "--blend", str(baked)], user)
    assert r.returncode == 1 and "no such file" in _one_line(r)


def test_a_scene_without_flights_exports_and_says_so(baked_blend):
    d, user, built, baked = baked_blend
    out = d / "plain.glb"
    r = run_cli(["export-gltf", "--blend", str(built), "--output", str(out)], user)
    assert r.returncode == 0 and "no baked flights" in r.stderr and out.exists(), r.stderr
    r = run_cli(["check-gltf", str(out), "--blend", str(built)], user)
    assert r.returncode == 1 and "no baked flights" in _one_line(r)

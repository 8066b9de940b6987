"""The exported files in an independent glTF runtime (three.js under node, AnimationMixer, world
quaternions) against Blender's playback, and through the Khronos glTF Validator. Both are pinned in
tools/gltf_runtime/package.json; `make test` installs them (tools/gltf_runtime/setup.sh). Skipped
only where node is not installed."""

import json
import os
import shutil
import subprocess

import numpy as np
import pytest

from addon.blender.gltf import gltf_file
from addon.blender.operations import gltf as gltf_op
from addon.core import gltf_curves
from test_gltf_export import NODES, _frames, baked, blender_world

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
RUNTIME = os.path.join(ROOT, "tools", "gltf_runtime")

pytestmark = pytest.mark.skipif(shutil.which("node") is None, reason="node is not installed: no three.js runtime")


@pytest.fixture(scope="module", autouse=True)
def runtime():
    if not os.path.isdir(os.path.join(RUNTIME, "node_modules", "three")):
        subprocess.run(["bash", os.path.join(RUNTIME, "setup.sh")], check=True, timeout=300)


def three(path, animation, nodes, scene, frames):
    """three.js's world quaternions of the nodes named ``nodes`` (found by their glTF node index)."""
    fps = scene.render.fps / scene.render.fps_base
    g = gltf_file.read(str(path))
    index = [str(g.find_node(n)) for n in nodes]
    r = subprocess.run(["node", os.path.join(RUNTIME, "play.mjs"), str(path), animation, ",".join(index),
                        str(fps), f"{frames[0]:g}", f"{frames[-1]:g}", "10"],
                       capture_output=True, text=True, timeout=120, cwd=RUNTIME)
    assert r.returncode == 0, r.stderr
    played = json.loads(r.stdout)
    played["quats"] = {n: played["quats"][i] for n, i in zip(nodes, index)}
    return played


def three_deg(played, scene, name, frames):
    worst = 0.0
    for node, kind in NODES[name]:
        ours = gltf_curves.from_gltf_order(np.array(played["quats"][node]))
        worst = max(worst, float(gltf_curves.angle_deg(ours, blender_world(scene, node, kind, frames)).max()))
    return worst


@pytest.mark.parametrize("name", ["gimbal_dive", "shoulder_swing", "camera_crane"])
def test_three_js_plays_what_blender_plays_and_the_validator_finds_no_errors(registered, tmp_path, name):
    scene, targets, bake = baked(name)
    frames = _frames(targets)
    animation = targets[0].action.name
    nodes = [n for n, _ in NODES[name]]
    for linear, within in ((False, 0.001), (True, targets[0].settings.tolerance_deg)):
        path = tmp_path / f"{name}_{linear}.glb"
        result = gltf_op.op([], gltf_op.GltfOptions(str(path), linear=linear))
        assert not result.refused
        played = three(path, animation, nodes, scene, frames)
        assert played["errors"] == 0, played["codes"]
        assert three_deg(played, scene, name, frames) < within


def test_three_js_plays_the_stock_exporters_cubicspline_far_off(registered, tmp_path):
    scene, targets, bake = baked("gimbal_dive")
    frames = _frames(targets)
    path = tmp_path / "stock_off.glb"
    assert not gltf_op.op([], gltf_op.GltfOptions(str(path), exact=False, always_sample=False)).refused
    played = three(path, targets[0].action.name, ["Camera"], scene, frames)
    assert three_deg(played, scene, "gimbal_dive", frames) > 90

"""The background-mode CLI, end to end, and the HTML report in headless Chromium."""

import os
import re
import shutil
import subprocess
import tempfile

import bpy
import numpy as np
import pytest

from conftest import run_cli


def cli(*args, tmp):
    """Run the CLI the way a user does (conftest.run_cli)."""
    return run_cli(args, tmp / "cli_user")


def test_help_and_listing(tmp_path):
    out = cli("samples", "list", tmp=tmp_path)
    assert out.returncode == 0
    assert [line.split()[0] for line in out.stdout.splitlines()] == ["gimbal_dive", "barrel_roll", "flythrough", "orbit",
                                                                  "recorded_camera", "shoulder_swing", "arm_wave",
                                                                  "camera_crane"]
    for sub in ("samples", "bake", "compare", "render", "report", "demo"):
        h = cli(sub, "--help", tmp=tmp_path)
        assert h.returncode == 0 and "usage: qflight " + sub in h.stdout


def test_errors_are_one_line_and_non_zero(tmp_path):
    out = cli("bake", "--blend", str(tmp_path / "missing.blend"), tmp=tmp_path)
    assert out.returncode == 1
    assert out.stderr.strip().splitlines()[-1] == f"qflight bake: error: --blend {tmp_path / 'missing.blend'}: no such file"
    built = cli("samples", "build", "orbit", "--output", str(tmp_path / "orbit.blend"), tmp=tmp_path)
    assert built.returncode == 0, built.stderr
    out = cli("render", "--blend", str(tmp_path / "orbit.blend"), tmp=tmp_path)
    assert out.returncode == 1 and out.stderr.strip().splitlines()[-1] == \
        "qflight render: error: 'Camera' has no comparison twins: run `compare` first"
    out = cli("render", "--frames", "a-b", tmp=tmp_path)
    assert out.returncode == 2 and out.stderr.strip() == \
        "qflight render: error: --frames 'a-b' is not a frame range; accepted: START..END, e.g. 1..50 or " \
        "-20..10, frames from -1048574 to 1048574"


def chromium():
    return shutil.which("chromium") or shutil.which("chromium-browser")


def headless(*args):
    profile = tempfile.mkdtemp(prefix="qf_chromium_")
    return subprocess.run([chromium(), "--headless", "--no-sandbox", "--disable-gpu", "--disable-quic",
                           "--no-first-run", "--disable-background-networking", "--disable-component-update",
                           "--disable-sync", f"--user-data-dir={profile}", "--allow-file-access-from-files",
                           "--virtual-time-budget=10000", *args], capture_output=True, text=True, timeout=120)


def test_build_compare_render_farm_and_report(tmp_path):
    blend, compared = str(tmp_path / "dive.blend"), str(tmp_path / "compared.blend")
    assert cli("samples", "build", "gimbal_dive", "--output", blend, tmp=tmp_path).returncode == 0
    out = cli("compare", "--blend", blend, "--save", compared, tmp=tmp_path)
    assert out.returncode == 0, out.stderr
    assert re.search(r"^Euler: \d+ frames near gimbal lock", out.stdout, re.M)
    clip_path = str(tmp_path / "clip.mp4")
    out = cli("render", "--blend", compared, "--frames", "30..33", "--panel-size", "64x36",
              "--output", clip_path, tmp=tmp_path)
    assert out.returncode == 0, out.stderr
    assert out.stdout.strip().splitlines()[-1] == clip_path and "[1/" in out.stdout + out.stderr
    # farm: prepare, render each panel's chunk on its own, compose
    farm = str(tmp_path / "farm.mp4")
    common = ["--blend", compared, "--frames", "30-33", "--panel-size", "64x36", "--output", farm]
    assert cli("render", *common, "--prepare", str(tmp_path / "farm.blend"), tmp=tmp_path).returncode == 0
    for panel in ("euler", "quaternion", "slerp", "squad"):
        r = cli("render", *common, "--panel", panel, tmp=tmp_path)
        assert r.returncode == 0, r.stderr
    assert cli("render", *common, "--compose", tmp=tmp_path).returncode == 0
    assert bpy.data.movieclips.load(farm).frame_duration == 4
    # report
    rep = tmp_path / "report"
    out = cli("report", "--blend", compared, "--clip", clip_path, "--frames", "30..33", "--output", str(rep),
              tmp=tmp_path)
    assert out.returncode == 0, out.stderr
    page = (rep / "index.html").read_text()
    assert '"clip": {"first": 30, "frames": 4' in page                # the cursor follows the clip's own frames
    for needle in ("<video", "clip.mp4", "metrics_speed.png", "metrics_trace.png", "Key poses", "LinMat", "Verdicts"):
        assert needle in page
    assert {"clip.mp4", "metrics.json", "metrics.csv", "metrics_speed.png", "metrics_trace.png"} <= set(os.listdir(rep))
    # ... opened in headless Chromium, offline: the video loads with the clip's duration
    assert chromium(), "chromium is installed by tools/install_sysdeps.sh"
    dom = headless("--dump-dom", (rep / "index.html").as_uri()).stdout
    duration = float(re.search(r'id="duration">([0-9.]+)<', dom).group(1))
    assert duration == pytest.approx(4 / 24, abs=0.01)
    from addon.render.layout import Layout
    lay = Layout(4, 64, 36)                                           # 2×2 panels of 64×36, bands, separators
    assert re.search(rf'id="size">{lay.width}×{lay.height}<', dom)
    shot = tmp_path / "shot.png"
    headless(f"--screenshot={shot}", "--window-size=1100,1400", (rep / "index.html").as_uri())
    img = bpy.data.images.load(str(shot))
    px = np.empty(img.size[0] * img.size[1] * 4, dtype=np.float32)
    img.pixels.foreach_get(px)
    assert px.reshape(-1, 4)[:, :3].std() > 0.05                     # not a blank page

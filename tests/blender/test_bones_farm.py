"""The farm clip of a pose bone (issue 15): ``render --prepare [--job]``, ``--panel`` and ``--compose``
with ``--object Rig --bone NAME`` or a camera a bone carries, as for an object.

Oracle: the one-shot clip of the same bone, decoded frame by frame (Blender's own movie reader),
within the codec tolerance the object farm tests use; the twins' panels differ from each other at
the frames compared, so a panel showing the wrong twin (or the user's own rig) cannot match."""

import os

import bpy
import numpy as np

from clip_frames import clip_frame, pixels
from conftest import run_cli
from farm_run import blender_command, openjd

PW, PH = 64, 36
KINDS = ("euler", "quaternion", "slerp", "squad")


def cli(tmp_path, *args):
    r = run_cli(list(args), tmp_path / "user")
    assert r.returncode == 0, r.stderr
    return r


def compared(tmp_path, sample, *target):
    blend, cmp = str(tmp_path / f"{sample}.blend"), str(tmp_path / "cmp.blend")
    cli(tmp_path, "samples", "build", sample, "--output", blend)
    cli(tmp_path, "compare", "--blend", blend, *target, "--save", cmp)
    return cmp


def assert_same_clip(one, farm, frames):
    assert bpy.data.movieclips.load(farm).frame_duration == frames
    for f in range(1, frames + 1):
        assert np.abs(clip_frame(one, f) - clip_frame(farm, f)).max() < 2 / 255, f


def assert_twins_differ(panels, frame):
    """Every two twins' panels differ at ``frame``: the comparison against the one-shot clip tells them apart."""
    seen = {k: pixels(os.path.join(panels, k, f"f_{frame:04d}.png")) for k in KINDS}
    for i, a in enumerate(KINDS):
        for b in KINDS[i + 1:]:
            assert np.abs(seen[a] - seen[b]).max() > 0.1, (a, b)


def test_farm_job_of_a_bone_renders_its_one_shot_clip(tmp_path):
    target = ("--object", "Rig", "--bone", "UpperArm")
    cmp = compared(tmp_path, "shoulder_swing", *target)
    common = ["--blend", cmp, *target, "--frames", "8..9", "--panel-size", f"{PW}x{PH}"]
    one = str(tmp_path / "one.mp4")
    cli(tmp_path, "render", *common, "--output", one, "--keep-panels")
    assert_twins_differ(str(tmp_path / "one_panels"), 9)
    farm_dir = tmp_path / "farm"
    farm, prepared, job = str(farm_dir / "clip.mp4"), str(tmp_path / "prepared.blend"), str(tmp_path / "job.yaml")
    r = cli(tmp_path, "render", *common, "--output", farm, "--prepare", prepared, "--job", job)
    assert "not supported" not in r.stderr and not os.path.exists(farm)
    # plain Blender renders each panel (the job's render step calls nothing of Quaternion Flight)
    res = openjd("run", job, "--step", "Compose", "--run-dependencies",
                 "-p", f"BlenderCommand={blender_command(tmp_path)}")
    assert res.returncode == 0, res.stdout[:1500] + "\n...\n" + res.stdout[-1500:]
    assert sorted(os.listdir(farm_dir / "clip_panels")) == list(KINDS)
    assert_same_clip(one, farm, 2)


def test_farm_clip_of_a_camera_on_a_bone_from_panels_and_from_the_job(tmp_path):
    cmp = compared(tmp_path, "camera_crane")                  # the scene camera rides the crane's Arm bone
    common = ["--blend", cmp, "--frames", "12..13", "--panel-size", f"{PW}x{PH}"]
    one = str(tmp_path / "one.mp4")
    cli(tmp_path, "render", *common, "--output", one, "--keep-panels")
    assert_twins_differ(str(tmp_path / "one_panels"), 12)
    farm = str(tmp_path / "farm.mp4")
    prepared, job = str(tmp_path / "prepared.blend"), str(tmp_path / "job.yaml")
    cli(tmp_path, "render", *common, "--output", farm, "--prepare", prepared, "--job", job)
    log = tmp_path / "blender.log"
    for kind in KINDS:                                       # each panel on its own, then composed
        r = cli(tmp_path, "render", *common, "--output", farm, "--panel", kind, "--log", str(log))
        assert r.stdout == "", r.stdout                      # Blender's per-frame lines: in the log only
        assert log.read_text().count("Saved:") == 2          # frames 12 and 13 of this panel
    r = cli(tmp_path, "render", *common, "--output", farm, "--compose")
    assert r.stdout.splitlines() == [farm], r.stdout      # the clip's path, and nothing of Blender's
    assert_same_clip(one, farm, 2)
    # the same panels composed with the live speeds: the one-shot clip with --speed
    one_speed = str(tmp_path / "one_speed.mp4")
    cli(tmp_path, "render", *common, "--output", one_speed, "--speed")
    cli(tmp_path, "render", *common, "--output", farm, "--compose", "--speed")
    assert_same_clip(one_speed, farm, 2)
    # the prepared file's job: its panels rendered by plain Blender, composed by the Flight tab's operator
    job_clip = str(tmp_path / "job out" / "clip.mp4")
    res = openjd("run", job, "--step", "Compose", "--run-dependencies", "-p", f"Output={job_clip}",
                 "-p", f"BlenderCommand={blender_command(tmp_path)}")
    assert res.returncode == 0, res.stdout[:1500] + "\n...\n" + res.stdout[-1500:]
    assert_same_clip(one, job_clip, 2)
    # the report of that clip: refused without the frames it shows (its cursor would run out of step)
    rep = tmp_path / "rep"
    r = run_cli(["report", "--blend", cmp, "--clip", one, "--output", str(rep)], tmp_path / "user")
    assert r.returncode != 0 and "has 2 frames, the key range" in r.stderr and not rep.exists(), r.stderr
    assert len(r.stderr.strip().splitlines()) == 1 and len(r.stderr.strip()) <= 200 + len("qflight report: error: ")
    cli(tmp_path, "report", "--blend", cmp, "--clip", one, "--frames", "12..13", "--output", str(rep))
    assert '"clip": {"first": 12, "frames": 2' in (rep / "index.html").read_text()

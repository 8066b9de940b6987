"""The farm job: the shipped Open Job Description template, its filled-in copies, and a
local ``openjd run`` of it whose clip equals the one-shot render's."""

import os
import re
import subprocess

import bpy
import numpy as np
import pytest
import yaml                       # comes with openjd-cli (requirements/blender.txt)

from addon.farm import job
from addon.samples.scenes import build_sample
from clip_frames import clip_frame
from conftest import run_cli
from farm_run import blender_command, openjd
from flight_scene import run

PW, PH, FRAMES = 64, 36, (34, 36)


def cli(*args, tmp):
    return run_cli(args, tmp / "cli_user")


def test_the_shipped_template_passes_openjd_check():
    out = openjd("check", job.TEMPLATE)
    assert out.returncode == 0 and "passes validation" in out.stdout, out.stdout + out.stderr
    doc = yaml.safe_load(job.template_text())
    params = {p["name"]: p for p in doc["parameterDefinitions"]}
    assert set(params) == {"PreparedBlend", "Output", "FrameStart", "FrameEnd", "ChunkSize", "BlenderCommand"}
    assert params["BlenderCommand"]["default"] == "blender"
    assert all(p.get("description") for p in params.values())
    render, compose = doc["steps"]
    assert compose["dependencies"] == [{"dependsOn": render["name"]}]
    # the render step is plain Blender: nothing of Quaternion Flight is called there
    assert "qflight." not in str(render["script"]) and "addon" not in str(render["script"])


def test_filled_copy_keeps_the_template_and_refuses_bad_values(tmp_path):
    values = {"PreparedBlend": "/farm/shot 1/prepared.blend", "Output": "/farm/shot 1/clip.mp4",
              "FrameStart": -3, "FrameEnd": 40, "ChunkSize": 7}
    path = job.write_job(str(tmp_path / "job.yaml"), values, ["Euler", "Squad"])
    doc = yaml.safe_load(open(path).read())
    defaults = {p["name"]: p["default"] for p in doc["parameterDefinitions"]}
    for name in ("PreparedBlend", "Output"):                  # relative to the job file, as openjd wants
        assert not os.path.isabs(defaults[name])
        defaults[name] = os.path.normpath(os.path.join(tmp_path, defaults[name]))
    assert defaults == dict(values, BlenderCommand="blender")
    panel = doc["steps"][0]["parameterSpace"]["taskParameterDefinitions"][0]
    assert panel["range"] == ["Euler", "Squad"]
    assert openjd("check", path).returncode == 0
    assert os.listdir(tmp_path) == ["job.yaml"]                      # no temporary left behind
    before = open(path).read()
    for bad, panels, needle in (({"FrameStart": 5, "FrameEnd": 4}, None, "frame range 5-4 is empty"),
                                ({"ChunkSize": 0}, None, "ChunkSize must be at least 1, got 0"),
                                ({"Frames": 3}, None, "unknown job parameter 'Frames'"),
                                ({"FrameEnd": "40"}, None, "FrameEnd must be a whole number"),
                                ({}, ["Euler", "Bogus"], "panels must be distinct names")):
        with pytest.raises(ValueError, match=needle):
            job.write_job(path, bad, panels)
    assert open(path).read() == before and os.listdir(tmp_path) == ["job.yaml"]
    (tmp_path / "folder.yaml").mkdir()
    with pytest.raises(ValueError, match="is a folder"):
        job.write_job(str(tmp_path / "folder.yaml"), values)
    assert os.listdir(tmp_path / "folder.yaml") == []


def test_openjd_run_renders_the_one_shot_clip(registered, tmp_path):
    scene, cam = build_sample("gimbal_dive", bpy.context.scene)
    assert run("compare", cam) == {"FINISHED"}
    compared = str(tmp_path / "compared.blend")
    bpy.ops.wm.save_as_mainfile(filepath=compared, copy=True)
    one = str(tmp_path / "one.mp4")
    assert run("render_comparison", cam, filepath=one, panel_width=PW, panel_height=PH,
               frame_start=FRAMES[0], frame_end=FRAMES[1], fps=24) == {"FINISHED"}

    shots = tmp_path / "shots"
    shots.mkdir()
    clip_path, prepared, job_path = str(shots / "clip.mp4"), str(tmp_path / "prepared.blend"), str(tmp_path / "job.yaml")
    # --job without --prepare, or onto a folder: one line, non-zero, nothing written
    common = ["--blend", compared, "--output", clip_path]
    for extra, needle in ((["--job", job_path], "--job needs --prepare"),
                          (["--prepare", prepared, "--job", str(shots)], "is a folder")):
        out = cli("render", *common, *extra, tmp=tmp_path)
        assert out.returncode != 0 and needle in out.stderr, out.stderr
        assert out.stderr.strip().count("\n") == 0 and "Traceback" not in out.stderr, out.stderr
    assert os.listdir(shots) == [] and not os.path.exists(prepared) and not os.path.exists(job_path)
    out = cli("render", "--blend", compared, "--frames", f"{FRAMES[0]}-{FRAMES[1]}", "--panel-size", f"{PW}x{PH}",
              "--output", clip_path, "--prepare", prepared, "--job", job_path, tmp=tmp_path)
    assert out.returncode == 0, out.stderr
    assert os.path.isfile(prepared) and not os.path.exists(clip_path)
    assert openjd("check", job_path).returncode == 0
    doc = yaml.safe_load(open(job_path).read())
    defaults = {p["name"]: p["default"] for p in doc["parameterDefinitions"]}
    assert os.path.join(tmp_path, defaults["PreparedBlend"]) == prepared
    assert os.path.join(tmp_path, defaults["Output"]) == clip_path
    assert (defaults["FrameStart"], defaults["FrameEnd"]) == FRAMES

    # the farm puts the clip elsewhere than the file was prepared for: the panels follow it
    farm_out = tmp_path / "farm out"
    farm_out.mkdir()
    clip_path, shots = str(farm_out / "clip.mp4"), farm_out
    res = openjd("run", job_path, "--step", "Compose", "--run-dependencies", "-p", f"Output={clip_path}",
                 "-p", f"BlenderCommand={blender_command(tmp_path)}", "-p", "ChunkSize=2")
    assert res.returncode == 0, res.stdout[:1500] + "\n...\n" + res.stdout[-1500:]
    # every panel in chunks of 2 (34-35, 36): eight render tasks, then the compose task
    panels = shots / "clip_panels"
    assert sorted(os.listdir(panels)) == ["euler", "quaternion", "slerp", "squad"]
    for kind in os.listdir(panels):
        assert sorted(os.listdir(panels / kind)) == [f"f_{f:04d}.png" for f in range(FRAMES[0], FRAMES[1] + 1)]
    starts = [res.stdout.count(f"ChunkStart(INT) = {f}") for f in range(FRAMES[0], FRAMES[1] + 1)]
    assert starts == [4, 0, 4] and res.stdout.count("Running step 'Compose'") == 1
    # each task renders its own chunk only: every panel frame is rendered exactly once
    saved = sorted(os.path.relpath(p, panels) for p in re.findall(r"Saved: '([^']+\.png)'", res.stdout))
    assert saved == sorted(os.path.join(k, f"f_{f:04d}.png") for k in ("euler", "quaternion", "slerp", "squad")
                           for f in range(FRAMES[0], FRAMES[1] + 1)), saved
    assert not os.path.exists(tmp_path / "shots" / "clip_panels")    # not where the file was prepared for
    mc = bpy.data.movieclips.load(clip_path)
    assert mc.frame_duration == FRAMES[1] - FRAMES[0] + 1
    ref = bpy.data.movieclips.load(one)
    assert tuple(mc.size) == tuple(ref.size) and mc.fps == ref.fps
    for f in range(1, FRAMES[1] - FRAMES[0] + 2):
        assert np.abs(clip_frame(one, f) - clip_frame(clip_path, f)).max() < 2 / 255


def template_args(step):
    doc = yaml.safe_load(job.template_text())
    return next(s for s in doc["steps"] if s["name"] == step)["script"]["actions"]["onRun"]["args"]


def test_steps_on_a_file_that_is_not_prepared_fail_with_one_line(tmp_path):
    plain = str(tmp_path / "plain.blend")
    bpy.ops.wm.save_as_mainfile(filepath=plain, copy=True)
    launcher = blender_command(tmp_path)
    env = dict(os.environ, BLENDER_USER_RESOURCES=str(tmp_path / "worker_user"))
    for step, values, needle in (
            ("RenderPanels", {"Param.PreparedBlend": plain, "Task.Param.Panel": "Euler", "Param.Output": "x.mp4",
                              "Task.Param.ChunkStart": "1", "Param.ChunkSize": "2", "Param.FrameEnd": "3"},
             "no panel scene 'Scene': is this a file prepared by render --prepare?"),
            ("Compose", {"Param.PreparedBlend": plain, "Param.Output": str(tmp_path / "x.mp4"),
                         "Param.FrameStart": "1", "Param.FrameEnd": "3"},
             "this file has no panel scenes")):
        args = []
        for a in template_args(step):
            for key, value in values.items():
                a = a.replace("{{" + key + "}}", value)
            args.append(a)
        out = subprocess.run([launcher, *args], capture_output=True, text=True, env=env, timeout=300, cwd=tmp_path)
        assert out.returncode == 1, out.stderr
        assert needle in out.stderr and "Traceback" not in out.stderr, out.stderr
    assert sorted(os.listdir(tmp_path)) == ["blender", "plain.blend"]           # nothing written


def test_compose_prepared_refuses_missing_frames_and_writes_nothing(registered, tmp_path):
    from addon.blender.compare import twins as twin_lib
    from addon.blender.output import clip
    scene, cam = build_sample("gimbal_dive", bpy.context.scene)
    with pytest.raises(RuntimeError, match="this file has no panel scenes"):
        bpy.ops.qflight.compose_prepared(filepath=str(tmp_path / "c.mp4"))
    assert run("compare", cam) == {"FINISHED"}
    req = clip.ClipRequest(str(tmp_path / "c.mp4"), *FRAMES, panel_width=PW, panel_height=PH)
    clip.prepare_panels(scene, twin_lib.twins_of(cam.name), req)
    with pytest.raises(RuntimeError, match=r"panel euler lacks frames 34…36 \(3 of 3\): render them first"):
        bpy.ops.qflight.compose_prepared(filepath=str(tmp_path / "c.mp4"))
    assert not os.path.exists(tmp_path / "c.mp4")


def test_a_farm_clip_with_live_speeds_is_the_one_shot_clip_with_them(registered, tmp_path):
    # Prepared with Show Speed, the panels a farm renders compose into the clip the one-shot
    # render gives with Show Speed: readouts and speed traces under every panel.
    from addon.blender.compare.twins import twins_of
    from addon.blender.output import clip, farm
    scene, cam = build_sample("gimbal_dive", bpy.context.scene)
    assert run("compare", cam) == {"FINISHED"}
    one, plain = str(tmp_path / "one.mp4"), str(tmp_path / "plain.mp4")
    for path, speed in ((one, True), (plain, False)):
        assert run("render_comparison", cam, filepath=path, panel_width=PW, panel_height=PH, frame_start=FRAMES[0],
                   frame_end=FRAMES[1], fps=24, show_speed=speed) == {"FINISHED"}
    out = str(tmp_path / "farm" / "clip.mp4")
    os.makedirs(os.path.dirname(out))
    req = clip.clip_request(out, *FRAMES, "BLENDER_WORKBENCH", PW, PH, 24, f"{scene.name}: {cam.name}", None,
                            False, scene)
    for sc in farm.prepare_farm_panels(scene, twins_of(cam.name), req, show_speed=True).values():
        os.makedirs(clip.panel_dir(out, sc["qflight_panel"]))
        clip.render_chunk(sc, *FRAMES)
    assert farm.compose_prepared(out) == out
    ref = bpy.data.movieclips.load(one)
    assert tuple(bpy.data.movieclips.load(out).size) == tuple(ref.size) != tuple(bpy.data.movieclips.load(plain).size)
    for f in range(1, FRAMES[1] - FRAMES[0] + 2):
        assert np.abs(clip_frame(one, f) - clip_frame(out, f)).max() < 2 / 255


def test_the_smoothed_twin_is_a_farm_step_of_its_own(registered, tmp_path):
    # Compare with Smooth above 0 made a fifth twin: the job renders its panel as chunks of a
    # step's own, and the composed clip is the one-shot five-panel clip.
    scene, cam = build_sample("recorded_camera", bpy.context.scene)
    assert run("compare", cam) == {"FINISHED"}
    compared, frames = str(tmp_path / "compared.blend"), (119, 120)
    bpy.ops.wm.save_as_mainfile(filepath=compared, copy=True)
    one = str(tmp_path / "one.mp4")
    assert run("render_comparison", cam, filepath=one, panel_width=PW, panel_height=PH, frame_start=frames[0],
               frame_end=frames[1], fps=24) == {"FINISHED"}
    clip_path = str(tmp_path / "shots" / "clip.mp4")
    prepared, job_path = str(tmp_path / "p.blend"), str(tmp_path / "j.yaml")
    out = cli("render", "--blend", compared, "--frames", f"{frames[0]}..{frames[1]}", "--panel-size", f"{PW}x{PH}",
              "--output", clip_path, "--prepare", prepared, "--job", job_path, tmp=tmp_path)
    assert out.returncode == 0, out.stderr
    doc = yaml.safe_load(open(job_path).read())
    panel = doc["steps"][0]["parameterSpace"]["taskParameterDefinitions"][0]
    assert panel["range"] == ["Euler", "Quaternion", "Slerp", "Squad", "Smoothed"]
    assert openjd("check", job_path).returncode == 0
    res = openjd("run", job_path, "--step", "Compose", "--run-dependencies", "-p", "ChunkSize=1",
                 "-p", f"BlenderCommand={blender_command(tmp_path)}")
    assert res.returncode == 0, res.stdout[:1500] + "\n...\n" + res.stdout[-1500:]
    assert [res.stdout.count(f"ChunkStart(INT) = {f}") for f in frames] == [5, 5]       # a chunk a frame a panel
    assert res.stdout.count("Panel(STRING) = Smoothed") == 2
    panels = tmp_path / "shots" / "clip_panels"
    assert sorted(os.listdir(panels)) == ["euler", "quaternion", "slerp", "smoothed", "squad"]
    assert sorted(os.listdir(panels / "smoothed")) == [f"f_{f:04d}.png" for f in range(frames[0], frames[1] + 1)]
    mc, ref = bpy.data.movieclips.load(clip_path), bpy.data.movieclips.load(one)
    assert mc.frame_duration == 2 and tuple(mc.size) == tuple(ref.size)
    w = tuple(ref.size)[0]
    assert 3 * PW < w < 4 * PW                                             # three columns: five panels
    for f in (1, 2):
        assert np.abs(clip_frame(one, f) - clip_frame(clip_path, f)).max() < 2 / 255

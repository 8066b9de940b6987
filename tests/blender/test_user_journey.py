"""What a new user meets following the README and docs/: the report shows what the export wrote."""

import math
import os
import re

import bpy
import pytest

from flight_scene import run


def _camera_keyed_in_euler():
    """A camera keyed by hand with keyframe_insert at four Euler poses, as an animator keys it."""
    sc = bpy.context.scene
    cam = bpy.data.objects.new("Cam", bpy.data.cameras.new("Cam"))
    sc.collection.objects.link(cam)
    sc.camera = cam
    cam.rotation_mode = "XYZ"
    for f, loc, rot in [(1, (0, 0, 0), (80, 0, 0)), (9, (2, 0, 1), (60, 30, 45)),
                        (17, (4, 2, 1), (30, 60, 120)), (25, (4, 5, 2), (90, 10, 200))]:
        cam.location, cam.rotation_euler = loc, [math.radians(a) for a in rot]
        cam.keyframe_insert("location", frame=f)
        cam.keyframe_insert("rotation_euler", frame=f)
    return cam


def test_report_page_shows_every_plot_the_export_wrote(registered, tmp_path):
    from addon.cli import commands
    cam = _camera_keyed_in_euler()
    assert run("capture_keys", cam) == {"FINISHED"}
    assert run("compare", cam) == {"FINISHED"}
    folder = tmp_path / "report"
    folder.mkdir()
    page = open(commands.write_report(cam, str(folder))).read()
    written = {n for n in os.listdir(folder) if n.endswith(".png")}
    shown = set(re.findall(r"<img src='([^']+)'", page))
    assert written                                   # the export wrote its plots
    assert shown == written                          # ... and the page shows each of them


def test_compare_help_names_every_file_the_export_writes(registered, tmp_path, capsys):
    from addon.cli import arguments as cli
    cam = _camera_keyed_in_euler()
    run("capture_keys", cam)
    run("compare", cam)
    assert run("export_metrics", cam, filepath=str(tmp_path / "FILE.json")) == {"FINISHED"}
    capsys.readouterr()
    with pytest.raises(SystemExit):
        cli.parser().parse_args(["compare", "--help"])
    text = " ".join(capsys.readouterr().out.split())
    for name in sorted(os.listdir(tmp_path)):
        assert name in text, f"compare --help does not name {name}"


def test_cli_progress_goes_to_stderr_results_to_stdout(tmp_path):
    """docs/cli.md: "progress goes to stderr"; stdout keeps the results a script reads."""
    from test_cli import cli
    blend, compared, clip_path = (str(tmp_path / n) for n in ("o.blend", "c.blend", "c.mp4"))
    assert cli("samples", "build", "orbit", "--output", blend, tmp=tmp_path).returncode == 0
    baked = cli("bake", "--blend", blend, "--tolerance", "0.1", tmp=tmp_path)
    assert baked.returncode == 0, baked.stderr
    assert re.search(r"^qflight: \[1/2\] sampling \d+ times", baked.stderr, re.M)   # the bake's progress ...
    assert "qflight: [" not in baked.stdout                                      # ... on stderr only
    assert re.fullmatch(r"baked '.+': \d+ rotation keys, max error \d\.\d{4}°\n", baked.stdout), baked.stdout
    assert cli("compare", "--blend", blend, "--save", compared, tmp=tmp_path).returncode == 0
    args = ["render", "--blend", compared, "--frames", "1..2", "--panel-size", "32x18", "--panels", "euler,squad",
            "--output", clip_path]
    out = cli(*args, tmp=tmp_path)
    assert out.returncode == 0, out.stderr
    steps = re.findall(r"^qflight: \[(\d+)/(\d+)\] .* · (\d+)/(\d+) frames", out.stderr, re.M)
    assert steps and steps[0][:2] == ("1", "3") and steps[-1][2] == steps[-1][3] == "6"   # 2 panels + compose
    assert "qflight: [" not in out.stdout
    assert out.stdout.strip().splitlines()[-1] == clip_path
    per_frame = re.compile(r"^(Saved: |Fra:|(Video )?[Aa]ppend frame|\S+\s+render\s+\|)", re.M)
    assert not per_frame.search(out.stdout + out.stderr)         # Blender's per-frame log is held back ...
    loud = cli(*args, "--verbose", tmp=tmp_path)
    assert loud.returncode == 0 and per_frame.search(loud.stdout)   # ... unless asked for
    log = tmp_path / "blender.log"
    logged = cli(*args, "--log", str(log), tmp=tmp_path)
    assert logged.returncode == 0 and not per_frame.search(logged.stdout + logged.stderr)
    assert per_frame.search(log.read_text())                     # ... or written where the user said


def test_report_refuses_a_clip_that_is_not_an_mp4(tmp_path):
    """`report --clip F.mp4`: a .blend given by mistake is refused, and no report folder appears."""
    from test_cli import cli
    wrong = tmp_path / "flight.blend"
    wrong.write_bytes(b"BLENDER-v500")
    rep = tmp_path / "rep"
    out = cli("report", "--clip", str(wrong), "--output", str(rep), tmp=tmp_path)
    assert out.returncode == 1
    assert out.stderr.strip().splitlines()[-1] == f"qflight report: error: --clip {wrong}: must be the comparison clip, an .mp4"
    assert not rep.exists()


def test_an_empty_object_name_is_refused_not_read_as_the_camera(tmp_path):
    """`--object ""` (an unset shell variable) names no object: refused, nothing baked or saved."""
    from test_cli import cli
    blend, saved = str(tmp_path / "o.blend"), tmp_path / "baked.blend"
    assert cli("samples", "build", "orbit", "--output", blend, tmp=tmp_path).returncode == 0
    out = cli("bake", "--blend", blend, "--object", "", "--save", str(saved), tmp=tmp_path)
    assert out.returncode == 1
    assert out.stderr.strip().splitlines()[-1].startswith("qflight bake: error: --object '': no such object")
    assert not saved.exists()


ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
COMMANDS = ("samples", "bake", "compare", "render", "report", "demo", "fix-flips", "export-gltf", "check-gltf")


def _docs_text():
    """The README and every page of docs/ (the CLI reference is docs/cli.md), one after another."""
    docs = os.path.join(ROOT, "docs")
    paths = [os.path.join(ROOT, "README.md")] + sorted(
        os.path.join(docs, n) for n in os.listdir(docs) if n.endswith(".md"))
    return "\n".join(open(p, encoding="utf-8").read() for p in paths)


def _readme_cli_options():
    """(command, option) for every CLI option the README and docs/ show: the synopsis and every example."""
    text = _docs_text()
    found = set()
    synopsis = re.search(r"```\nsamples list \|.*?```", text, re.S).group(0)
    command = None
    for line in synopsis.splitlines()[1:-1]:
        words = line.split()
        if words and words[0] in COMMANDS:
            command = words[0]
        found |= {(command, o) for o in re.findall(r"(--[a-z][a-z-]*)", line)}
    for m in re.finditer(r"(?:`|\$PY |addon\.cli )(%s)((?:\s+--?[A-Za-z][\w-]*(?:[ =](?!-)[^\s`]+)?)+)"
                         % "|".join(COMMANDS), text):
        found |= {(m.group(1), o) for o in re.findall(r"(--[a-z][a-z-]*)", m.group(2))}
    return found


def test_every_cli_option_the_readme_shows_exists(capsys):
    from addon.cli import arguments as cli
    shown = _readme_cli_options()
    assert len({c for c, _ in shown}) == len(COMMANDS) and len(shown) > 30     # the parse found them
    for command in COMMANDS:
        capsys.readouterr()
        with pytest.raises(SystemExit):
            cli.parser().parse_args([command, "--help"])
        help_text = capsys.readouterr().out
        accepted = set(re.findall(r"(--[a-z][a-z-]*)", help_text))
        missing = sorted(o for c, o in shown if c == command and o not in accepted)
        assert not missing, f"README or docs/ show `{command}` options its --help does not have: {missing}"


def test_every_operator_the_readme_names_is_registered(registered):
    names = set(re.findall(r"`(?:bpy\.ops\.)?qflight\.([a-z_]+)`", _docs_text()))
    assert len(names) >= 10
    missing = sorted(n for n in names if not hasattr(bpy.types, "QFLIGHT_OT_" + n))
    assert not missing, f"README or docs/ name operators that are not registered: {missing}"


def _said_edited(warnings, action_name):
    return [w for w in warnings if action_name in w and "by hand" in w]


def test_keys_set_by_hand_in_the_flight_action_are_warned_about(registered):
    """After a bake the flight action is the active one, so an animator's next keyframe_insert
    lands there; Capture does not read it and Bake replaces it: both say so."""
    from addon.operation_options import BakeOptions
    from addon.blender.bake import bake as bake_lib
    from addon.blender.animation.target import Target
    from addon.blender.poses import capture
    sc = bpy.context.scene
    cam = bpy.data.objects.new("Cam", bpy.data.cameras.new("Cam"))
    sc.collection.objects.link(cam)
    cam.rotation_mode = "XYZ"
    for f, rot in [(1, (80, 0, 0)), (10, (60, 30, 45))]:
        cam.rotation_euler = [math.radians(a) for a in rot]
        cam.keyframe_insert("rotation_euler", frame=f)
    warnings = []
    capture.capture(Target(cam), warnings)
    result = bake_lib.bake(Target(cam), BakeOptions())
    assert not _said_edited(warnings + result.warnings, "Cam Flight")
    warnings = []
    capture.capture(Target(cam), warnings)                                  # nothing edited: nothing said
    assert not _said_edited(warnings, "Cam Flight")
    assert not _said_edited(bake_lib.bake(Target(cam), BakeOptions()).warnings, "Cam Flight")

    assert cam.animation_data.action.name == "Cam Flight"
    cam.rotation_quaternion = (0.9, 0.0, 0.43, 0.0)
    cam.keyframe_insert("rotation_quaternion", frame=20)         # the animator keys on
    warnings = []
    assert capture.capture(Target(cam), warnings) == 2                      # the hand key is not a pose ...
    assert _said_edited(warnings, "Cam Flight")                  # ... and Capture says so
    assert _said_edited(bake_lib.bake(Target(cam), BakeOptions()).warnings, "Cam Flight")
    assert not _said_edited(bake_lib.bake(Target(cam), BakeOptions()).warnings, "Cam Flight")


def test_long_turn_warning_says_how_far_apart_the_poses_are(registered):
    """The gimbal dive's Euler curves turn 253° between keys 2 and 3 whose poses are far
    closer: the warning gives both angles, so the user can tell a detour from a meant turn."""
    from mathutils import Quaternion
    from addon.operation_options import BakeOptions
    from addon.blender.bake import bake as bake_lib
    from addon.blender.animation.target import Target
    from addon.blender.poses import capture
    from flight_scene import keyed_camera
    cam = keyed_camera()
    warnings = []
    capture.capture(Target(cam), warnings)
    poses = {p.frame: Quaternion(p.rotation) for p in cam.qflight.keys}
    long_turns = [w for w in warnings if w.startswith("the animation turns")]
    assert long_turns
    for w in long_turns:
        a, b = (float(x) for x in re.search(r"between frames (\S+) and (\S+):", w).groups())
        apart = math.degrees(poses[a].rotation_difference(poses[b]).angle)
        assert f"the key poses are {apart:.0f}° apart" in w, w

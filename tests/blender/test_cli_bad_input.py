"""The CLI battery: every bad input is one line on stderr, a non-zero exit, and nothing written.

Each case runs the CLI as a user does (a subprocess). Command lines that are wrong by
themselves are refused before bpy is imported (a tenth of a second each); the rest
need the file opened first. After every case the scratch folder, and the folder of
the target, hold exactly what they held before.
"""

import os
import subprocess
import sys

import bpy
import pytest

from addon import files
from conftest import ROOT, run_cli

ORBIT = "orbit.blend"           # a sample scene without comparison twins
COMPARED = "compared.blend"     # the same after `compare`


def cli(*args, user):
    return run_cli(args, user, timeout=300)


def listing(folder):
    out = {}
    for root, dirs, names in os.walk(folder):
        for n in dirs + names:
            p = os.path.join(root, n)
            out[os.path.relpath(p, folder)] = os.path.getsize(p) if os.path.isfile(p) else None
    return out


@pytest.fixture(scope="module")
def scratch(tmp_path_factory):
    d = tmp_path_factory.mktemp("cli_bad")
    user = str(tmp_path_factory.mktemp("cli_user"))
    r = cli("samples", "build", "orbit", "--output", str(d / ORBIT), user=user)
    assert r.returncode == 0, r.stderr
    r = cli("compare", "--blend", str(d / ORBIT), "--save", str(d / COMPARED), user=user)
    assert r.returncode == 0, r.stderr
    (d / "notes.txt").write_text("not a blend file\n")
    (d / "blocked_panels").write_text("a file where the farm's panel folder would go")
    (d / "shots").mkdir()
    (d / "shots" / "take1.txt").write_text("the user's")
    (d / "corrupt.blend").write_bytes((d / ORBIT).read_bytes()[:3000])     # a .blend cut short
    return d, user


def refused(scratch, args, status, message, where=None):
    """Run ``args`` ({d} is the scratch folder); assert the exit status, that stderr ends in
    the one-line ``message`` and has no traceback, and that nothing appeared or changed."""
    d, user = scratch
    folders = [str(d)] + ([where.format(d=d)] if where else [])
    before = {f: listing(f) for f in folders}
    r = cli(*[a.format(d=d) for a in args], user=user)
    err = r.stderr.strip().splitlines()
    assert r.returncode == status, r.stderr[-3000:]
    assert "Traceback" not in r.stderr + r.stdout
    assert err and err[-1] == message.format(d=d), err[-3:]
    assert {f: listing(f) for f in folders} == before
    return r


# Wrong by themselves: refused while parsing, exit 2, before bpy is even imported.
RANGES = [
    (["render", "--panel-size", "0x0"], "render", "--panel-size 0x0: width 0 is out of range; "
     "accepted: even numbers from 16 to 4096 pixels"),
    (["render", "--panel-size", "99999x99999"], "render", "--panel-size 99999x99999: width 99999 is out of "
     "range; accepted: even numbers from 16 to 4096 pixels"),
    (["render", "--panel-size", "64x35"], "render", "--panel-size 64x35: height 35 is odd (H.264 needs even "
     "sizes); accepted: even numbers from 16 to 4096 pixels"),
    (["render", "--fps", "0"], "render", "--fps 0 is out of range; accepted: numbers from 1 to 240 frames per second"),
    (["render", "--fps", "1000"], "render", "--fps 1000 is out of range; accepted: numbers from 1 to 240 frames per second"),
    (["bake", "--tolerance", "-1"], "bake", "--tolerance -1 is out of range; accepted: numbers from 0 to 10 degrees"),
    (["bake", "--tolerance", "nan"], "bake", "--tolerance nan is out of range; accepted: numbers from 0 to 10 degrees"),
    (["bake", "--tolerance", "1e9"], "bake", "--tolerance 1e+09 is out of range; accepted: numbers from 0 to 10 degrees"),
    (["bake", "--subframes", "0"], "bake", "--subframes 0 is out of range; accepted: whole numbers from 1 to 16 "
     "samples per frame"),
    (["bake", "--subframes", "100"], "bake", "--subframes 100 is out of range; accepted: whole numbers from 1 to 16 "
     "samples per frame"),
    (["render", "--frames", "-20..10", "--fps", "-5"], "render",           # the frames parse, the fps does not
     "--fps -5 is out of range; accepted: numbers from 1 to 240 frames per second"),
    (["render", "--frames", "10..-20"], "render", "--frames 10..-20 is empty: the end comes before the start"),
    (["render", "--frames", "-2000000..0"], "render", "--frames start -2000000 is out of range; accepted: whole "
     "numbers from -1048574 to 1048574"),
    (["render", "--panels", "euler,foo"], "render", "--panels 'euler,foo': unknown panel 'foo'; accepted: 2 to 4 of "
     "euler,quaternion,slerp,squad"),
    (["render", "--panel", "euler", "--compose"], "render", "argument --compose: not allowed with argument --panel"),
    (["render", "--compose", "--prepare", "{d}/farm.blend"], "render",
     "argument --prepare: not allowed with argument --compose"),
    (["render", "--panel", "euler", "--speed"], "render",
     "--speed shows on the composed clip and cannot go with --panel: give it with the one-shot render, "
     "--prepare or --compose"),
    (["render", "--prepare", "{d}/f.blend", "--keep-panels"], "render",
     "--keep-panels is for a one-shot render and cannot go with --prepare"),
    (["samples", "build"], "samples", "samples build needs a sample NAME; accepted: gimbal_dive, barrel_roll, "
     "flythrough, orbit, recorded_camera, shoulder_swing, arm_wave, camera_crane"),
    (["samples", "list", "orbit"], "samples", "samples list takes no NAME and no --output (use samples build NAME "
     "--output F.blend)"),
    (["bake", "--method", "LERP"], "bake", "--method 'LERP' is not a method; accepted: SLERP, SQUAD"),
    (["bake", "--tolerance"], "bake", "argument --tolerance: expected one argument"),
    (["bake", "--foo"], None, "unrecognized arguments: --foo"),
    (["fly"], None, "'fly' is not a command; accepted: samples, bake, compare, render, report, fix-flips, demo, export-gltf, check-gltf"),
    ([], None, "the following arguments are required: command"),
]


@pytest.mark.parametrize("args, cmd, message", RANGES, ids=[" ".join(a) or "nothing" for a, _, _ in RANGES])
def test_bad_command_lines_are_refused_before_anything_runs(scratch, args, cmd, message):
    refused(scratch, args, 2, f"qflight{' ' + cmd if cmd else ''}: error: {message}")


def test_help_documents_the_ranges_it_enforces(scratch):
    """What --help says is accepted is what the parser accepts: the limit passes, one past it is refused."""
    from addon import options
    _, user = scratch
    for cmd, option, r in (("bake", "--tolerance", options.TOLERANCE), ("bake", "--subframes", options.BAKE_SUBFRAMES),
                           ("render", "--fps", options.FPS)):
        assert r.accepted in " ".join(cli(cmd, "--help", user=user).stdout.split()), option
        over = r.hi + 1
        refused(scratch, [cmd, option, f"{over:g}"], 2,
                f"qflight {cmd}: error: {option} {over:g} is out of range; accepted: {r.accepted}")
    assert "-20..10" in " ".join(cli("render", "--help", user=user).stdout.split())


# Need the file: refused with exit 1 before any long work, nothing written.
NOT_BLEND = "qflight bake: error: --blend {d}/notes.txt: is not a .blend file"
FILES = [
    ("missing blend", ["bake", "--blend", "{d}/none.blend"], "qflight bake: error: --blend {d}/none.blend: no such file", None),
    ("folder as blend", ["bake", "--blend", "{d}/shots"], "qflight bake: error: --blend {d}/shots: is a folder, not a file", None),
    ("text as blend", ["bake", "--blend", "{d}/notes.txt"], NOT_BLEND, None),
    ("corrupt blend", ["compare", "--blend", "{d}/corrupt.blend"], None, None),
    ("save onto a folder", ["bake", "--blend", "{d}/" + ORBIT, "--save", "{d}/shots"],
     "qflight bake: error: --save {d}/shots: is a folder; give a file name inside it", "{d}/shots"),
    ("save under a file", ["bake", "--blend", "{d}/" + ORBIT, "--save", "{d}/notes.txt/x.blend"],
     "qflight bake: error: --save {d}/notes.txt/x.blend: cannot make the file's folder, {d}/notes.txt is a file", None),
    ("save as text", ["samples", "build", "orbit", "--output", "{d}/orbit.txt"],
     "qflight samples: error: --output {d}/orbit.txt: must end in .blend", None),
    ("metrics under a file", ["compare", "--blend", "{d}/" + ORBIT, "--metrics", "{d}/notes.txt/m.json"],
     "qflight compare: error: --metrics {d}/notes.txt/m.json: cannot make the file's folder, {d}/notes.txt is a file", None),
    ("output onto a folder", ["render", "--blend", "{d}/" + COMPARED, "--output", "{d}/shots"],
     "qflight render: error: --output {d}/shots: is a folder; give a file name inside it", "{d}/shots"),
    ("output not mp4", ["render", "--blend", "{d}/" + COMPARED, "--output", "{d}/clip.avi"],
     "qflight render: error: --output {d}/clip.avi: must end in .mp4", None),
    ("report onto a file", ["report", "--blend", "{d}/" + COMPARED, "--output", "{d}/notes.txt"],
     "qflight report: error: --output {d}/notes.txt: is a file, not a folder", None),
    ("missing clip", ["report", "--blend", "{d}/" + COMPARED, "--output", "{d}/rep", "--clip", "{d}/none.mp4"],
     "qflight report: error: --clip {d}/none.mp4: no such file", None),
    ("text as clip", ["report", "--blend", "{d}/" + COMPARED, "--output", "{d}/rep", "--clip", "{d}/notes.txt"],
     "qflight report: error: --clip {d}/notes.txt: must be the comparison clip, an .mp4", None),
    ("no such object", ["compare", "--blend", "{d}/" + ORBIT, "--object", "Nope"], None, None),
    ("wrong letter case", ["compare", "--blend", "{d}/" + ORBIT, "--object", "camera"], None, None),
    ("render before compare", ["render", "--blend", "{d}/" + ORBIT, "--frames=-20..10", "--output", "{d}/new/c.mp4"],
     "qflight render: error: 'Camera' has no comparison twins: run `compare` first", None),
    ("report before compare", ["report", "--blend", "{d}/" + ORBIT, "--output", "{d}/rep"],
     "qflight report: error: 'Camera' has no comparison: run `compare` first", None),
    ("panels folder is a file", ["render", "--blend", "{d}/" + COMPARED, "--output", "{d}/blocked.mp4",
                                 "--panel", "euler"],
     "qflight render: error: the panel folder of --output {d}/blocked_panels: is a file, not a folder", None),
    ("compose before the panels", ["render", "--blend", "{d}/" + COMPARED, "--frames", "1..3", "--panel-size",
                                   "64x36", "--output", "{d}/farm/c.mp4", "--compose"],
     "qflight render: error: panel euler lacks frames 1…3 (3 of 3): render them first", None),
]


@pytest.mark.parametrize("name, args, message, where", FILES, ids=[c[0] for c in FILES])
def test_bad_files_and_wrong_order_are_refused_and_change_nothing(scratch, name, args, message, where):
    if message is None:                  # messages that name Blender's own words or the object list
        message = {"corrupt blend": "qflight compare: error: --blend {d}/corrupt.blend: Blender "
                                    f"{bpy.app.version_string} cannot open it: ",
                   "no such object": "qflight compare: error: --object 'Nope': no such object; ",
                   "wrong letter case": "qflight compare: error: --object 'camera': no such object; "
                                        "did you mean 'Camera'?"}[name]
        d, user = scratch
        before = listing(str(d))
        r = cli(*[a.format(d=d) for a in args], user=user)
        assert r.returncode == 1 and "Traceback" not in r.stderr
        last = r.stderr.strip().splitlines()[-1]
        assert last.startswith(message.format(d=d)) and len(last) <= 200
        assert os.path.join(str(d), "corrupt.blend") not in last[len(message.format(d=d)):]   # the path said once
        assert listing(str(d)) == before
        return
    refused(scratch, args, 1, message, where)


def test_unwritable_places(scratch, tmp_path):
    d, _ = scratch
    if os.geteuid() == 0:
        place = "/proc"                      # root ignores permissions; nothing can be made in /proc
    else:
        place = str(tmp_path / "ro")
        os.mkdir(place, 0o555)
    refused(scratch, ["bake", "--blend", "{d}/" + ORBIT, "--save", place + "/a/x.blend"], 1,
            f"qflight bake: error: --save {place}/a/x.blend: the folder {place} is not writable")
    refused(scratch, ["render", "--blend", "{d}/" + COMPARED, "--output", place + "/c.mp4", "--prepare",
                      "{d}/farm.blend"], 1, f"qflight render: error: --output {place}/c.mp4: the folder {place} "
                                            "is not writable")


def test_render_keeps_what_it_did_not_make(scratch, tmp_path):
    """A one-shot render uses a private panel folder: an existing <output>_panels (farm
    frames) survives it, and --keep-panels refuses to write over such frames."""
    d, user = scratch
    out = tmp_path / "shots" / "clip.mp4"
    farm = tmp_path / "shots" / "clip_panels" / "euler"
    farm.mkdir(parents=True)
    (farm / "f_0001.png").write_bytes(b"a farm's frame")
    before = listing(str(tmp_path))
    r = cli("render", "--blend", str(d / COMPARED), "--frames", "-1..0", "--panel-size", "32x18",
            "--fps", "29.97", "--output", str(out), user=user)                  # frames -1 and 0 as any others
    assert r.returncode == 0, r.stderr[-2000:]
    assert r.stdout.strip().splitlines()[-1] == str(out)
    assert listing(str(tmp_path)) == dict(before, **{os.path.join("shots", "clip.mp4"): out.stat().st_size})
    mc = bpy.data.movieclips.load(str(out))
    assert mc.frame_duration == 2 and mc.fps == pytest.approx(29.97, abs=0.01)       # not clamped to 29
    refused(scratch, ["render", "--blend", "{d}/" + COMPARED, "--frames", "1..2", "--panel-size", "32x18",
                      "--output", str(out), "--keep-panels"], 1,
            f"qflight render: error: keeping the panels would replace the images in {farm}: move them away or "
            "choose another output", str(tmp_path))


def test_save_replaces_the_named_file_only_and_metrics_dir_gets_files_inside(scratch, tmp_path):
    d, user = scratch
    target = tmp_path / "out" / "baked.blend"
    target.parent.mkdir()
    target.write_bytes(b"an older file")
    (tmp_path / "m").mkdir()
    r = cli("compare", "--blend", str(d / ORBIT), "--save", str(target), "--metrics", str(tmp_path / "m"), user=user)
    assert r.returncode == 0, r.stderr[-2000:]
    assert set(os.listdir(target.parent)) == {"baked.blend"}                 # no .blend1, no temporary
    with bpy.data.libraries.load(str(target)) as (src, _):              # Blender reads it back
        assert "Camera" in src.objects and "Flight Comparison" in src.collections
    assert sorted(os.listdir(tmp_path / "m")) == sorted(
        ["metrics.json", "metrics.csv"] + [f"metrics_{n}.png" for n in files.METRICS_PLOTS])
    # missing folders are made for the output (and only then)
    r = cli("bake", "--blend", str(d / ORBIT), "--save", str(tmp_path / "new" / "deep" / "b.blend"), user=user)
    assert r.returncode == 0 and os.listdir(tmp_path / "new" / "deep") == ["b.blend"]


def test_ctrl_c_during_a_render_leaves_the_old_clip(scratch, tmp_path):
    import signal
    if bpy.app.binary_path:
        pytest.skip("Blender's own binary handles Ctrl-C itself")
    d, user = scratch
    out = tmp_path / "c.mp4"
    out.write_bytes(b"the previous clip")
    env = dict(os.environ, BLENDER_USER_RESOURCES=user)
    p = subprocess.Popen([sys.executable, "-m", "addon.cli", "render", "--blend", str(d / COMPARED), "--frames",
                          "1..400", "--panel-size", "32x18", "--output", str(out)], cwd=ROOT, env=env,
                         stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    seen = []
    for line in p.stderr:                        # progress goes to stderr: interrupt after the first chunk
        seen.append(line)
        if "[2/" in line:
            p.send_signal(signal.SIGINT)
            break
    _, rest = p.communicate(timeout=300)
    err = "".join(seen) + rest
    assert any("[2/" in line for line in seen), "the render printed no progress"
    assert p.returncode == 1 and "Traceback" not in err
    assert err.strip().splitlines()[-1] == "qflight render: error: Comparison render interrupted; no output was replaced"
    assert os.listdir(tmp_path) == ["c.mp4"] and out.read_bytes() == b"the previous clip"

"""The CLI battery, round 2: odd paths and values, repeated options, links, foreign .blend files.

Every case runs ``addon.cli.main`` as a user's command line would (cli_batch.py: many command
lines in one Blender process, each with its own stdout/stderr and a fresh startup file), so
the battery stays fast. A refusal is: exit status non-zero, exactly one line on stderr
(``qflight CMD: error: ...``), no traceback, and nothing new or changed on disk.
"""

import json
import os
import re
import subprocess
import sys

import bpy
import pytest

import addon
from conftest import ROOT

BATCH = os.path.join(ROOT, "tests", "blender", "cli_batch.py")
MARK = "=== qflight cli batch results ==="


def batch(cases, user):
    """Run each argument list of ``cases`` through the CLI in one process; return the results."""
    path = os.path.join(user, "cases.json")
    with open(path, "w") as f:
        json.dump(cases, f)
    env = dict(os.environ, BLENDER_USER_RESOURCES=user)
    cmd = ([bpy.app.binary_path, "-b", "--factory-startup", "--python", BATCH, "--", path] if bpy.app.binary_path
           else [sys.executable, BATCH, path])
    r = subprocess.run(cmd, capture_output=True, text=True, cwd=ROOT, env=env, timeout=600)
    assert MARK in r.stdout, r.stdout[-2000:] + r.stderr[-2000:]
    return json.loads(r.stdout.split(MARK)[1])


def listing(folder):
    """Every entry under ``folder``: a link by where it points, a file by its bytes, a folder by its name."""
    out = {}
    for root, dirs, names in os.walk(folder):
        for n in dirs + names:
            p = os.path.join(root, n)
            if os.path.islink(p):
                out[os.path.relpath(p, folder)] = ("link", os.readlink(p))
            elif os.path.isfile(p):
                with open(p, "rb") as f:
                    out[os.path.relpath(p, folder)] = ("file", hash(f.read()))
            else:
                out[os.path.relpath(p, folder)] = ("folder", None)
    return out


@pytest.fixture(scope="module")
def scratch(tmp_path_factory):
    """orbit.blend (no twins) and compared.blend, built in this process; odd things beside them."""
    from addon.samples.scenes import build_sample
    d = tmp_path_factory.mktemp("cli_odd")
    user = str(tmp_path_factory.mktemp("cli_odd_user"))
    bpy.ops.wm.read_homefile(use_empty=True)
    addon.register()
    try:
        build_sample("orbit", bpy.context.scene)
        bpy.ops.wm.save_as_mainfile(filepath=str(d / "orbit.blend"), copy=True)
        cam = bpy.context.scene.camera
        with bpy.context.temp_override(active_object=cam, object=cam, selected_objects=[cam]):
            bpy.ops.qflight.compare("EXEC_DEFAULT")
        bpy.ops.wm.save_as_mainfile(filepath=str(d / "compared.blend"), copy=True)
        # A file from a newer Blender: this one's, uncompressed, with the header's version one minor up.
        bpy.ops.wm.save_as_mainfile(filepath=str(d / "newer.blend"), copy=True, compress=False)
    finally:
        addon.unregister()
    data = bytearray((d / "newer.blend").read_bytes())
    m = re.match(rb"BLENDER(?:[_-][vV](\d{3})|\d\d-\d\d[vV](\d{4}))", bytes(data[:17]))
    g = 1 if m.group(1) else 2
    data[m.start(g):m.end(g)] = str(int(m.group(g)) + 1).zfill(len(m.group(g))).encode()
    (d / "newer.blend").write_bytes(bytes(data))
    (d / "empty.blend").write_bytes(b"")
    (d / "notes.txt").write_text("the user's notes")
    (d / "fake.mp4").write_text("not a video")
    (d / "none.mp4").write_bytes(b"")
    (d / "dir.blend").mkdir()                            # a folder with a .blend's name
    (d / "shots").mkdir()
    (d / "m_speed.png").mkdir()                          # where --metrics m.json's plot would go
    (d / "demo" / "comparison.mp4").mkdir(parents=True)
    (d / "rep_a" / "index.html").mkdir(parents=True)      # report folders where one of its files is a folder
    (d / "rep_b" / "metrics_trace.png").mkdir(parents=True)
    (d / "rep_c" / "clip.mp4").mkdir(parents=True)
    (d / "clip.mp4").write_bytes(b"\0\0\0\x18ftypisom" + bytes(16))
    (d / "ü dir").mkdir()
    (d / "ü dir" / "or bit.blend").write_bytes((d / "orbit.blend").read_bytes())
    for name, to in (("dangling.blend", "nowhere.blend"), ("dangling.mp4", "nowhere.mp4"),
                     ("dangling.json", "nowhere.json"), ("link.blend", "target.blend"), ("orbit_link.blend", "orbit.blend")):
        os.symlink(d / to, d / name)
    (d / "target.blend").write_bytes(b"the user's older file")
    return d, user


V = "the version"      # placeholder for this Blender's version string
REFUSED = [
    # option given twice (argparse keeps the last silently), also through an abbreviation
    (["bake", "--tolerance", "1", "--tolerance", "2"], 2, "qflight bake: error: --tolerance is given more than once; give it once"),
    (["bake", "--tol", "1", "--tolerance", "1"], 2, "qflight bake: error: --tolerance is given more than once; give it once"),
    (["compare", "--euler-filter", "--euler-filter"], 2, "qflight compare: error: --euler-filter is given more than once; give it once"),
    (["render", "--panel", "euler", "--panel", "squad"], 2, "qflight render: error: --panel is given more than once; give it once"),
    (["compare", "--save", "{d}/a.blend", "--save", "{d}/b.blend"], 2, "qflight compare: error: --save is given more than once; give it once"),
    # empty or blank paths (an unset shell variable) and '-'
    (["bake", "--blend", "{d}/orbit.blend", "--save", ""], 2, "qflight bake: error: --save '': an empty path is no file name"),
    (["bake", "--blend", "  "], 2, "qflight bake: error: --blend '  ': an empty path is no file name"),
    (["compare", "--metrics", ""], 2, "qflight compare: error: --metrics '': an empty path is no file name"),
    (["render", "--output", " "], 2, "qflight render: error: --output ' ': an empty path is no file name"),
    (["render", "--prepare", ""], 2, "qflight render: error: --prepare '': an empty path is no file name"),
    (["report", "--clip", ""], 2, "qflight report: error: --clip '': an empty path is no file name"),
    (["demo", "--out", ""], 2, "qflight demo: error: --out '': an empty path is no file name"),
    (["samples", "build", "orbit", "--output", ""], 2, "qflight samples: error: --output '': an empty path is no file name"),
    (["bake", "--blend", "-"], 2, "qflight bake: error: --blend '-': standard input/output is not supported; give a "
     "file name (./- for a file named '-')"),
    (["report", "--output", "-"], 2, "qflight report: error: --output '-': standard input/output is not supported; "
     "give a file name (./- for a file named '-')"),
    # values of the wrong kind
    (["bake", "--tolerance", "abc"], 2, "qflight bake: error: --tolerance 'abc' is not a number; accepted: numbers from 0 to 10 degrees"),
    (["bake", "--tolerance", "inf"], 2, "qflight bake: error: --tolerance inf is out of range; accepted: numbers from 0 to 10 degrees"),
    (["bake", "--subframes", "2.5"], 2, "qflight bake: error: --subframes '2.5' is not a whole number; accepted: whole "
     "numbers from 1 to 16 samples per frame"),
    (["render", "--frames", "1.5..2"], 2, "qflight render: error: --frames '1.5..2' is not a frame range; accepted: "
     "START..END, e.g. 1..50 or -20..10, frames from -1048574 to 1048574"),
    (["render", "--panel-size", "32x18x4"], 2, "qflight render: error: --panel-size '32x18x4' is not a size; accepted: "
     "WIDTHxHEIGHT, e.g. 480x270, even numbers from 16 to 4096 pixels"),
    (["render", "--panels", ""], 2, "qflight render: error: --panels '': unknown panel ''; accepted: 2 to 4 of "
     "euler,quaternion,slerp,squad"),
    (["render", "--panels", "euler"], 2, "qflight render: error: --panels 'euler': 1 panel(s); accepted: 2 to 4 of "
     "euler,quaternion,slerp,squad"),
    (["compare", "--euler-order", "xyz"], 2, "qflight compare: error: --euler-order 'xyz' is not an Euler order; "
     "accepted: XYZ, XZY, YXZ, YZX, ZXY, ZYX"),
    # contradictory: preparing into the file it reads (also through a link to it)
    (["render", "--blend", "{d}/compared.blend", "--prepare", "{d}/compared.blend"], 2, "qflight render: error: "
     "--prepare {d}/compared.blend: is the --blend file itself; prepare into another file (the farm's copy), so the "
     "original stays as it is"),
    (["render", "--blend", "{d}/orbit_link.blend", "--prepare", "{d}/orbit.blend"], 2, "qflight render: error: "
     "--prepare {d}/orbit.blend: is the --blend file itself; prepare into another file (the farm's copy), so the "
     "original stays as it is"),
    # odd inputs
    (["bake", "--blend", "{d}/dangling.blend"], 1, "qflight bake: error: --blend {d}/dangling.blend: is a dangling link "
     "(to {d}/nowhere.blend)"),
    (["bake", "--blend", "{d}/dir.blend"], 1, "qflight bake: error: --blend {d}/dir.blend: is a folder, not a file"),
    (["bake", "--blend", "{d}/empty.blend"], 1, "qflight bake: error: --blend {d}/empty.blend: is empty (0 bytes), not a .blend file"),
    (["bake", "--blend", "{d}/newer.blend"], 1, "qflight bake: error: --blend {d}/newer.blend: was saved by Blender "
     "{newer}, newer than this Blender {V}: open it with Blender {newer} or later"),
    (["bake", "--blend", "{d}/ü dir/none.blend"], 1, "qflight bake: error: --blend {d}/ü dir/none.blend: no such file"),
    (["report", "--blend", "{d}/compared.blend", "--output", "{d}/rep", "--clip", "{d}/dangling.mp4"], 1,
     "qflight report: error: --clip {d}/dangling.mp4: is a dangling link (to {d}/nowhere.mp4)"),
    (["report", "--blend", "{d}/compared.blend", "--output", "{d}/rep", "--clip", "{d}/fake.mp4"], 1,
     "qflight report: error: --clip {d}/fake.mp4: is not an MP4 video; give the comparison clip that render wrote"),
    (["report", "--blend", "{d}/compared.blend", "--output", "{d}/rep", "--clip", "{d}/none.mp4"], 1,
     "qflight report: error: --clip {d}/none.mp4: is empty; give the comparison clip that render wrote"),
    (["bake", "--blend", "{d}/orbit.blend", "--save", "{d}/new/" + "n" * 250 + ".blend"], 1,
     re.compile(r"qflight bake: error: --save /.*…n*\.blend: the name n+…n+\.blend is 256 bytes long; "
                r"accepted: at most 255")),
    (["bake", "--blend", "{d}/orbit.blend", "--save", "{d}/a\nb.blend"], 1,
     "qflight bake: error: --save '{d}/a\\nb.blend': contains the control character '\\n'; accepted: names "
     "without control characters"),
    (["report", "--blend", "{d}/compared.blend", "--output", "{d}/rep_a"], 1,
     "qflight report: error: --output {d}/rep_a/index.html: is a folder; give a file name inside it"),
    (["report", "--blend", "{d}/compared.blend", "--output", "{d}/rep_b"], 1,
     "qflight report: error: --output {d}/rep_b/metrics_trace.png: is a folder; give a file name inside it"),
    (["report", "--blend", "{d}/compared.blend", "--output", "{d}/rep_c", "--clip", "{d}/clip.mp4"], 1,
     "qflight report: error: --output {d}/rep_c/clip.mp4: is a folder; give a file name inside it"),
    # a comparison twin is not a flight of its own
    (["bake", "--blend", "{d}/compared.blend", "--object", "Camera SQUAD", "--save", "{d}/tw.blend"], 1,
     "qflight bake: error: --object 'Camera SQUAD': is a comparison twin of 'Camera'; give --object 'Camera'"),
    (["render", "--blend", "{d}/compared.blend", "--object", "Camera Euler", "--output", "{d}/tw.mp4"], 1,
     "qflight render: error: --object 'Camera Euler': is a comparison twin of 'Camera'; give --object 'Camera'"),
    # odd outputs: dangling links, full name collisions with folders
    (["bake", "--blend", "{d}/orbit.blend", "--save", "{d}/dangling.blend"], 1, "qflight bake: error: --save "
     "{d}/dangling.blend: is a dangling link (to {d}/nowhere.blend); remove it or give another name"),
    (["render", "--blend", "{d}/compared.blend", "--output", "{d}/dangling.mp4"], 1, "qflight render: error: --output "
     "{d}/dangling.mp4: is a dangling link (to {d}/nowhere.mp4); remove it or give another name"),
    (["compare", "--blend", "{d}/orbit.blend", "--metrics", "{d}/dangling.json"], 1, "qflight compare: error: "
     "--metrics {d}/dangling.json: is a dangling link (to {d}/nowhere.json); remove it or give another name"),
    (["compare", "--blend", "{d}/orbit.blend", "--metrics", "{d}/m.json"], 1, "qflight compare: error: --metrics "
     "{d}/m_speed.png: is a folder; give a file name inside it"),
    (["render", "--blend", "{d}/compared.blend", "--prepare", "{d}/shots"], 1, "qflight render: error: --prepare "
     "{d}/shots: is a folder; give a file name inside it"),
    (["render", "--blend", "{d}/compared.blend", "--prepare", "{d}/p.blend", "--job", "{d}/shots"], 1,
     "qflight render: error: --job {d}/shots: is a folder; give a file name inside it"),
    (["samples", "build", "orbit", "--output", "{d}/dir.blend"], 1, "qflight samples: error: --output {d}/dir.blend: "
     "is a folder; give a file name inside it"),
    (["demo", "--out", "{d}/demo"], 1, "qflight demo: error: --out {d}/demo/comparison.mp4: is a folder; give a file "
     "name inside it"),
    (["demo", "--out", "{d}/notes.txt"], 1, "qflight demo: error: --out {d}/notes.txt: is a file, not a folder"),
] + ([(["compare", "--blend", "{d}/orbit.blend", "--save", "/proc/q/x.blend"], 1,
       "qflight compare: error: --save /proc/q/x.blend: the folder /proc is not writable")] if os.geteuid() == 0 else [])


def test_odd_command_lines_are_refused_in_one_line_and_change_nothing(scratch):
    d, user = scratch
    newer = f"{bpy.app.version[0]}.{bpy.app.version[1] + 1}"
    fill = {"d": d, "newer": newer, "V": bpy.app.version_string}
    before = listing(d)
    results = batch([[a.format(**fill) for a in args] for args, _, _ in REFUSED], user)
    assert all(len(line) <= 200 for r in results for line in r["stderr"].splitlines()), "an error line over 200"
    for (args, status, message), r in zip(REFUSED, results):
        err = [line for line in r["stderr"].splitlines() if line.strip()]
        assert "Traceback" not in r["stderr"] + r["stdout"], (args, r["stderr"][-2000:])
        if isinstance(message, re.Pattern):               # a long path: shortened, the line within 200 characters
            assert r["rc"] == status and len(err) == 1 and message.fullmatch(err[0]) and len(err[0]) <= 200, err
            continue
        assert (r["rc"], err) == (status, [message.format(**fill)]), args
    assert listing(d) == before


def test_unicode_spaced_and_linked_paths_work_and_stdout_shows_final_names_once(scratch):
    """Blender's own echoes are sorted: no temporary file name, each verdict once, warnings on stderr."""
    d, user = scratch
    before = listing(d)
    bake, compare, through, demo = batch([
        ["bake", "--blend", f"{d}/ü dir/or bit.blend", "--save", f"{d}/ü dir/ba ked.blend"],
        ["compare", "--blend", f"{d}/orbit.blend", "--save", f"{d}/cmp.blend"],
        ["bake", "--blend", f"{d}/orbit.blend", "--save", f"{d}/link.blend"],
        ["demo", "--sample", "orbit", "--out", f"{d}/dé mo", "--panel-size", "32x18"]], user)
    for r in (bake, compare, through, demo):
        assert r["rc"] == 0 and "Traceback" not in r["stderr"], r["stderr"][-2000:]
        assert "qflight-tmp" not in r["stdout"] + r["stderr"]
        assert not [line for line in r["stdout"].splitlines() if line.startswith(("Info:", "Error:", "Warning:"))]
    assert bake["stderr"].splitlines()[-1] == f"qflight: saved {d}/ü dir/ba ked.blend"
    assert compare["stderr"].splitlines()[-1] == f"qflight: saved {d}/cmp.blend"
    with bpy.data.libraries.load(str(d / "cmp.blend")) as (src, _):
        assert "Camera" in src.objects
    for r in (compare, demo):
        verdicts = [line.split(":")[0] for line in r["stdout"].splitlines()
                    if line.startswith(("Euler:", "Quaternion:", "SLERP:", "SQUAD:"))]
        assert verdicts == ["Euler", "Quaternion", "SLERP", "SQUAD"]                      # each once
    assert demo["stdout"].splitlines()[-2:] == [f"clip:   {d}/dé mo/comparison.mp4",
                                                f"report: {d}/dé mo/report/index.html"]
    # through the link: the link stays, the file it points to is the new .blend
    assert os.readlink(d / "link.blend") == str(d / "target.blend")
    assert (d / "target.blend").read_bytes()[:4] != b"the "
    with bpy.data.libraries.load(str(d / "target.blend")) as (src, _):
        assert "Camera" in src.objects
    after = listing(d)
    new = {k for k in set(after) - set(before) if not k.startswith("dé mo")}
    assert new == {os.path.join("ü dir", "ba ked.blend"), "cmp.blend"}
    assert {"comparison.mp4", "orbit.blend", "report"} <= set(os.listdir(d / "dé mo"))
    assert {k for k in before if after[k] != before[k]} == {"target.blend"}

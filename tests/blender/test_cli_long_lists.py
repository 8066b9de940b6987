"""Every error line of the CLI within 200 characters however many samples, bones or choices there
are: a long list is cut at whole names with "and N more", N counted here from the list itself
(the sample registry, the parser's choices, the rig the test keys). Each case runs the real CLI,
ends in one line on stderr, exits non-zero and leaves the disk as it was."""

import hashlib
import os

import bpy
import pytest

from addon.cli import arguments
from addon.samples.flights import SAMPLES
from conftest import run_cli

LINE = 200


def error_line(r, status):
    """The one error line of a refused run (with the wheel, stderr holds nothing else)."""
    lines = [line for line in r.stderr.splitlines() if line.strip()]
    assert r.returncode == status, r.stderr[-2000:]
    assert "Traceback" not in r.stderr + r.stdout, r.stderr[-2000:]
    assert lines and lines[-1].startswith("qflight"), lines[-3:]
    if not bpy.app.binary_path:
        assert len(lines) == 1, lines
    assert len(lines[-1]) <= LINE, (len(lines[-1]), lines[-1])
    return lines[-1]


def shown_and_more(listed, names):
    """``(names shown, N of "and N more")`` of the list part of a line; the shown ones are the first of
    ``names``, in order, and whole."""
    names = [str(n) for n in names]
    for k in range(len(names), 0, -1):
        head = ", ".join(names[:k])
        if k == len(names) and listed == head:
            return names, 0
        if listed == f"{head} and {len(names) - k} more":
            return names[:k], len(names) - k
    raise AssertionError(f"not a cut of the list at a whole name: {listed!r}")


def accepted_part(line):
    assert "; accepted: " in line, line
    return line.rsplit("; accepted: ", 1)[1]


def test_a_bad_sample_name_names_it_and_what_is_accepted(tmp_path):
    r = run_cli(["samples", "build", "zeppelin_loop", "--output", str(tmp_path / "z.blend")], tmp_path / "user")
    line = error_line(r, 2)
    assert line.startswith("qflight samples: error: 'zeppelin_loop' is not a sample; accepted: "), line
    shown, more = shown_and_more(accepted_part(line), SAMPLES)
    assert len(shown) >= 3 and len(shown) + more == len(SAMPLES)
    assert not (tmp_path / "z.blend").exists()


def test_a_long_bad_sample_name_cuts_the_list_with_and_n_more(tmp_path):
    bad = "zeppelin_loop_" * 30
    r = run_cli(["samples", "build", bad, "--output", str(tmp_path / "z.blend")], tmp_path / "user")
    line = error_line(r, 2)
    assert line.startswith("qflight samples: error: 'zeppelin_loop_zeppelin"), line     # the value, cut
    assert "is not a sample; accepted: " in line
    shown, more = shown_and_more(accepted_part(line), SAMPLES)
    assert shown and more >= 1 and line.endswith(f" and {len(SAMPLES) - len(shown)} more")
    assert not (tmp_path / "z.blend").exists()


def _choice_arguments():
    """``(words before, option or None, choices)`` of every argument with choices, of every command."""
    p = arguments.parser()
    sub = next(a for a in p._actions if a.dest == "command")
    out = [([], None, list(sub.choices))]
    for name, sp in sub.choices.items():
        before = [name]
        for a in sp._actions:
            if a.choices is not None:
                out.append((before, a.option_strings[0] if a.option_strings else None, list(a.choices)))
                if not a.option_strings:
                    before = before + [next(iter(a.choices))]
    return out


CHOICES = _choice_arguments()


@pytest.mark.parametrize("before, option, choices", CHOICES,
                         ids=[" ".join(b + [o or "POSITIONAL"]) or "command" for b, o, _ in CHOICES])
@pytest.mark.parametrize("bad", ["zeppelin_loop", "z" * 500, "it's \"quoted\", and 3 more"])
def test_every_invalid_choice_is_one_line_within_200(tmp_path, before, option, choices, bad):
    r = run_cli(before + ([option] if option else []) + [bad], tmp_path / "user")
    line = error_line(r, 2)
    assert " is not a" in line, line
    if option:
        assert f": error: {option} " in line, line
    shown, more = shown_and_more(accepted_part(line), choices)
    assert len(shown) + more == len(choices)
    assert os.listdir(tmp_path) in ([], ["user"])


def test_thousands_of_words_not_understood(tmp_path):
    words = [f"--unknown-option-{i}" for i in range(2000)]
    line = error_line(run_cli(["bake", *words], tmp_path / "user"), 2)
    shown, more = shown_and_more(line.split("unrecognized arguments: ", 1)[1], words)
    assert more == len(words) - len(shown) and more > 1000


def _many_bones(path, count=150):
    """An armature with ``count`` keyed bones of long names and one bone nothing keys, saved as ``path``."""
    data = bpy.data.armatures.new("ManyData")
    obj = bpy.data.objects.new("Many", data)
    bpy.context.scene.collection.objects.link(obj)
    bpy.context.view_layer.objects.active = obj
    bpy.ops.object.mode_set(mode="EDIT")
    names = [f"finger_segment_with_a_long_name.{i:03d}" for i in range(count)]
    for i, n in enumerate(names + ["Idle"]):
        b = data.edit_bones.new(n)
        b.head, b.tail = (i * 0.1, 0, 0), (i * 0.1, 0, 1)
    bpy.ops.object.mode_set(mode="POSE")
    for n in names:
        pb = obj.pose.bones[n]
        pb.rotation_mode = "QUATERNION"
        for f, w in ((1, 1.0), (20, 0.7)):
            pb.rotation_quaternion = (w, (1 - w * w) ** 0.5, 0, 0)
            pb.keyframe_insert("rotation_quaternion", frame=f)
    bpy.ops.object.mode_set(mode="OBJECT")
    bpy.ops.wm.save_as_mainfile(filepath=str(path))
    from addon.blender.animation.bone_target import animated_bones
    return animated_bones(obj)


def _digest(folder):
    return {n: hashlib.sha256((folder / n).read_bytes()).hexdigest() for n in sorted(os.listdir(folder))
            if (folder / n).is_file()}


@pytest.mark.parametrize("args, head", [
    (["bake", "--object", "Many"], "qflight bake: error: --object 'Many': is an armature; bake its bones with "
                                   "--bone NAME (animated: "),
    (["bake", "--object", "Many", "--bone", "Idle"], "qflight bake: error: --bone 'Idle': 'Many' keys no "
                                                     "rotation or location of it (animated: "),
    (["compare", "--object", "Many"], "qflight compare: error: --object 'Many': is an armature; compare its "
                                      "bones with --bone NAME (animated: "),
], ids=["armature without --bone", "a bone nothing keys", "compare"])
def test_the_animated_bones_of_a_big_rig_are_cut_with_and_n_more(tmp_path, args, head):
    d = tmp_path / "files"
    d.mkdir()
    animated = _many_bones(d / "many.blend")
    assert len(animated) == 150
    before = _digest(d)
    line = error_line(run_cli([*args, "--blend", str(d / "many.blend"), "--save", str(d / "out.blend")],
                              tmp_path / "user"), 1)
    assert line.startswith(head) and line.endswith(")"), line
    shown, more = shown_and_more(line[len(head):-1], animated)
    assert shown and more == 150 - len(shown)
    assert _digest(d) == before                      # nothing saved, nothing changed

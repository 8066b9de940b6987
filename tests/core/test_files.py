"""addon.files: outputs checked up front, written atomically, nothing else touched."""

import os
import stat

import pytest

from addon import files


def listing(folder):
    """Every path under ``folder`` (relative), to see that nothing new appeared."""
    out = set()
    for root, dirs, names in os.walk(folder):
        for n in dirs + names:
            out.add(os.path.relpath(os.path.join(root, n), folder))
    return out


@pytest.fixture
def unwritable(tmp_path):
    """A folder no file can be made in (root ignores permissions, so /proc then)."""
    if os.geteuid() == 0:
        yield "/proc"
        return
    d = tmp_path / "ro"
    d.mkdir()
    d.chmod(0o555)
    yield str(d)
    d.chmod(0o755)


def test_atomic_write_replaces_only_at_the_end(tmp_path):
    target = tmp_path / "m.json"
    target.write_text("old")
    with files.atomic_open(str(target)) as f:
        f.write("new")
        f.flush()
        assert target.read_text() == "old"               # still the old file while writing
        assert len(listing(tmp_path)) == 2               # the old file and one temporary
    assert target.read_text() == "new"
    assert listing(tmp_path) == {"m.json"}


def test_a_failed_writer_leaves_the_old_file_and_no_temporary(tmp_path):
    target = tmp_path / "clip.mp4"
    target.write_bytes(b"old clip")
    with pytest.raises(RuntimeError, match="encoder died"):
        with files.atomic_path(str(target)) as tmp:
            assert tmp.endswith(".mp4") and os.path.dirname(tmp) == str(tmp_path)
            with open(tmp, "wb") as f:
                f.write(b"half a cl")
            raise RuntimeError("encoder died")
    assert target.read_bytes() == b"old clip"
    assert listing(tmp_path) == {"clip.mp4"}


def test_a_writer_that_writes_nothing_is_an_error_and_changes_nothing(tmp_path):
    target = tmp_path / "plot.png"
    with pytest.raises(OSError, match="nothing was written"):
        with files.atomic_path(str(target)):
            pass
    assert listing(tmp_path) == set()


def test_a_folder_is_never_replaced(tmp_path):
    shots = tmp_path / "shots"
    shots.mkdir()
    (shots / "take1.blend").write_bytes(b"BLENDER")
    with pytest.raises(ValueError, match="is a folder"):
        with files.atomic_path(str(shots)) as tmp:
            open(tmp, "w").write("x")
    assert listing(tmp_path) == {"shots", os.path.join("shots", "take1.blend")}


def test_new_files_get_the_usual_mode_and_replaced_files_keep_theirs(tmp_path):
    mask = os.umask(0o022)
    try:
        files.write_text(str(tmp_path / "new.csv"), "a,b\n")
    finally:
        os.umask(mask)
    assert stat.S_IMODE(os.stat(tmp_path / "new.csv").st_mode) == 0o644
    old = tmp_path / "old.csv"
    old.write_text("x")
    old.chmod(0o640)
    files.write_text(str(old), "y")
    assert stat.S_IMODE(os.stat(old).st_mode) == 0o640 and old.read_text() == "y"


def test_copy_file_is_atomic_and_exact(tmp_path):
    src = tmp_path / "a.bin"
    src.write_bytes(bytes(range(256)) * 100)
    files.copy_file(str(src), str(tmp_path / "sub" / "b.bin"))
    assert (tmp_path / "sub" / "b.bin").read_bytes() == src.read_bytes()
    assert listing(tmp_path) == {"a.bin", "sub", os.path.join("sub", "b.bin")}


@pytest.mark.parametrize("case", ["folder", "parent_is_file", "suffix", "empty", "not_a_folder"])
def test_check_output_refuses_with_one_line(tmp_path, case):
    (tmp_path / "shots").mkdir()
    (tmp_path / "notes.txt").write_text("x")
    path, kw, why = {
        "folder": (tmp_path / "shots", {"suffixes": (".blend",)}, "is a folder; give a file name inside it"),
        "parent_is_file": (tmp_path / "notes.txt" / "a" / "x.blend", {}, "notes.txt is a file"),
        "suffix": (tmp_path / "x.txt", {"suffixes": (".blend",)}, "must end in .blend"),
        "empty": ("  ", {}, "an empty path is no file name"),
        "not_a_folder": (tmp_path / "notes.txt", {"folder": True}, "is a file, not a folder"),
    }[case]
    before = listing(tmp_path)
    with pytest.raises(ValueError) as err:
        files.check_output(str(path), "--save", **kw)
    msg = str(err.value)
    assert "\n" not in msg and msg.startswith("--save") and why in msg
    assert listing(tmp_path) == before


def test_check_output_refuses_an_unwritable_place(tmp_path, unwritable):
    with pytest.raises(ValueError, match=f"the folder {unwritable} is not writable"):
        files.check_output(os.path.join(unwritable, "x", "a.blend"), "--save")
    if os.geteuid() != 0:
        ro = tmp_path / "ro.json"
        ro.write_text("{}")
        ro.chmod(0o444)
        with pytest.raises(ValueError, match="the file is read-only"):
            files.check_output(str(ro), "--metrics")


def test_missing_folders_are_accepted_and_made_only_when_asked(tmp_path):
    target = tmp_path / "a" / "b" / "x.blend"
    assert files.check_output(str(target), "--save", (".blend",)) == str(target)
    assert listing(tmp_path) == set()                          # checking creates nothing
    assert files.missing_folders(str(target)) == [str(tmp_path / "a"), str(tmp_path / "a" / "b")]
    (tmp_path / "keep").mkdir()
    with pytest.raises(KeyError):
        with files.Folders() as made:
            made.make_parent(str(target))
            made.make_parent(str(tmp_path / "keep" / "new" / "y.json"))
            assert os.path.isdir(tmp_path / "a" / "b") and os.path.isdir(tmp_path / "keep" / "new")
            raise KeyError("the command failed")
    assert listing(tmp_path) == {"keep"}                       # what it made is gone, the rest stays
    with files.Folders() as made:                              # success keeps them
        made.make_parent(str(target))
    assert os.path.isdir(tmp_path / "a" / "b")


def test_folders_keeps_a_made_folder_that_something_else_filled(tmp_path):
    with pytest.raises(KeyError):
        with files.Folders() as made:
            made.make(str(tmp_path / "out"))
            (tmp_path / "out" / "user.txt").write_text("mine")
            raise KeyError
    assert listing(tmp_path) == {"out", os.path.join("out", "user.txt")}


def test_check_input(tmp_path):
    (tmp_path / "d").mkdir()
    for path, why in ((tmp_path / "none.blend", "no such file"), (tmp_path / "d", "is a folder, not a file")):
        with pytest.raises(ValueError, match=f"--blend {path}: {why}"):
            files.check_input(str(path), "--blend")
    if os.geteuid() != 0:
        secret = tmp_path / "s.blend"
        secret.write_bytes(b"BLENDER")
        secret.chmod(0)
        with pytest.raises(ValueError, match="cannot be read"):
            files.check_input(str(secret), "--blend")


def test_metrics_outputs_file_or_folder(tmp_path):
    base = str(tmp_path / "m")
    assert files.metrics_outputs(base + ".json") == [base + ".json", base + ".csv"] + [
        f"{base}_{name}.png" for name in files.METRICS_PLOTS]
    assert {"speed", "trace"} <= set(files.METRICS_PLOTS)
    (tmp_path / "dir").mkdir()
    inside = str(tmp_path / "dir" / "metrics")
    assert files.metrics_outputs(str(tmp_path / "dir"), plots=False) == [inside + ".json", inside + ".csv"]
    assert files.metrics_outputs(str(tmp_path / "new") + os.sep)[0] == str(tmp_path / "new" / "metrics.json")
    (tmp_path / "m.csv").mkdir()                                   # a derived file would replace a folder
    with pytest.raises(ValueError, match="m.csv: is a folder"):
        files.metrics_outputs(base + ".json", "--metrics")
    with pytest.raises(ValueError, match="must end in .json"):
        files.metrics_outputs(base + ".txt", "--metrics")


def test_links_and_blend_relative_paths(tmp_path):
    os.symlink(tmp_path / "nowhere.json", tmp_path / "dangling.json")
    with pytest.raises(ValueError, match=r"dangling.json: is a dangling link \(to .*nowhere.json\); remove it"):
        files.check_output(str(tmp_path / "dangling.json"), "out", (".json",))
    with pytest.raises(ValueError, match=r"dangling.json: is a dangling link \(to .*nowhere.json\)$"):
        files.check_input(str(tmp_path / "dangling.json"), "in")
    (tmp_path / "real.json").write_text("old")
    os.symlink(tmp_path / "real.json", tmp_path / "link.json")
    assert files.check_output(str(tmp_path / "link.json"), "out") == str(tmp_path / "real.json")
    files.write_text(str(tmp_path / "link.json"), "new")                 # through the link
    assert os.path.islink(tmp_path / "link.json") and (tmp_path / "real.json").read_text() == "new"
    assert listing(tmp_path) == {"dangling.json", "real.json", "link.json"}
    with pytest.raises(ValueError, match="'//c.mp4': '//' means the .blend file's folder, and this file is not saved"):
        files.blend_relative("//c.mp4", "", "Output")
    assert files.blend_relative("//c.mp4", "/a/b/f.blend") == "/a/b/c.mp4"
    assert files.blend_relative("/x/c.mp4", "") == "/x/c.mp4"


def test_names_the_file_system_cannot_hold_are_refused_up_front(tmp_path):
    with pytest.raises(ValueError, match=r"the name n+…n+\.json is 256 bytes long; accepted: at most 255$"):
        files.check_output(str(tmp_path / ("n" * 251 + ".json")), "out")
    with pytest.raises(ValueError, match="is 258 bytes long; accepted: at most 255"):
        files.check_output(str(tmp_path / ("ü" * 129) / "x.json"), "out")             # bytes, not characters
    with pytest.raises(ValueError, match=r"the path is \d+ bytes long; accepted: at most 4095$"):
        files.check_output(str(tmp_path / "/".join(["d" * 200] * 21) / "x.json"), "out")
    assert files.check_output(str(tmp_path / ("n" * 250 + ".json")), "out")          # 255 is fine
    assert listing(tmp_path) == set()


def test_control_characters_are_refused_so_every_message_stays_one_line(tmp_path):
    for name in ("a\nb.json", "a\tb.json", "a\x1bb.json"):
        with pytest.raises(ValueError, match=r"contains the control character .*; accepted: names without control") as e:
            files.check_output(str(tmp_path / name), "out")
        assert "\n" not in str(e.value)
    assert listing(tmp_path) == set()

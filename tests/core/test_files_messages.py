"""addon.files: an output named like a file that is a folder is refused, and every refusal is one short line."""

import os
import shutil
import tempfile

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
def short_tmp():
    """A folder with a short path (/tmp/qf-XXXX): messages about it are never cut."""
    d = tempfile.mkdtemp(prefix="qf-", dir="/tmp")
    yield d
    shutil.rmtree(d)


def test_an_existing_folder_named_like_a_file_is_refused_not_written_into(short_tmp, tmp_path):
    os.mkdir(os.path.join(short_tmp, "tables.json"))
    with pytest.raises(ValueError) as err:
        files.metrics_outputs(os.path.join(short_tmp, "tables.json"), "--metrics")
    assert str(err.value) == (f"--metrics {short_tmp}/tables.json: is a folder, not a .json file; accepted: "
                              "NAME.json, or this folder written with a final / (metrics.json goes inside)")
    assert listing(short_tmp) == {"tables.json"}
    (tmp_path / "tables.json").mkdir()
    # written as a folder, it is one; a folder without a file's extension still gets metrics.* inside
    inside = files.metrics_outputs(str(tmp_path / "tables.json") + "/")[0]
    assert inside == str(tmp_path / "tables.json" / "metrics.json")
    (tmp_path / "tables").mkdir()
    assert files.metrics_outputs(str(tmp_path / "tables"))[0] == str(tmp_path / "tables" / "metrics.json")
    for ext in (".mp4", ".blend", ".yaml", ".csv", ".png", ".html", ".JSON"):
        (tmp_path / f"out{ext}").mkdir()
        with pytest.raises(ValueError, match=rf"^--output .*out{ext}: is a folder named like a {ext.lower()} file; "
                                             "accepted: a folder name without a file extension, or this one written "
                                             "with a final /$"):
            files.check_output(str(tmp_path / f"out{ext}"), "--output", folder=True)
        assert files.check_output(str(tmp_path / f"out{ext}") + "/", "--output", folder=True)
        with pytest.raises(ValueError, match="is a folder; give a file name inside it"):
            files.check_output(str(tmp_path / f"out{ext}"), "--save", (ext.lower(),))
    assert files.check_output(str(tmp_path / "tables"), "--output", folder=True) == str(tmp_path / "tables")


def test_a_file_output_written_as_a_folder_is_refused(tmp_path):
    with pytest.raises(ValueError, match=r"^--save .*new/: ends in a slash, so it names a folder; give a file name"):
        files.check_output(str(tmp_path / "new") + "/", "--save")
    assert listing(tmp_path) == set()


def _long_place(tmp_path):
    """A deep folder whose path is about 1000 characters (each name well under 255 bytes)."""
    deep = tmp_path.joinpath(*[f"{i}-" + "a very long folder name " * 8 for i in range(5)])
    deep.mkdir(parents=True)
    return deep


def _refusals(tmp_path, deep):
    """(what is run, the file name the user must still read in the message) for every refusal of files.py."""
    (deep / "shots").mkdir()
    (deep / "notes.txt").write_text("x")
    (deep / "tables.json").mkdir()
    (deep / "report.html").mkdir()
    (deep / "fifo").mkdir()
    os.symlink(deep / "nowhere-at-all.json", deep / "dangling.json")
    far = deep / ("n" * 200)
    cases = [
        (lambda: files.check_output(str(deep / "shots"), "--save", (".blend",)), "shots"),
        (lambda: files.check_output(str(deep / "notes.txt" / "a" / "x.blend"), "--save"), "x.blend"),
        (lambda: files.check_output(str(deep / "clip.avi"), "--output", (".mp4",)), "clip.avi"),
        (lambda: files.check_output(str(deep / "dangling.json"), "--metrics"), "dangling.json"),
        (lambda: files.check_output(str(deep / "notes.txt"), "--output", folder=True), "notes.txt"),
        (lambda: files.check_output(str(deep / "report.html"), "--output", folder=True), "report.html"),
        (lambda: files.check_output(str(deep / "new") + "/", "--save"), "new/"),
        (lambda: files.check_output(str(deep / "a\nb.json"), "--metrics"), "b.json"),
        (lambda: files.check_output(str(deep / ("n" * 300 + ".json")), "--metrics"), ".json"),
        (lambda: files.check_output(str(far.joinpath(*["d" * 200] * 20, "x.json")), "--metrics"), "x.json"),
        (lambda: files.check_output("/proc/" + "p" * 200 + "/x.blend", "--save"), "x.blend"),
        (lambda: files.check_input(str(deep / "none.blend"), "--blend"), "none.blend"),
        (lambda: files.check_input(str(deep / "shots"), "--blend"), "shots"),
        (lambda: files.check_input(str(deep / "dangling.json"), "--clip"), "dangling.json"),
        (lambda: files.metrics_outputs(str(deep / "tables.json"), "--metrics"), "tables.json"),
        (lambda: files.blend_relative("//" + "c" * 300 + ".mp4", "", "Output"), ".mp4"),
    ]
    if os.geteuid() != 0:
        (deep / "ro.json").write_text("{}")
        (deep / "ro.json").chmod(0o444)
        cases.append((lambda: files.check_output(str(deep / "ro.json"), "--metrics"), "ro.json"))
    return cases


def test_every_refusal_stays_one_short_line_even_with_long_paths(tmp_path):
    deep = _long_place(tmp_path)
    assert len(str(deep)) > 900
    for run, name in _refusals(tmp_path, deep):
        with pytest.raises(ValueError) as err:
            run()
        msg = str(err.value)
        cli_line = f"qflight compare: error: {msg}"
        assert "\n" not in msg and len(msg) <= files.LIMIT and len(cli_line) <= 200, msg
        assert msg.startswith(("--", "Output")) and name in msg and "…" in msg, msg
    for writer, why in ((lambda: files.atomic_path(str(deep / "shots")).__enter__(), "is a folder; not replacing"),):
        with pytest.raises(ValueError, match=why) as err:
            writer()
        assert len(str(err.value)) <= files.LIMIT and str(err.value).endswith("not replacing it with a file")
    with pytest.raises(OSError, match="^nothing was written to /tmp/.*….*/plot.png$") as err:
        with files.atomic_path(str(deep / "plot.png")):
            pass
    assert len(str(err.value)) <= files.LIMIT


def test_short_paths_are_never_cut(short_tmp):
    open(os.path.join(short_tmp, "notes.txt"), "w").close()
    with pytest.raises(ValueError) as err:
        files.check_output(os.path.join(short_tmp, "notes.txt", "x.blend"), "--save")
    assert str(err.value) == (f"--save {short_tmp}/notes.txt/x.blend: cannot make the file's folder, "
                              f"{short_tmp}/notes.txt is a file")


def test_the_longest_path_is_cut_first_so_the_other_stays_whole(tmp_path):
    deep = _long_place(tmp_path)
    os.symlink("/tmp/nowhere.json", deep / "dangling.json")
    with pytest.raises(ValueError) as err:
        files.check_output(str(deep / "dangling.json"), "File Path")
    msg = str(err.value)
    assert msg.endswith("/dangling.json: is a dangling link (to /tmp/nowhere.json); remove it or give another name")
    assert msg.startswith(f"File Path {str(tmp_path)[:10]}") and len(msg) == files.LIMIT

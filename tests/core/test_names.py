"""addon.names: an unknown name answered in one short sentence, with the likely ones."""

import string

from hypothesis import given, strategies as st

from addon.names import shorten, shorten_path, suggestions, unknown_name

SCENE = ["Camera", "Cube", "Light", "Empty", "Plane", "Suzanne", "Sun", "Cone", "Torus", "Cylinder",
         "Text", "Armature", "Camera.001"]


def test_a_different_letter_case_comes_first():
    assert unknown_name("object", "--object", "camera", SCENE) == (
        "--object 'camera': no such object; did you mean 'Camera' or 'Camera.001'? (11 other objects)")


def test_a_misspelling_gets_the_closest_names():
    assert unknown_name("object", "--object", "Cmaera", SCENE).startswith(
        "--object 'Cmaera': no such object; did you mean 'Camera'")
    assert unknown_name("object", "--object", "Cube.002", ["Cube", "Cube.001", "Sphere"]) == (
        "--object 'Cube.002': no such object; did you mean 'Cube.001' or 'Cube'? (1 other object)")


def test_at_most_three_suggestions_and_never_the_whole_list():
    many = [f"Bone.{i:03d}" for i in range(40)]
    text = unknown_name("bone", "--bone", "bone.007", many)
    assert text.startswith("--bone 'bone.007': no such bone; did you mean 'Bone.007'")
    assert text.count("'Bone.") == 3 and text.endswith("? (37 other bones)")


def test_nothing_alike_or_nothing_at_all():
    assert unknown_name("object", "--object", "zzz", SCENE) == (
        "--object 'zzz': no such object; none of the 13 objects has a similar name")
    assert unknown_name("object", "--object", "Cam", []) == "--object 'Cam': no such object; there are no objects"
    assert unknown_name("object", "--object", "Cam", ["Cam"]).endswith("there are no objects")   # not itself
    assert unknown_name("bone", "--bone", "hand.l", ["hand.L"]) == (
        "--bone 'hand.l': no such bone; did you mean 'hand.L'?")


def test_odd_names_stay_on_one_line():
    text = unknown_name("object", "--object", "a\nb", ["a b"])
    assert "\n" not in text and text.startswith("--object 'a\\nb': no such object")


def test_long_names_keep_the_sentence_within_the_limit():
    longest = ["x" * 62 + str(i) for i in range(9)]                       # Blender names: up to 63 bytes
    text = unknown_name("object", "--object", "x" * 63, longest)
    assert len(text) <= 200 and "did you mean 'xxxx" in text and "other objects)" in text
    text = unknown_name("object", "--object", "x" * 63, longest, limit=120)
    assert len(text) <= 120 and "no such object" in text


@given(st.text(string.printable + "äß…", max_size=80),
       st.lists(st.text(string.ascii_letters + ".", min_size=1, max_size=63), max_size=30),
       st.integers(40, 300))
def test_never_longer_than_the_limit(name, pool, limit):
    text = unknown_name("object", "--object", name, pool, limit=limit)
    assert len(text) <= limit and "\n" not in text


def test_suggestions_order():
    assert suggestions("cube", ["Cube", "CUBE", "cubes", "Cone"]) == ["Cube", "CUBE", "cubes"]


def test_shorten_keeps_both_ends_and_the_file_name():
    assert shorten("abcdefghij", 10) == "abcdefghij"
    cut = shorten("abcdefghijklmnopqrstuvwxyz", 11)
    assert len(cut) == 11 and cut.startswith("abcd") and cut.endswith("uvwxyz") and "…" in cut
    long = "/home/me/" + "/".join(["folder"] * 40) + "/clip.mp4"
    cut = shorten_path(long, 60)
    assert len(cut) == 60 and cut.startswith("/home/me/fold") and cut.endswith("/folder/clip.mp4") and "…" in cut
    folder = shorten_path("/a/" + "b" * 100 + "/", 30)
    assert folder.endswith("bbb/") and len(folder) == 30

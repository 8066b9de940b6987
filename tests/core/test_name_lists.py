"""A list of names in a message: whole names, as many as fit, then "and N more" (addon.names.cut_list),
and every usage error of the CLI's parser one line within 200 characters, whatever the lists."""

import contextlib
import io
import re
import string

import pytest
from hypothesis import given, strategies as st

from addon.cli import arguments, errors
from addon.names import cut_list, names_line, not_accepted

NAME = st.text(string.ascii_letters + string.digits + "_.,' \"-…ä", max_size=80)


def parts(text, names, sep=", "):
    """How many whole names of ``names`` ``text`` shows and the N of its "and N more" (0: all shown),
    read by trying each cut; None where the text is none of them."""
    items = [str(n) for n in names]
    if text == sep.join(items):
        return len(items), 0
    for k in range(1, len(items)):
        if text == sep.join(items[:k]) + f" and {len(items) - k} more":
            return k, len(items) - k
    return None


def test_a_short_list_is_shown_whole():
    assert cut_list(["SLERP", "SQUAD"], 40) == "SLERP, SQUAD"
    assert cut_list([], 40) == ""
    assert cut_list(["a", "b", "c", "d"], 10) == "a, b, c, d"              # exactly the width


def test_a_long_list_is_cut_at_a_whole_name_with_the_count_of_the_rest():
    names = ["gimbal_dive", "barrel_roll", "flythrough", "orbit", "recorded_camera"]
    assert cut_list(names, 40) == "gimbal_dive, barrel_roll and 3 more"
    assert cut_list(names, 34) == "gimbal_dive and 4 more"
    assert cut_list(["abcdefgh", "de"], 10) == "2 names"              # not even one fits beside "and 1 more"
    assert cut_list(["x" * 300], 50, kind="bone") == "1 bone"          # never a name cut in the middle


@pytest.mark.parametrize("count", [100, 5000, 20000])
def test_thousands_of_names(count):
    names = [f"Bone.{i:05d}" for i in range(count)]
    text = cut_list(names, 174)
    shown, more = parts(text, names)
    assert len(text) <= 174 and more == count - shown and shown >= 10
    assert len(", ".join(names[:shown + 1]) + f" and {more - 1} more") > 174       # no room for one more


def test_very_long_names_and_quotes():
    names = ["'quoted'", 'say "hi"', "a, b and 3 more", "y" * 1000, "z"]
    text = cut_list(names, 60)
    assert text == "'quoted', say \"hi\", a, b and 3 more and 2 more" and len(text) <= 60
    assert parts(text, names) == (3, 2)
    assert cut_list(["y" * 1000] * 3000, 174, kind="sample") == "3000 samples"


@given(st.lists(NAME, max_size=60), st.integers(0, 400))
def test_cut_at_whole_names_with_the_right_count_and_never_too_long(names, width):
    text = cut_list(names, width)
    assert len(text) <= width
    got = parts(text, names)
    if got is None:                                 # not even one name fits: the count, or nothing for a tiny width
        assert names and (text == f"{len(names)} name{'s' if len(names) != 1 else ''}" or width < 10)
        assert len(str(names[0])) + len(f" and {len(names) - 1} more") > width or len(names) == 1
        return
    shown, more = got
    assert shown + more == len(names)
    if more:                                        # cut no earlier than it had to be
        longer = ", ".join(names[:shown + 1]) + (f" and {more - 1} more" if more > 1 else "")
        assert len(longer) > width


@given(NAME, st.lists(NAME, max_size=200), st.text(max_size=300), st.integers(60, 400))
def test_a_line_of_names_stays_within_its_limit(value, names, head, limit):
    assert len(names_line(head, names, ")", limit=limit)) <= limit
    text = not_accepted(value, "sample", names, "--sample", limit)
    assert len(text) <= limit
    if limit >= 120:                                # a CLI message has 174: the value cut, the sentence kept
        assert text.startswith("--sample ") and "is not a sample; accepted: " in text


def test_the_value_given_and_what_it_is_not():
    assert not_accepted("LERP", "method", ["SLERP", "SQUAD"], "--method") == (
        "--method 'LERP' is not a method; accepted: SLERP, SQUAD")
    assert not_accepted("x", "Euler order", ["XYZ"]) == "'x' is not an Euler order; accepted: XYZ"
    text = not_accepted("q" * 5000, "bone", [f"b{i}" for i in range(3000)], limit=174)
    assert len(text) <= 174 and text.startswith("'qqq") and "…" in text and re.search(r" and \d+ more$", text)


# The parser: every choice of every command refused in one line within 200 characters.

def _choices():
    """``(parser, words before, action)`` of every argument with choices, the command itself first."""
    p = arguments.parser()
    sub = next(a for a in p._actions if a.dest == "command")
    yield p, [], sub
    for name, sp in sub.choices.items():
        before = [name]
        for a in sp._actions:
            if a.choices is not None:
                yield sp, before, a
                if not a.option_strings:                     # the next positional comes after a valid one
                    before = before + [next(iter(a.choices))]


CHOICES = list(_choices())


def refuse(argv):
    err = io.StringIO()
    with contextlib.redirect_stderr(err), pytest.raises(SystemExit) as exc:
        arguments.parser().parse_args(arguments.join_signed(argv))
    assert exc.value.code == 2
    return err.getvalue()


def test_every_choice_is_covered():
    assert {a.dest for _, _, a in CHOICES} >= {"command", "action", "name", "method", "timing", "euler_order",
                                               "engine", "panel", "sample"}
    assert set(errors.COMMANDS) == set(next(a for a in arguments.parser()._actions if a.dest == "command").choices)


@pytest.mark.parametrize("parser, before, action", CHOICES, ids=[f"{p.prog} {a.dest}" for p, _, a in CHOICES])
@given(value=st.text(string.printable + "äß…", max_size=400).filter(lambda v: not v.startswith("-")))
def test_an_invalid_choice_is_one_line_within_200(parser, before, action, value):
    if value in action.choices:
        return
    argv = before + ([action.option_strings[0]] if action.option_strings else []) + [value]
    err = refuse(argv)
    assert err.endswith("\n") and err.count("\n") == 1 and len(err) - 1 <= errors.LINE, err
    assert f"{parser.prog}: error: " in err and " accepted: " in err
    shown, more = parts(err.rstrip("\n").rsplit("; accepted: ", 1)[1], list(action.choices))
    assert shown + more == len(action.choices)


def test_the_words_not_understood_are_counted():
    words = [f"--foo{i}" for i in range(3000)]
    err = refuse(["bake"] + words).rstrip("\n")
    shown, more = parts(err.split("unrecognized arguments: ", 1)[1], words)
    assert len(err) <= errors.LINE and more == 3000 - shown and shown >= 5


@pytest.mark.parametrize("argv", [["bake", "--tolerance", "x" * 5000], ["render", "--panels", "euler," * 2000],
                                  ["render", "--frames", "1" * 3000], ["render", "--panel-size", "9" * 3000 + "x2"],
                                  ["bake", "--subframes", "9" * 4000], ["bake", "--save", " " * 3000],
                                  ["render", "--p", "1"]])
def test_any_usage_error_is_one_line_within_200(argv):
    err = refuse(argv)
    assert err.count("\n") == 1 and len(err) - 1 <= errors.LINE, err

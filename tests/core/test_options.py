"""addon.options: accepted ranges, refusals that name the setting, the value and the range."""

import math

import pytest
from hypothesis import given, strategies as st

from addon import options
from addon.options import FRAME, PANEL_SIZE, TOLERANCE, Range


def test_limits_are_accepted_and_just_outside_is_refused():
    r = Range("Tolerance", float, 0.0, 10.0, 0.0, "degrees")
    assert r.check(0.0) == 0.0 and r.check(10.0) == 10.0 and r.check(3) == 3.0
    for bad in (-1e-9, 10.000001, math.nan, math.inf, -math.inf, 1e9):
        with pytest.raises(ValueError) as err:
            r.check(bad, "--tolerance")
        assert str(err.value) == f"--tolerance {bad:g} is out of range; accepted: numbers from 0 to 10 degrees"


def test_whole_numbers_and_even_sizes():
    r = Range("Subframes", int, 1, 16, 1)
    assert r.check(16) == 16 and r.check(2.0) == 2 and isinstance(r.check(2.0), int)
    with pytest.raises(ValueError, match="Subframes 1.5 is not a whole number; accepted: whole numbers from 1 to 16"):
        r.check(1.5)
    with pytest.raises(ValueError, match="is not a number"):
        r.check(True)
    with pytest.raises(ValueError, match="is not a number"):
        r.check("3")
    with pytest.raises(ValueError, match="Panel Width 161 is odd"):
        PANEL_SIZE.check(161, "Panel Width")


def test_parse_refuses_words_that_are_not_numbers():
    with pytest.raises(ValueError, match=r"--subframes 'two' is not a whole number; accepted: whole numbers from 1 to 16"):
        options.BAKE_SUBFRAMES.parse("two", "--subframes")
    assert options.FPS.parse("29.97", "--fps") == pytest.approx(29.97)
    with pytest.raises(ValueError, match="--fps nan is out of range"):
        options.FPS.parse("nan", "--fps")


@given(st.integers(FRAME.lo, FRAME.hi), st.integers(0, 10_000))
def test_frame_ranges_negative_and_zero_included(a, n):
    b = min(a + n, FRAME.hi)
    assert options.parse_frames(f"{a}..{b}") == (a, b)
    if a >= 0:
        assert options.parse_frames(f"{a}-{b}") == (a, b)             # the older form, unambiguous for a >= 0


@pytest.mark.parametrize("text, why", [("10..-20", "is empty: the end comes before the start"),
                                       ("-5-3", "is not a frame range"), ("1..", "is not a frame range"),
                                       ("a-b", "is not a frame range"),
                                       ("0..2000000", "--frames end 2000000 is out of range")])
def test_bad_frame_ranges(text, why):
    with pytest.raises(ValueError, match=why.replace("(", r"\(")):
        options.parse_frames(text)


def test_fps_pair_is_blenders_fps_and_base():
    for rate in (24, 25, 29.97, 23.976, 59.94, 1, 240, 12.5):
        fps, base = options.fps_pair(rate)
        assert isinstance(fps, int) and fps / base == pytest.approx(rate, rel=1e-12) and base >= 1.0
    assert options.fps_pair(24.0) == (24, 1.0)
    with pytest.raises(ValueError, match="Frame Rate 0 is out of range"):
        options.fps_pair(0)


def test_sizes_and_panels():
    assert options.parse_size("64x36") == (64, 36) and options.parse_size("480X270") == (480, 270)
    for text, why in (("0x0", "--panel-size 0x0: width 0 is out of range"),
                      ("99999x99999", "--panel-size 99999x99999: width 99999 is out of range"),
                      ("64x4098", "height 4098 is out of range"), ("64", "is not a size")):
        with pytest.raises(ValueError, match=why):
            options.parse_size(text)
    assert options.parse_panels("euler, SQUAD") == {"EULER", "SQUAD"}
    for text, why in (("euler,foo", "unknown panel 'foo'"), ("euler", "1 panel"), ("euler,euler", "named twice")):
        with pytest.raises(ValueError, match=why):
            options.parse_panels(text)


def test_check_values_uses_each_settings_range_and_label():
    assert options.check_values({"tolerance_deg": 0.5, "method": "SLERP"}) == {"tolerance_deg": 0.5, "method": "SLERP"}
    with pytest.raises(ValueError, match="Tolerance -1 is out of range; accepted: numbers from 0 to 10 degrees"):
        options.check_values({"tolerance_deg": -1.0})
    with pytest.raises(ValueError, match="Ease Out 0.6 is out of range"):
        options.check_values({"ease_out": 0.6})
    with pytest.raises(ValueError, match="Samples per Frame 17 is out of range"):
        options.check_values({"subframes": 17}, ranges={"subframes": options.COMPARE_SUBFRAMES})


def test_property_keywords():
    assert TOLERANCE.prop(name="T") == {"name": "T", "min": 0.0, "max": 10.0, "soft_min": 0.0, "soft_max": 10.0}
    assert TOLERANCE.op_prop(name="T") == {"name": "T", "soft_min": 0.0, "soft_max": 10.0}


def test_inf_from_blender_and_list_indices():
    from addon.options import check_index, TOLERANCE
    for v in (math.inf, 3.4028234663852886e38):           # Blender stores ±inf as ±FLT_MAX
        with pytest.raises(ValueError, match=r"^Tolerance inf is out of range"):
            TOLERANCE.check(v)
    assert check_index(-1, 3) == -1 and check_index(2, 3) == 2
    for v in (-2, 3, 1.0, True):
        with pytest.raises(ValueError, match=r"is out of range; accepted: -1 \(the active key pose\) or whole "
                                             r"numbers from 0 to 2$"):
            check_index(v, 3)
    with pytest.raises(ValueError, match="accepted: none: the list has no key poses yet"):
        check_index(0, 0)
    assert "from -1048574 to 1048574" in options.KEY_FRAME.accepted       # the exact limits, not 1.04857e+06

"""The pictures' building blocks: horizon tilt against scipy, the font, key marks on the charts."""

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from addon.render import font, globe, plots
from addon.render.raster import Canvas


def camera(heading_deg, pitch_deg, roll_deg):
    """A camera looking at ``heading`` (from +Y, turning left), ``pitch`` up, its picture
    turned ``roll`` clockwise, as (w, x, y, z). Built as a viewer thinks of it: level camera
    looking along +Y is X 90°; then roll about the view axis, pitch about the right axis,
    heading about world Z."""
    level = Rotation.from_euler("x", 90, degrees=True)                       # looks along +Y, up +Z
    r = (Rotation.from_euler("z", heading_deg, degrees=True) * Rotation.from_euler("x", pitch_deg, degrees=True)
         * level * Rotation.from_euler("z", roll_deg, degrees=True))
    x, y, z, w = r.as_quat()
    return np.array([w, x, y, z])


@pytest.mark.parametrize("heading,pitch,roll", [(0, 0, 0), (30, 10, 25), (-120, -40, -60), (200, 70, 170),
                                                (10, -20, 95)])
def test_horizon_tilt_is_the_roll_a_viewer_sees(heading, pitch, roll):
    q = camera(heading, pitch, roll)
    tilt = plots.horizon_tilt_deg(q[None])[0]
    right = Rotation.from_quat(np.roll(q, -1)).apply([1.0, 0, 0])
    assert np.sign(tilt) == np.sign(right[2]) or abs(roll) < 1e-9      # + : the camera's right side up
    assert abs(tilt) == pytest.approx(abs(roll), abs=1e-6)


def test_horizon_tilt_unwraps_and_has_no_value_looking_straight_down():
    rolls = np.linspace(0, 400, 81)
    q = np.array([camera(15, 5, r) for r in rolls])
    tilt = plots.horizon_tilt_deg(q)
    assert np.abs(np.abs(tilt) - rolls).max() < 1e-6 and np.all(np.diff(np.abs(tilt)) > 0)   # one smooth turn
    down = np.array([camera(0, -90, 0), camera(0, -84, 0)])
    assert np.isnan(plots.horizon_tilt_deg(down)[0]) and np.isfinite(plots.horizon_tilt_deg(down)[1])


def test_font_has_mixed_case_and_proportional_letters():
    text = "Angular speed (°/frame): key 12, Euler XYZ – SQUAD × 1.5²"
    for ch in text:
        assert font.glyph(ch).shape[0] == font.GLYPH_H
        box = np.ones((7, 5), dtype=bool)
        box[1:-1, 1:-1] = False
        assert not np.array_equal(font.glyph(ch)[:7], box) or ch == "□", ch      # no unknown-glyph boxes
    for lower in "abcdefghijklmnopqrstuvwxyz":
        assert not np.array_equal(font.glyph(lower), font.glyph(lower.upper()))
        assert not font.glyph(lower)[:2].any() or lower in "bdfhijklt"         # x-height below the caps
    assert font.advance("i") < font.advance("n") < font.advance("m")
    assert font.glyph("g")[7:].any() and not font.glyph("a")[7:].any()        # descenders
    assert len({font.advance(d) for d in "0123456789"}) == 1                  # digits line up


def key_columns(with_keys, without):
    diff = np.abs(with_keys.pixels - without.pixels).max(axis=2) > 0.1
    cols = np.flatnonzero(diff[diff.shape[0] // 2 - 20:diff.shape[0] // 2 + 20].any(axis=0))
    groups = np.split(cols, np.flatnonzero(np.diff(cols) > 2) + 1)
    return np.array([g.mean() for g in groups if len(g)])


@pytest.mark.parametrize("chart", ["speed", "roll"])
def test_charts_mark_every_key_frame_where_it_is(chart):
    t = np.linspace(-12, 40, 209)
    keys = [-12, -3, 0, 17.5, 40]
    data = {"SQUAD": np.abs(np.sin(t / 7)) + 1, "EULER": np.cos(t / 5) + 2}
    labels = {"SQUAD": "SQUAD", "EULER": "Euler"}
    draw = plots.speed_chart if chart == "speed" else plots.roll_chart
    xs = key_columns(draw(t, data, labels, keys), draw(t, data, labels, ()))
    assert len(xs) == len(keys)
    rel = (xs - xs[0]) / (xs[-1] - xs[0])                      # where the marks are, along the axis
    assert rel == pytest.approx((np.array(keys) - keys[0]) / (keys[-1] - keys[0]), abs=0.004)
    # and on the data's own scale: a curve peaking exactly at key 4 peaks on its mark
    spike = {"SQUAD": 1 + 5 * np.exp(-((t - 17.5) / 0.3) ** 2)}
    c = draw(t, spike, {"SQUAD": "SQUAD"}, ())
    green = np.all(np.abs(c.pixels - plots.COLORS["SQUAD"]) < 0.02, axis=2)
    top = np.argmax(green.any(axis=1))
    assert np.flatnonzero(green[top]).mean() == pytest.approx(xs[3], abs=1.5)


def test_trace_marks_start_end_and_keys():
    t = np.linspace(0, 10, 101)
    a = np.radians(t * 9)
    d = np.stack([np.cos(a), np.sin(a), np.zeros_like(a)], 1)   # a turn along the horizon
    c = globe.trace_chart({"SQUAD": d}, {"SQUAD": "SQUAD"}, t, [0, 5, 10])
    bare = globe.trace_chart({"SQUAD": d}, {"SQUAD": "SQUAD"}, t, ())
    changed = np.abs(c.pixels - bare.pixels).max(axis=2) > 0.1
    assert changed.any()                                        # key 2 is drawn, and labelled
    assert isinstance(c, Canvas) and c.pixels[..., :3].std() > 0.1


def test_a_key_label_moves_off_an_axis_label():
    """A key whose usual label spot (up right of its mark) would cover an axis label gets another corner."""
    c = Canvas(200, 200)
    x, y, s = 100, 100, 2
    usual = globe._box(c, x + 6 * s, y - 10 * s, "4", s)
    taken = [usual]                                             # an axis label right where key 4's would go
    lx, ly = globe._clear_spot(c, x, y, "4", s, taken)
    a = globe._box(c, lx, ly, "4", s)
    assert min(a[2], usual[2]) <= max(a[0], usual[0]) or min(a[3], usual[3]) <= max(a[1], usual[1])
    assert globe._clear_spot(c, x, y, "4", s, []) == (x + 6 * s, y - 10 * s)    # free: the usual corner

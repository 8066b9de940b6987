"""addon.progress: what a user sees of long work, on a terminal (one line) and in a log (a line per step)."""

import io

import pytest

from addon import progress
from addon.progress import Progress


class Timer:
    """A clock the test moves by hand."""

    def __init__(self):
        self.now = 0.0

    def __call__(self):
        return self.now


def screen(text):
    """What a terminal shows for ``text``: (finished lines, the line the cursor is on), trailing blanks cut.

    An independent model of a terminal: ``\\r`` goes back to column 0, characters overwrite, ``\\n`` ends the line."""
    lines, cur, col = [], [], 0
    for ch in text:
        if ch == "\r":
            col = 0
        elif ch == "\n":
            lines.append("".join(cur).rstrip())
            cur, col = [], 0
        else:
            if col < len(cur):
                cur[col] = ch
            else:
                cur.append(ch)
            col += 1
    return lines, "".join(cur).rstrip()


def make(tty, **kw):
    buf, timer = io.StringIO(), Timer()
    return Progress(stream=buf, tty=tty, timer=timer, width=kw.pop("width", 200), **kw), buf, timer


def test_a_log_gets_one_line_per_step_with_frames_elapsed_and_time_left():
    p, buf, t = make(False, weights=[50, 50, 10])
    p.step("rendering Euler frames 1-50")
    for _ in range(50):                          # frames: no line each
        t.now += 0.2
        p.advance(1)
    p.step("rendering SQUAD frames 51-100")
    t.now = 30
    p.step("composing the clip")
    t.now = 40
    p.finish("wrote out/clip.mp4")
    assert buf.getvalue().splitlines() == [
        "qflight: [1/3] rendering Euler frames 1-50 · 0/110 frames",
        "qflight: [2/3] rendering SQUAD frames 51-100 · 50/110 frames · 0:10 elapsed, ~0:12 left",
        "qflight: [3/3] composing the clip · 100/110 frames · 0:30 elapsed, ~0:03 left",
        "qflight: [3/3] wrote out/clip.mp4 · 110/110 frames · 0:40 elapsed",
    ]
    assert "\r" not in buf.getvalue()


def test_no_estimate_before_the_first_unit_is_done():
    p, buf, t = make(True, total_steps=4, total_units=100)
    t.now = 3
    p.step("rendering Euler frames 1-25", units=25)
    assert screen(buf.getvalue()) == ([], "qflight: [1/4] rendering Euler frames 1-25 · 0/100 frames")
    t.now = 5
    p.advance(5)                                 # 5 of 100 in 5 s: 95 s to go
    assert screen(buf.getvalue())[1] == ("qflight: [1/4] rendering Euler frames 1-25 · 5/100 frames · "
                                         "0:05 elapsed, ~1:35 left")


def test_a_terminal_gets_one_line_updated_in_place_and_a_newline_at_the_end():
    p, buf, t = make(True, total_steps=17, total_units=388)
    p.step("rendering the Euler panel, a long message, frames 1-25", units=25)
    t.now = 12
    p.advance(75)
    p.step("rendering SQUAD frames 26-50", units=25)   # shorter than before: nothing of the old line stays
    t.now = 12.05
    lines, now = screen(buf.getvalue())
    assert lines == []                                  # still one line
    assert now == "qflight: [2/17] rendering SQUAD frames 26-50 · 75/388 frames · 0:12 elapsed, ~0:50 left"
    p.finish("wrote clip.mp4")
    lines, now = screen(buf.getvalue())
    assert lines == ["qflight: [17/17] wrote clip.mp4 · 388/388 frames · 0:12 elapsed"] and now == ""
    assert buf.getvalue().endswith("\n") and buf.getvalue().count("\n") == 1


def test_frames_redraw_the_line_at_most_ten_times_a_second():
    p, buf, t = make(True, total_steps=1, total_units=1000)
    p.step("rendering")
    for _ in range(1000):                               # 1000 frames in 1 s
        t.now += 0.001
        p.advance(1)
    assert buf.getvalue().count("\r") <= 12
    assert screen(buf.getvalue())[1].startswith("qflight: [1/1] rendering · 9")


def test_the_line_fits_the_terminal_width():
    p, buf, _ = make(True, total_steps=3, width=40)
    p.step("rendering a panel with a very long name that would wrap")
    lines, now = screen(buf.getvalue())
    assert lines == [] and len(now) <= 39 and now.startswith("qflight: [1/3] rendering a") and now.endswith("…")


def test_the_render_steps_callback_form():
    p, buf, t = make(False)
    steps = [(0, 3, "rendering Euler frames 1-50"), (1, 3, "rendering SQUAD frames 1-50"),
             (2, 3, "composing the clip"), (3, 3, "wrote shots/clip.mp4")]
    for when, (done, total, message) in zip((0, 5, 10, 12), steps):
        t.now = when
        p(done, total, message)
    assert buf.getvalue().splitlines() == [
        "qflight: [1/3] rendering Euler frames 1-50",
        "qflight: [2/3] rendering SQUAD frames 1-50 · 0:05 elapsed, ~0:10 left",
        "qflight: [3/3] composing the clip · 0:10 elapsed, ~0:05 left",
        "qflight: [3/3] wrote shots/clip.mp4 · 0:12 elapsed",
    ]


def test_a_failure_leaves_the_last_state_on_its_own_line_and_propagates():
    p, buf, t = make(True, total_steps=2)
    with pytest.raises(RuntimeError, match="encoder died"):
        with p:
            p.step("composing the clip")
            raise RuntimeError("encoder died")
    assert screen(buf.getvalue()) == (["qflight: [1/2] composing the clip"], "")
    p.finish("wrote x")                                 # after the failure: nothing more
    assert screen(buf.getvalue()) == (["qflight: [1/2] composing the clip"], "")
    q, buf, t = make(False, total_steps=1)
    with q:
        q.step("baking")
    assert buf.getvalue().splitlines() == ["qflight: [1/1] baking", "qflight: [1/1] done"]


def test_clear_line_makes_room_for_other_output():
    p, buf, _ = make(True, total_steps=2)
    p.step("rendering Euler frames 1-25")
    progress.clear_line()
    assert screen(buf.getvalue()) == ([], "")
    buf.write("Warning: something\n")                   # what console prints in between
    p.step("rendering SQUAD frames 1-25")
    assert screen(buf.getvalue()) == (["Warning: something"], "qflight: [2/2] rendering SQUAD frames 1-25")


def test_stderr_by_default(capsys):
    p = Progress(2)
    p.step("baking")
    p.finish()
    out, err = capsys.readouterr()
    assert out == "" and err.splitlines()[0] == "qflight: [1/2] baking"


def test_of_turns_none_a_progress_or_a_plain_function_into_the_same_calls():
    progress.of(None).step("nothing happens")
    p, buf, _ = make(False)
    assert progress.of(p, 4) is p and p.total_steps == 4
    heard = []
    r = progress.of(lambda done, total, message: heard.append((done, total, message)), 2)
    r.step("a")
    r.advance(10)
    r.step("b")
    r.finish()
    assert heard == [(0, 2, "a"), (1, 2, "b"), (2, 2, "done")]
    with pytest.raises(TypeError, match=r"^progress 5: is not callable; accepted: None, a Progress or a function"):
        progress.of(5)


def test_a_one_argument_step_is_the_plain_callable_a_library_takes():
    p, buf, _ = make(False, total_steps=2)
    say = p.step                                        # e.g. flight.bake(obj, request, say)
    say("sampling the flight")
    say("fitting keys\nat 0.01°")                       # a message never breaks the line
    assert buf.getvalue().splitlines() == ["qflight: [1/2] sampling the flight",
                                           "qflight: [2/2] fitting keys at 0.01°"]


@pytest.mark.parametrize("seconds, text", [(0, "0:00"), (5.4, "0:05"), (754, "12:34"), (3723, "1:02:03")])
def test_clock(seconds, text):
    assert progress.clock(seconds) == text

"""addon.console: Blender's per-frame log is held back (or passed on, or logged), and kept for a failure.

The Blender lines below are what Blender 4.2/4.5 and 5.0 print (captured from the bpy
wheels rendering three PNG frames and three MP4 frames with Workbench and one with Cycles).
"""

import json
import os
import subprocess
import sys
import textwrap

import pytest

from addon import console

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))

BLENDER_42 = """\
Fra:1 Mem:10.85M (Peak 10.93M) | Time:00:00.00 | Mem:0.09M, Peak:0.09M | Scene, ViewLayer | Sample 0/2
Fra:1 Mem:10.92M (Peak 10.93M) | Time:00:00.17 | Mem:0.13M, Peak:0.13M | Scene, ViewLayer | Finished
Saved: '/tmp/qfl/o42/f_0001.png'
Time: 00:02.73 (Saving: 00:00.08)

Saved: '/tmp/qfl/o42/f_0002.png'
Time: 00:00.00 (Saving: 00:00.00)

Append frame 1
Time: 00:00.00 (Saving: 00:00.00)

Append frame 2
Time: 00:00.00 (Saving: 00:00.00)

Warning: the long turn
Info: Total files 0 | Changed 0 | Failed 0
Info: Saved "x.blend"
Read blend: "/tmp/qfl/o42/x.blend"
Error: Cannot read file "/nonexistent.blend": No such file or directory
"""

BLENDER_50 = """\
00:00.812  render           | Saved: '/tmp/qfl/o50/f_0001.png'
00:00.821  render           | Saved: '/tmp/qfl/o50/f_0002.png'
00:00.840  render           | Video append frame 1
00:00.847  render           | Video append frame 2
Info: Saved copy as "x.blend"
00:00.860  blend            | Read blend: "/tmp/qfl/o50/x.blend"
"""

FRAMES_42 = [line for line in BLENDER_42.splitlines()
             if line.startswith(("Fra:", "Saved:", "Time:", "Append frame", "Read blend:"))]
FRAMES_50 = [line for line in BLENDER_50.splitlines() if "  render  " in line or "Read blend:" in line]


def test_the_frame_log_is_held_back_on_42_and_45():
    out, held, warnings = console.sort_lines(BLENDER_42)
    assert out == []
    assert held == FRAMES_42 and len(held) == 11
    assert warnings == ["the long turn"]


def test_the_frame_log_is_held_back_on_50():
    out, held, warnings = console.sort_lines(BLENDER_50)
    assert out == []
    assert held == FRAMES_50 and len(held) == 5 and warnings == []


def test_verbose_passes_everything_but_the_report_echoes_in_order():
    for text in (BLENDER_42, BLENDER_50):
        expected = [line for line in text.splitlines() if not line.startswith(("Info: ", "Error: ", "Warning: "))]
        out, held, _ = console.sort_lines(text, verbose=True)
        assert out == expected and held == []


@pytest.mark.parametrize("line, kind", [
    ("Fra:12 Mem:22.81M (Peak 23.14M) | Time:00:00.05 | Rendering 1 / 64 samples", "frame"),
    (" Time: 00:00.12 (Saving: 00:00.01)", "frame"),
    ("Video append frame 3", "frame"), ("Append frame 3", "frame"),
    ("01:02:03.456  render           | Fra:1 Rendering", "frame"),
    ("00:00.263  blend | Read blend: x", "frame"), ('Read blend: "/tmp/x.blend"', "frame"),
    ("Read blend x", "other"),
    ("Saved copy as x", "other"), ("Framerate: 24", "other"), ("Time to go", "other"),
    ("   ", "blank"), ('Info: Saved "x.blend"', "info"),
    ("INFO Draco mesh compression is available, use library at /x/libextern_draco.so", "info"),
    ("ERROR Draco mesh compression is not available because library could not be found at /x.so", "info"),
    ("ERROR something else", "other"), ("Warning: w", "warning"), ("Error: e", "error"),
])
def test_classify(line, kind):
    assert console.classify(line) == kind


def run(body, *args):
    """Run ``body`` in a fresh Python with fd 1 and 2 real (Blender prints through C stdio)."""
    script = "import ctypes, json, os, sys\nsys.path.insert(0, sys.argv[1])\n" \
             "from addon import console, progress\nlibc = ctypes.CDLL(None)\n" \
             "def blender(text):\n    libc.printf(text.encode().replace(b'%', b'%%'))\n" + textwrap.dedent(body)
    r = subprocess.run([sys.executable, "-c", script, ROOT, *args], capture_output=True, timeout=60)
    r.stdout, r.stderr = r.stdout.decode(), r.stderr.decode()          # as bytes: a \r stays a \r
    assert r.returncode == 0, r.stderr
    return r


def test_by_default_the_terminal_sees_no_frame_log():
    r = run(f"""
        print("before")
        with console.blender_reports() as cap:
            blender({BLENDER_42!r})
        print("after", cap.held, cap.failed)
    """)
    assert r.stdout.splitlines() == ["before", "after 11 False"]
    assert r.stderr.splitlines() == ["qflight: warning: the long turn"]


def test_verbose_shows_it_as_before():
    r = run(f"""
        console.configure(verbose=True)
        with console.blender_reports():
            blender({BLENDER_50!r})
    """)
    assert r.stdout.splitlines() == [line for line in BLENDER_50.splitlines() if not line.startswith("Info")]


def test_a_named_log_gets_all_of_it_and_nothing_else_is_made(tmp_path):
    log = tmp_path / "logs" / "blender.txt"
    r = run(f"""
        console.configure(log=sys.argv[2])
        with console.blender_reports():
            blender({BLENDER_42!r})
        with console.blender_reports():
            blender({BLENDER_50!r})
    """, str(log))
    assert log.read_text() == BLENDER_42 + BLENDER_50                  # every line, as Blender printed it
    assert r.stdout.splitlines() == []
    assert sorted(os.listdir(tmp_path)) == ["logs"] and os.listdir(tmp_path / "logs") == ["blender.txt"]


def test_the_failure_heading_names_the_log(tmp_path):
    log = tmp_path / "b.log"
    r = run("""
        console.configure(log=sys.argv[2])
        try:
            with console.blender_reports():
                blender("Append frame 1\\n")
                raise RuntimeError("x")
        except RuntimeError:
            print("\\n".join(console.failure_lines("qflight render: error: x")))
    """, str(log))
    assert r.stdout.splitlines() == [f"qflight: Blender's last 1 log line before the error (all of them in {log}):",
                                     "  Append frame 1", "qflight render: error: x"]
    assert log.read_text() == "Append frame 1\n"


def test_a_log_that_cannot_be_written_is_refused_in_one_line(tmp_path):
    (tmp_path / "logs").mkdir()
    with pytest.raises(ValueError, match=r"^--log .*logs: is a folder; give a file name inside it$"):
        console.configure(log=str(tmp_path / "logs"))
    assert console.settings() == {"verbose": False, "log": None}


def test_a_failure_keeps_the_last_lines_and_the_exception_unchanged():
    frames = "".join(f"Fra:{f} Mem:10.85M (Peak 10.93M) | Time:00:00.00 | Sample 1/2\\nAppend frame {f}\\n"
                     for f in range(1, 16))
    r = run(f"""
        boom = RuntimeError("Error: ffmpeg: could not open the output")
        try:
            with console.blender_reports() as cap:
                blender("{frames}")
                blender("[libx264 @ 0x55] broken pipe\\n")
                raise boom
        except RuntimeError as exc:
            same = exc is boom and str(exc) == "Error: ffmpeg: could not open the output"
        json.dump({{"same": same, "failed": cap.failed, "tail": cap.tail, "taken": console.take_tail(),
                   "again": console.take_tail()}}, sys.stderr)
        with console.blender_reports():
            blender("Append frame 99\\n")                     # a capture that succeeds leaves no tail
        print()
        for line in console.failure_lines("qflight render: error: no tail now"):
            print(line)
    """)
    res = json.loads(r.stderr)
    expected = [line for f in range(1, 16) for line in
                (f"Fra:{f} Mem:10.85M (Peak 10.93M) | Time:00:00.00 | Sample 1/2", f"Append frame {f}")][-20:]
    assert res["same"] and res["failed"] and res["tail"] == expected and res["taken"] == expected
    assert res["again"] == []                                          # given once
    assert r.stdout.splitlines() == ["[libx264 @ 0x55] broken pipe", "", "qflight render: error: no tail now"]


def test_failure_lines_put_the_tail_above_the_one_line_error():
    tail = ["Append frame 11", "Fra:12 " + "x" * 300]
    lines = console.failure_lines("qflight render: error: the encoder failed", tail)
    assert lines[0] == "qflight: Blender's last 2 log lines before the error:"
    assert lines[1] == "  Append frame 11" and lines[2].startswith("  Fra:12 xxx") and len(lines[2]) == 200
    assert lines[-1] == "qflight render: error: the encoder failed"
    assert console.failure_lines("qflight render: error: x", []) == ["qflight render: error: x"]


def test_a_progress_line_on_the_terminal_is_cleared_before_warnings():
    r = run("""
        p = progress.Progress(2, tty=True, width=100)
        p.step("rendering Euler frames 1-25")
        with console.blender_reports():
            blender("Warning: the long turn\\n")
        p.step("composing the clip")
        p.finish("wrote clip.mp4")
    """)
    shown = []                                            # the terminal: \\r returns, text overwrites
    for row in r.stderr.split("\n"):
        cells = []
        for part in row.split("\r"):
            cells[:len(part)] = part
        shown.append("".join(cells).rstrip())
    assert shown == ["qflight: warning: the long turn", "qflight: [2/2] wrote clip.mp4", ""]


def test_nested_captures_sort_and_log_each_line_once(tmp_path):
    log = tmp_path / "blender.log"
    r = run(f"""
        console.configure(log=sys.argv[2])
        with console.blender_reports():
            blender('Read blend: "a.blend"\\n')
            try:
                with console.blender_reports() as inner:
                    blender({BLENDER_50!r} + "Warning: the long turn\\n")
                    raise RuntimeError("inner")
            except RuntimeError:
                pass
        json.dump(console.take_tail(), sys.stderr)
    """, str(log))
    assert log.read_text() == 'Read blend: "a.blend"\n' + BLENDER_50 + "Warning: the long turn\n"
    assert r.stdout.splitlines() == []
    warning, tail = r.stderr.split("\n", 1)
    assert warning == "qflight: warning: the long turn" and json.loads(tail) == FRAMES_50

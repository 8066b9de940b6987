"""Run many CLI command lines in one Blender process (the battery stays fast on 2 cores).

``python cli_batch.py CASES.json`` (or ``blender -b --factory-startup --python cli_batch.py --
CASES.json``): CASES.json is a list of argument lists. Each runs as ``addon.cli.main(args)``
on a fresh factory-startup file, with its own stdout and stderr captured at the file
descriptor level (Blender's C output included); an exception escaping ``main`` is
written to that case's stderr as its traceback, as an uncaught one would be. The
results, ``[{"rc", "stdout", "stderr"}, ...]``, are printed as JSON after a marker line.
"""

import json
import os
import sys
import tempfile
import traceback

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, ROOT)

import bpy  # noqa: E402

from addon import cli  # noqa: E402

MARK = "=== qflight cli batch results ==="


def run_case(args):
    outs = [tempfile.TemporaryFile(), tempfile.TemporaryFile()]
    sys.stdout.flush()
    sys.stderr.flush()
    saved = [os.dup(1), os.dup(2)]
    os.dup2(outs[0].fileno(), 1)
    os.dup2(outs[1].fileno(), 2)
    try:
        try:
            rc = cli.main(list(args))
        except SystemExit as exc:
            rc = int(exc.code or 0)
        except BaseException:                     # what a user would see: a traceback
            traceback.print_exc()
            rc = 1
    finally:
        sys.stdout.flush()
        sys.stderr.flush()
        from addon.console import _flush_all
        _flush_all()
        os.dup2(saved[0], 1)
        os.dup2(saved[1], 2)
        for fd in saved:
            os.close(fd)
    text = []
    for f in outs:
        f.seek(0)
        text.append(f.read().decode("utf-8", "replace"))
        f.close()
    return {"rc": rc, "stdout": text[0], "stderr": text[1]}


def main():
    path = sys.argv[sys.argv.index("--") + 1] if "--" in sys.argv else sys.argv[1]
    with open(path) as f:
        cases = json.load(f)
    results = []
    for args in cases:
        bpy.ops.wm.read_factory_settings(use_empty=False)
        os.chdir(ROOT)
        results.append(run_case(args))
    print(MARK)
    print(json.dumps(results))
    sys.stdout.flush()


if __name__ == "__main__":
    main()
    os._exit(0)

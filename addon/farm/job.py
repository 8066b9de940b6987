"""The comparison clip's Open Job Description template, and copies filled in for a file.

``comparison_job.yaml`` beside this module is the template. :func:`fill_template`
sets its parameters' defaults (and the list of panels) by editing those lines of
the text, so the copy keeps the template's comments and layout and needs no YAML
library (Blender's Python has none); values are written as JSON scalars, which are
YAML too.
"""

import json
import os
import re

from .. import files

__all__ = ["TEMPLATE", "PANELS", "template_text", "fill_template", "write_job"]

TEMPLATE = os.path.join(os.path.dirname(os.path.abspath(__file__)), "comparison_job.yaml")
PANELS = ("Euler", "Quaternion", "Slerp", "Squad", "Smoothed")   # "QF Panel <name>" scenes (Smoothed: Smooth above 0)
_PARAMETERS = {"PreparedBlend": str, "Output": str, "FrameStart": int, "FrameEnd": int,
               "ChunkSize": int, "BlenderCommand": str}
_PATHS = ("PreparedBlend", "Output")
_NAME = re.compile(r"^\s*- name: (\w+)\s*$")
_DEFAULT = re.compile(r"^(\s*)default: .*$")
_RANGE = re.compile(r"^(\s*)range: \[.*\]\s*$")


def template_text():
    with open(TEMPLATE, encoding="utf-8") as f:
        return f.read()


def _check(values, panels):
    unknown = sorted(set(values) - set(_PARAMETERS))
    if unknown:
        raise ValueError(f"unknown job parameter {unknown[0]!r}: use {', '.join(_PARAMETERS)}")
    for name, value in values.items():
        kind = _PARAMETERS[name]
        if kind is int and (isinstance(value, bool) or not isinstance(value, int)):
            raise ValueError(f"job parameter {name} must be a whole number, got {value!r}")
        if kind is str and (not isinstance(value, str) or not value.strip()):
            raise ValueError(f"job parameter {name} must be a non-empty text, got {value!r}")
    if values.get("ChunkSize", 1) < 1:
        raise ValueError(f"job parameter ChunkSize must be at least 1, got {values['ChunkSize']}")
    first, last = values.get("FrameStart"), values.get("FrameEnd")
    if first is not None and last is not None and last < first:
        raise ValueError(f"the frame range {first}-{last} is empty: FrameEnd must be at least FrameStart")
    if panels is not None:
        bad = [p for p in panels if p not in PANELS]
        if bad or not panels or len(set(panels)) != len(panels):
            raise ValueError(f"panels must be distinct names of {', '.join(PANELS)}, got {list(panels)}")


def fill_template(values, panels=None, text=None):
    """The template text with ``values`` (parameter name -> default) and ``panels`` set.

    Raises ``ValueError`` for an unknown parameter, a value of the wrong kind, an
    empty frame range or an unknown panel.
    """
    _check(values, panels)
    lines = (template_text() if text is None else text).splitlines(keepends=True)
    current, done = None, set()
    for i, line in enumerate(lines):
        m = _NAME.match(line)
        if m:
            current = m.group(1)
            continue
        m = _DEFAULT.match(line)
        if m and current in values:
            lines[i] = f"{m.group(1)}default: {json.dumps(values[current], ensure_ascii=False)}\n"
            done.add(current)
        m = _RANGE.match(line)
        if m and current == "Panel" and panels is not None:
            lines[i] = f"{m.group(1)}range: {json.dumps(list(panels))}\n"
            done.add("Panel")
    missing = (set(values) | ({"Panel"} if panels is not None else set())) - done
    if missing:
        raise ValueError(f"the template has no default line for {', '.join(sorted(missing))}")
    return "".join(lines)


def write_job(path, values, panels=None, option="job file"):
    """Write the filled-in template to ``path`` atomically (:mod:`addon.files`). Returns the path.

    Absolute paths among ``values`` are written relative to the job file's folder, as
    Open Job Description requires of a PATH parameter's default: move the job file
    together with the prepared .blend (or pass the paths with ``-p NAME=PATH``).
    Raises ``ValueError`` (one line) for a bad value or a path that cannot be written.
    """
    path = files.check_output(path, option, (".yaml", ".yml"))
    folder = os.path.dirname(path)
    values = dict(values)
    for name in _PATHS:
        if isinstance(values.get(name), str) and os.path.isabs(values[name]):
            values[name] = os.path.relpath(values[name], folder)
    return files.write_text(path, fill_template(values, panels))

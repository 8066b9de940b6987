"""Write docs/settings.md, the table of every declared setting (plain Python, no bpy).

    python tools/settings_table.py > docs/settings.md

The settings are declared once, as the metadata of the fields of the options values in
addon/operation_options.py; this page is made from that declaration (the Flight tab's and the
operators' properties and the CLI's options are too). tests/core/test_settings_declared_once.py
checks that the page is up to date.
"""

import os
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
if ROOT not in sys.path:
    sys.path.insert(0, ROOT)

from addon.operation_options import BakeOptions, CompareOptions, settings  # noqa: E402

# Each options value: where its settings are set.
VALUES = ((BakeOptions, "the Flight tab (`Object.qflight`, `PoseBone.qflight`), `qflight.bake`, CLI `bake`"),
          (CompareOptions, "`qflight.compare`, CLI `compare` (Location: the Flight tab's)"))
_TYPES = {str: "choice", bool: "on/off", int: "whole number", float: "number"}


def _number(v):
    return str(int(v)) if float(v).is_integer() else f"{v:g}"


def _cell(text):
    return str(text).replace("|", "\\|")


def row(name, s):
    """The table row of setting ``s`` (field ``name``)."""
    if s.range is not None:
        accepted = f"{_number(s.range.lo)} to {_number(s.range.hi)}"
        default = _number(s.default)
    elif s.choices is not None:
        accepted = ", ".join(f"`{c}`" for c in s.choices)
        default = f"`{s.default}`"
    else:
        accepted, default = "on, off", "on" if s.default else "off"
    cells = (f"{s.label} (`{name}`)", f"`{s.cli}`" if s.cli else "", _TYPES[s.kind], accepted, default, s.unit, s.doc)
    return "| " + " | ".join(_cell(c) for c in cells) + " |"


def table():
    """The whole page, as docs/settings.md holds it."""
    lines = ["# Settings", "",
             "Every setting of Quaternion Flight's operations, declared once in `addon/operation_options.py` "
             "(regenerate this page with `python tools/settings_table.py > docs/settings.md`).", ""]
    for options_type, where in VALUES:
        lines += [f"## {options_type.__name__}", "", f"{options_type.__doc__.strip().replace('``', '`')} Set on {where}.", "",
                  "| Setting | CLI option | Type | Range / choices | Default | Unit | Doc |",
                  "|---|---|---|---|---|---|---|"]
        lines += [row(name, s) for name, s in settings(options_type).items()]
        lines.append("")
    return "\n".join(lines)


if __name__ == "__main__":
    sys.stdout.write(table())

"""Each setting is declared once, as its options field's metadata (plain CPython, no bpy):
every field of BakeOptions and CompareOptions has the whole declaration, its default is
accepted, the options check it once, and docs/settings.md is the generator's output."""

import dataclasses
import importlib.util
import math
import os

import pytest

from addon import options
from addon.operation_options import BakeOptions, CompareOptions, settings

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
VALUES = (BakeOptions, CompareOptions)
DECLARED = [(t, f) for t in VALUES for f in dataclasses.fields(t)]
IDS = [f"{t.__name__}.{f.name}" for t, f in DECLARED]


def _generator():
    spec = importlib.util.spec_from_file_location("settings_table", os.path.join(ROOT, "tools", "settings_table.py"))
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_the_docs_page_is_the_generators_output():
    with open(os.path.join(ROOT, "docs", "settings.md"), encoding="utf-8") as f:
        page = f.read()
    assert page == _generator().table(), "docs/settings.md is stale: python tools/settings_table.py > docs/settings.md"


def test_the_page_has_a_row_per_setting():
    page = _generator().table()
    for t, f in DECLARED:
        assert f"(`{f.name}`)" in page and f"## {t.__name__}" in page


@pytest.mark.parametrize("kind, field", DECLARED, ids=IDS)
def test_every_field_is_declared_whole(kind, field):
    s = field.metadata.get("setting")
    assert isinstance(s, options.Setting), "no declaration in the field's metadata"
    assert s.label.strip() and s.doc.strip() and "\n" not in s.doc, "label and a one-line doc"
    assert s.kind in (str, bool, int, float)
    assert field.default == s.default and type(field.default) is s.kind, "the field's default is the declared one"
    assert s.cli is None or s.cli.startswith("--")
    if s.kind in (int, float):
        r = s.range
        assert isinstance(r, options.Range) and r.kind is s.kind and s.unit == r.unit and s.unit.strip()
        assert r.lo <= s.default <= r.hi and math.isfinite(r.lo) and math.isfinite(r.hi), "default in range"
        assert s.choices is None
    elif s.kind is str:
        assert s.range is None and s.choices and s.default in s.choices, "default is a choice"
        assert len(s.items) == len(s.choices) and {i[0] for i in s.items} == set(s.choices)
        assert all(len(i) == 3 and i[1].strip() for i in s.items), "menu items (id, name, description)"
    else:
        assert s.range is None and s.choices is None and s.default in (False, True)


@pytest.mark.parametrize("kind", VALUES)
def test_defaults_pass_their_own_checks(kind):
    value = kind()
    assert {n: getattr(value, n) for n in settings(kind)} == {n: s.default for n, s in settings(kind).items()}


@pytest.mark.parametrize("kind, field", [(t, f) for t, f in DECLARED if f.metadata["setting"].range],
                         ids=[i for i, (t, f) in zip(IDS, DECLARED) if f.metadata["setting"].range])
def test_each_number_is_checked_once_against_its_declared_range(kind, field):
    s = field.metadata["setting"]
    r = s.range
    assert getattr(kind(**{field.name: r.lo}), field.name) == r.lo
    assert getattr(kind(**{field.name: r.hi}), field.name) == r.hi
    below = r.lo - (1 if r.kind is int else 0.5)
    with pytest.raises(ValueError) as err:
        kind(**{field.name: below})
    assert str(err.value) == f"{s.what} {below:g} is out of range; accepted: {r.accepted}"


@pytest.mark.parametrize("kind, field", [(t, f) for t, f in DECLARED if f.metadata["setting"].choices],
                         ids=[i for i, (t, f) in zip(IDS, DECLARED) if f.metadata["setting"].choices])
def test_each_choice_is_checked_once_against_its_declared_choices(kind, field):
    s = field.metadata["setting"]
    for c in s.choices:
        assert getattr(kind(**{field.name: c}), field.name) == c
    with pytest.raises(ValueError, match=f"^unknown {s.what} 'NOPE': use one of {', '.join(s.choices)}$"):
        kind(**{field.name: "NOPE"})


def test_the_refusals_keep_their_words():
    for kw, message in (({"tolerance_deg": -1.0}, "Tolerance -1 is out of range; accepted: numbers from 0 to 10 degrees"),
                        ({"ease_out": 0.6}, "Ease Out 0.6 is out of range"),
                        ({"subframes": 1.5}, "Subframes 1.5 is not a whole number"),
                        ({"location_tolerance": math.nan}, "Location Tolerance nan is out of range"),
                        ({"method": "CUBIC"}, "unknown method 'CUBIC': use one of SLERP, SQUAD"),
                        ({"location_interpolation": "CUBIC"}, "unknown location interpolation 'CUBIC'")):
        with pytest.raises(ValueError, match="^" + message.replace("(", r"\(").replace(")", r"\)")):
            BakeOptions(**kw)
    for kw, message in (({"subframes": 17}, "Samples per Frame 17 is out of range"),
                        ({"margin_deg": 90.0}, "Gimbal Margin 90 is out of range"),
                        ({"euler_order": "xyz"}, "unknown Euler order 'xyz'")):
        with pytest.raises(ValueError, match="^" + message):
            CompareOptions(**kw)

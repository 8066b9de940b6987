"""Each declared setting (the metadata of a BakeOptions / CompareOptions field) is what Blender
and argparse hold: the Flight tab's property (hard limits), the operator's (soft limits only),
the CLI option's choices, range, default and help. Blender's RNA introspection and the parser's
own actions are the oracle; the declaration is only read from the dataclass fields."""

import dataclasses

import bpy
import pytest

from addon.operation_options import BakeOptions, CompareOptions

OPERATOR = {BakeOptions: "bake", CompareOptions: "compare"}
CLI_COMMAND = {BakeOptions: "bake", CompareOptions: "compare"}
# Fields the operator takes from the target's Flight settings instead of a property of its own.
NOT_ON_OPERATOR = {(CompareOptions, "location_interpolation")}
DECLARED = [(t, f.name, f.metadata["setting"]) for t in (BakeOptions, CompareOptions) for f in dataclasses.fields(t)]
IDS = [f"{t.__name__}.{n}" for t, n, _ in DECLARED]


def flight_tab(owner):
    return owner.bl_rna.properties["qflight"].fixed_type.properties


def same(a, b):
    return a == pytest.approx(b, rel=1e-6, abs=1e-9)            # Blender keeps floats as float32


def check_property(p, s, hard):
    assert p.name == s.label and p.description == s.description
    if s.range is not None:
        r = s.range
        assert p.type == ("INT" if s.kind is int else "FLOAT")
        assert same(p.default, s.default)
        assert same(p.soft_min, r.lo) and same(p.soft_max, r.hi)
        if hard:                                             # the Flight tab's field clamps what is typed
            assert same(p.hard_min, r.lo) and same(p.hard_max, r.hi)
        else:                                                # a script's value reaches execute, refused there
            assert p.hard_min < r.lo and p.hard_max > r.hi
    elif s.choices is not None:
        assert p.type == "ENUM" and p.default == s.default
        assert [(i.identifier, i.name, i.description) for i in p.enum_items] == [tuple(i) for i in s.items]
    else:
        assert p.type == "BOOLEAN" and p.default is s.default


@pytest.mark.parametrize("kind, name, s", DECLARED, ids=IDS)
def test_properties_are_the_declaration(registered, kind, name, s):
    if kind is BakeOptions:
        for owner in (bpy.types.Object, bpy.types.PoseBone):
            check_property(flight_tab(owner)[name], s, hard=True)
    if (kind, name) in NOT_ON_OPERATOR:
        assert name in flight_tab(bpy.types.Object)          # the operator reads the Flight tab's
        return
    check_property(getattr(bpy.ops.qflight, OPERATOR[kind]).get_rna_type().properties[name], s, hard=False)


def _actions(command):
    from addon.cli import arguments
    p = arguments.parser()
    sub = next(a for a in p._actions if isinstance(a.choices, dict) and command in a.choices)
    return p, {o: a for a in sub.choices[command]._actions for o in a.option_strings}


@pytest.mark.parametrize("kind, name, s", [d for d in DECLARED if d[2].cli], ids=[i for i, d in zip(IDS, DECLARED)
                                                                                  if d[2].cli])
def test_cli_options_are_the_declaration(kind, name, s, capsys):
    command = CLI_COMMAND[kind]
    p, actions = _actions(command)
    a = actions[s.cli]
    if kind is BakeOptions:                                  # unset: the object's own Flight setting
        assert a.default is None
    else:
        assert a.default == s.default
    if s.choices is not None:
        assert list(a.choices) == list(s.choices)
        for c in s.choices:
            assert getattr(p.parse_args([command, s.cli, c]), a.dest) == c
    elif s.range is not None:
        r = s.range
        assert a.choices is None and r.accepted in a.help
        for v in (r.lo, r.hi):
            assert same(getattr(p.parse_args([command, f"{s.cli}={v:g}"]), a.dest), v)
        for v in (r.lo - 1, r.hi + 1):
            with pytest.raises(SystemExit):
                p.parse_args([command, f"{s.cli}={v:g}"])
            assert f"{s.cli} {v:g} is out of range; accepted: {r.accepted}" in capsys.readouterr().err
    else:
        assert a.const is True and a.default is s.default is False
    assert a.help and s.doc in a.help
    if kind is BakeOptions and s.range is not None:
        assert f"{s.default:g} on a new object" in a.help


def test_every_setting_option_is_declared():
    """The bake's and Compare's CLI options that set an options field are all declared ones."""
    declared = {(CLI_COMMAND[t], s.cli) for t, _, s in DECLARED if s.cli}
    assert declared == {("bake", o) for o in ("--method", "--timing", "--tolerance", "--subframes", "--smooth")} | \
        {("compare", o) for o in ("--euler-order", "--euler-filter")}
    for command, option in declared:
        assert option in _actions(command)[1]

"""The layout's rules, read from the code's own imports (``ast``; no module is imported).

Layers, lowest first (docs/architecture.md, "Layers"): a module may import its own layer and the
layers below it, never one above; there is no import cycle between modules (imports
inside functions count); core and the pictures import no bpy; no module of ``addon/``
is over 300 lines and no folder of the Blender-facing code holds more than 12 modules.
"""

import ast
import os
import re

import pytest

ROOT = os.path.join(os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))), "addon")

# module prefix -> layer (the longest prefix that matches a module decides)
LAYERS = {
    "addon.core": 0,
    "addon.options": 1, "addon.problems": 1, "addon.files": 1, "addon.console": 1, "addon.progress": 1,
    "addon.names": 1,
    "addon.operation_options": 2, "addon.render": 2, "addon.farm": 2, "addon.samples.flights": 2,
    "addon.blender": 3, "addon.blender.animation": 3,
    "addon.blender.stack": 4,
    "addon.blender.poses": 5,
    "addon.blender.bake": 6,
    "addon.blender.compare": 7,
    "addon.blender.output": 8,
    "addon.blender.gltf": 8,         # glTF export of the flights: the exporter's hooks, the file checked
    "addon.blender.operations": 9,   # what the operators and the CLI share: above compare/output
    "addon.samples": 10, "addon.samples.scenes": 10,
    "addon.ui": 11,
    "addon": 12,                     # the package's register(), which loads the UI
    "addon.cli": 13,
}
NO_BPY = ("addon.core", "addon.render", "addon.options", "addon.problems", "addon.files", "addon.console",
          "addon.progress", "addon.names", "addon.operation_options", "addon.farm", "addon.samples.flights")
BLENDER_MODULES = ("bpy", "bpy_extras", "mathutils", "gpu", "blf", "addon_utils")


def _modules():
    out = {}
    for folder, _, names in os.walk(ROOT):
        for n in names:
            if n.endswith(".py"):
                path = os.path.join(folder, n)
                rel = os.path.relpath(path, os.path.dirname(ROOT))[:-3].split(os.sep)
                if rel[-1] == "__init__":
                    rel = rel[:-1]
                out[".".join(rel)] = path
    return out


MODULES = _modules()


def _imports(name, path):
    """``(imported addon modules, imported outside top-level names)`` of module ``name``, from anywhere
    in the file (function-level imports included)."""
    tree = ast.parse(open(path, encoding="utf-8").read())
    package = name if path.endswith("__init__.py") else name.rsplit(".", 1)[0]
    inside, outside = set(), set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            for a in node.names:
                (inside if a.name.split(".")[0] == "addon" else outside).add(a.name if a.name.startswith("addon")
                                                                            else a.name.split(".")[0])
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = package.split(".")
                base = base[:len(base) - (node.level - 1)]
                mod = ".".join(base + ([node.module] if node.module else []))
            else:
                mod = node.module
            if mod.split(".")[0] != "addon":
                outside.add(mod.split(".")[0])
                continue
            for a in node.names:                         # a submodule imported by name is an edge to it
                sub = f"{mod}.{a.name}"
                inside.add(sub if sub in MODULES else mod)
    return {m for m in inside if m in MODULES and m != name}, outside


GRAPH = {m: _imports(m, p) for m, p in MODULES.items()}


def layer_of(module):
    best = max((p for p in LAYERS if module == p or module.startswith(p + ".")), key=len)
    return LAYERS[best]


def test_every_module_has_a_layer():
    assert all(any(m == p or m.startswith(p + ".") for p in LAYERS) for m in MODULES)
    assert "addon.blender.animation.target" in MODULES and "addon.problems" in MODULES   # the rules see the tree


@pytest.mark.parametrize("module", sorted(MODULES))
def test_imports_run_down_the_layers(module):
    up = sorted(m for m in GRAPH[module][0] if layer_of(m) > layer_of(module))
    assert not up, f"{module} (layer {layer_of(module)}) imports {up} from a higher layer"


def test_the_library_never_imports_the_ui_or_the_cli():
    lib = [m for m in MODULES if m.startswith(("addon.blender", "addon.core", "addon.render"))]
    bad = {m: sorted(i for i in GRAPH[m][0] if i.startswith(("addon.ui", "addon.cli")) or i == "addon")
           for m in lib}
    assert not {m: v for m, v in bad.items() if v}


def test_no_import_cycles():
    index, low, stack, on, cycles = {}, {}, [], set(), []

    def visit(v):                                        # Tarjan's strongly connected components
        index[v] = low[v] = len(index)
        stack.append(v)
        on.add(v)
        for w in GRAPH[v][0]:
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            comp = []
            while True:
                w = stack.pop()
                on.discard(w)
                comp.append(w)
                if w == v:
                    break
            if len(comp) > 1:
                cycles.append(sorted(comp))
    for v in sorted(GRAPH):
        if v not in index:
            visit(v)
    assert not cycles


@pytest.mark.parametrize("module", sorted(m for m in MODULES if m.startswith(NO_BPY)))
def test_core_and_pictures_import_no_blender(module):
    assert not GRAPH[module][1] & set(BLENDER_MODULES), f"{module} imports {GRAPH[module][1] & set(BLENDER_MODULES)}"


def test_modules_stay_short_and_folders_small():
    long = {m: n for m, p in MODULES.items() if (n := sum(1 for _ in open(p, encoding="utf-8"))) > 300}
    assert not long, long
    for folder, _, names in os.walk(ROOT):
        if "__pycache__" in folder or os.path.relpath(folder, ROOT).startswith("core"):
            continue
        count = sum(1 for n in names if n.endswith(".py") and n != "__init__.py")
        assert count <= 12, f"{folder} holds {count} modules"


def test_the_twin_marker_has_one_home():
    spelled = [m for m, p in MODULES.items() if re.search(r"[\"']qflight_twin(_of)?[\"']", open(p).read())]
    assert spelled == ["addon.blender.animation.twin_marks"]


def test_one_cli_error():
    defined = [m for m, p in MODULES.items() if re.search(r"^class CliError\b", open(p).read(), re.M)]
    assert defined == ["addon.cli.errors"]


def _cli_sources():
    return {m: p for m, p in MODULES.items() if m == "addon.cli" or m.startswith("addon.cli.")}


def test_the_cli_calls_the_operations_not_the_operators():
    """The CLI runs the product through ``addon.blender.operations`` (results as values): never
    through ``bpy.ops.qflight``, and it reads no ``settings.last_*`` figure of the Flight tab."""
    found = []
    for m, p in _cli_sources().items():
        tree = ast.parse(open(p, encoding="utf-8").read())
        for node in ast.walk(tree):
            if isinstance(node, ast.Attribute):
                if node.attr == "qflight" and isinstance(node.value, ast.Attribute) and node.value.attr == "ops":
                    found.append(f"{m}:{node.lineno}: bpy.ops.qflight")
                if node.attr.startswith("last_") and isinstance(node.ctx, ast.Load):
                    found.append(f"{m}:{node.lineno}: .{node.attr}")
            elif isinstance(node, ast.Call) and isinstance(node.func, ast.Name) and node.func.id == "getattr" \
                    and len(node.args) > 1 and isinstance(node.args[1], ast.Constant) \
                    and str(node.args[1].value).startswith("last_"):
                found.append(f"{m}:{node.lineno}: getattr(..., {node.args[1].value!r})")
        text = open(p, encoding="utf-8").read()
        if re.search(r"ops\s*\.\s*qflight", text):
            found.append(f"{m}: ops.qflight in its text")
    assert _cli_sources() and not found, found


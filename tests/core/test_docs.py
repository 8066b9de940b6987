"""The documentation a user can reach: the README is a short landing page, the manual is in
docs/, every relative link in them leads somewhere, and the extension names its website."""

import os
import re
import tomllib

import pytest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
DOCS = os.path.join(ROOT, "docs")
README = os.path.join(ROOT, "README.md")
# Written by the settings generator (from the settings declarations, with a test of its own):
# a link to it is allowed before that file exists, and checked like any other once it does.
GENERATED = {os.path.join(DOCS, "settings.md")}

LINK = re.compile(r"\[[^\]]*\]\(([^)\s]+)\)")       # [text](target)
FENCE = re.compile(r"^(```|~~~).*?^\1", re.S | re.M)
TASK_PAGES = ("index", "flights", "bones", "spins-and-flips", "recorded-cameras", "compare",
              "clips-and-farms", "cli", "benchmarks", "architecture")


def pages():
    return [README] + sorted(os.path.join(DOCS, n) for n in os.listdir(DOCS) if n.endswith(".md"))


def read(path):
    with open(path, encoding="utf-8") as f:
        return f.read()


def slug(heading):
    """GitHub's anchor for a heading: lower case, punctuation dropped, spaces to hyphens."""
    text = re.sub(r"[`*_]", "", heading.strip().lower())
    return re.sub(r"[^\w\- ]", "", text).replace(" ", "-")


def anchors(path):
    text = FENCE.sub("", read(path))
    return {slug(m.group(1)) for m in re.finditer(r"^#{1,6}\s+(.+?)\s*#*$", text, re.M)}


def links(path):
    """(target path, anchor or None) for every relative link outside code blocks."""
    for target in LINK.findall(FENCE.sub("", read(path))):
        if re.match(r"[a-z][a-z0-9+.-]*:", target, re.I):       # https:, mailto:
            continue
        file_part, _, anchor = target.partition("#")
        dest = os.path.normpath(os.path.join(os.path.dirname(path), file_part)) if file_part else path
        yield target, dest, anchor or None


def test_the_task_pages_exist():
    missing = [n for n in TASK_PAGES if not os.path.isfile(os.path.join(DOCS, n + ".md"))]
    assert not missing


@pytest.mark.parametrize("page", pages(), ids=lambda p: os.path.relpath(p, ROOT))
def test_every_relative_link_points_at_an_existing_file(page):
    broken = []
    for target, dest, anchor in links(page):
        if dest in GENERATED and not os.path.exists(dest):
            continue
        if not os.path.exists(dest):
            broken.append(f"{target}: no such file")
        elif anchor and dest.endswith(".md") and anchor not in anchors(dest):
            broken.append(f"{target}: no heading #{anchor}")
    assert not broken, f"{os.path.relpath(page, ROOT)}: {broken}"


def test_index_links_every_page_of_the_manual():
    linked = {dest for _, dest, _ in links(os.path.join(DOCS, "index.md"))}
    unlinked = [p for p in pages()[1:] if p not in linked and not p.endswith("index.md")]
    assert not unlinked
    assert os.path.join(DOCS, "settings.md") in linked


def test_readme_is_a_short_landing_page():
    lines = read(README).splitlines()
    assert len(lines) < 200
    long = [(i + 1, len(line)) for i, line in enumerate(lines) if len(line) > 200]
    assert not long, f"README lines over 200 characters: {long}"
    text = "\n".join(lines)
    assert "make demo" in text and "make test" in text          # .ci/run is "exactly the README's test command"


def test_text_the_tests_cite_is_where_they_say():
    cited = {
        "compare.md": ["within the margin (default 5°) of ±90°", "Verdicts mention jumps above 0.05°/frame"],
        "cli.md": ["progress goes to stderr"],
        "flights.md": ["carried over as the equivalent `delta_rotation_quaternion`"],
    }
    for name, quotes in cited.items():
        text = read(os.path.join(DOCS, name))
        assert not [q for q in quotes if q not in text], name


def test_manifest_names_a_website():
    with open(os.path.join(ROOT, "blender_manifest.toml"), "rb") as f:
        manifest = tomllib.load(f)
    assert re.fullmatch(r"https://\S+", manifest.get("website", ""))

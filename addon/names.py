"""One-line answers about names: an unknown name with suggestions, a list of names cut to fit,
long text cut to fit (plain Python).

``unknown_name("object", "--object", "camera", names)`` answers::

    --object 'camera': no such object; did you mean 'Camera'? (12 other objects)

never the whole list: at most three suggestions (a different letter case first, then
the closest spellings by :mod:`difflib`), the count of the others, and the whole
sentence within ``limit`` characters however long the names are.

Every list of names a message shows (what is accepted, the animated bones, the words not
understood) goes through :func:`cut_list`: whole names, as many as fit, then ``and N more``::

    'x' is not a sample; accepted: gimbal_dive, barrel_roll, flythrough and 5 more
"""

import difflib
import os

__all__ = ["unknown_name", "suggestions", "shorten", "shorten_path", "cut_list", "names_line", "not_accepted"]

ELLIPSIS = "…"


def shorten(text, width):
    """``text`` cut in the middle with an ellipsis to at most ``width`` characters (the end kept longer)."""
    text = str(text)
    if len(text) <= width:
        return text
    if width <= 1:
        return ELLIPSIS[:width]
    tail = (width - 1) * 3 // 5            # the end (a file name, an extension) says more than the start
    return text[:width - 1 - tail] + ELLIPSIS + text[len(text) - tail:]


def shorten_path(path, width):
    """``path`` within ``width`` characters: its folders cut in the middle, the file name kept whole if it fits."""
    path = str(path)
    if len(path) <= width:
        return path
    end = os.sep if path.endswith(os.sep) and len(path) > 1 else ""        # "folder/" stays a folder
    head, name = os.path.split(path[:len(path) - len(end)])
    name += end
    if head and len(name) + 1 + 8 <= width:          # room for some of the folders, "…" and "/"
        return shorten(head, width - len(name) - 1) + os.sep + name
    return shorten(path, width)


def suggestions(name, names, n=3):
    """The names closest to ``name``, best first: the same letters in another case, then close spellings.

    Compared case-folded, so a name differing only in case scores 1.0 and comes first."""
    folded = {}
    for x in dict.fromkeys(str(x) for x in names if str(x) != name):
        folded.setdefault(x.casefold(), []).append(x)
    out = []
    for key in difflib.get_close_matches(str(name).casefold(), list(folded), n=n, cutoff=0.6):
        out.extend(folded[key])
    return out[:n]


def _plural(kind, count):
    if count == 1:
        return kind
    return kind[:-1] + "ies" if kind.endswith("y") and kind[-2:-1] not in "aeiou" else kind + "s"


def cut_list(names, width, kind="name", sep=", "):
    """``names`` joined by ``sep`` in at most ``width`` characters: as many whole names as fit, in
    their order, then `` and N more`` for the rest (``'orbit, flythrough and 6 more'``).

    A name is never cut: when not even the first one fits beside its `` and N more``, the names
    are counted instead (``'8 samples'``, of ``kind``). Never longer than ``width``."""
    items = [str(n) for n in names]
    whole = sep.join(items)
    if len(whole) <= width:
        return whole
    total, shown, used = len(items), 0, 0
    for k, item in enumerate(items[:-1], 1):         # all of them did not fit
        used += len(item) + (len(sep) if k > 1 else 0)
        if used + len(f" and {total - k} more") > width:
            break                                    # longer with every name: none further fits
        shown = k
    if shown:
        return sep.join(items[:shown]) + f" and {total - shown} more"
    return shorten(f"{total} {_plural(kind, total)}", width)


def names_line(head, names, tail="", limit=200, kind="name"):
    """``head`` + :func:`cut_list` of ``names`` + ``tail`` in at most ``limit`` characters: the list
    gets the room the two leave (where that is under 40 and the list must be cut, ``head`` is cut in
    the middle to make room)."""
    names = [str(n) for n in names]
    room = limit - len(head) - len(tail)
    listed = cut_list(names, room, kind)
    if room < 40 and len(listed) < len(", ".join(names)):
        head = shorten(head, max(limit - len(tail) - 40, limit // 3))
        listed = cut_list(names, limit - len(head) - len(tail), kind)
    return shorten(head + listed + tail, limit)


def _article(kind):
    return "an" if kind[:1].lower() in "aeiou" else "a"


def not_accepted(value, kind, accepted, option="", limit=200):
    """``--method 'LERP' is not a method; accepted: SLERP, SQUAD`` in at most ``limit`` characters:
    the value given (cut in the middle when long), what it is not, and :func:`cut_list` of ``accepted``."""
    head = f"{option} " if option else ""
    said = f" is not {_article(kind)} {kind}; accepted: "
    given = shorten(repr(str(value)), max(min(62, limit - len(head) - len(said) - 40), 8))
    return names_line(head + given + said, accepted, limit=limit, kind=kind)


def _quoted(names):
    q = [repr(x) for x in names]
    return q[0] if len(q) == 1 else ", ".join(q[:-1]) + " or " + q[-1]


def unknown_name(kind, option, name, names, limit=200):
    """One sentence of at most ``limit`` characters: ``name`` (given as ``option``) is no ``kind`` here.

    ``names``: the names there are. The closest (up to three) are suggested, the others are
    counted; names too long for the line are cut in the middle (``shorten``).
    """
    pool = list(dict.fromkeys(str(x) for x in names))
    name = str(name)
    best = suggestions(name, pool)
    # Whole suggestions can be copied: drop some before cutting them; cut the given name first.
    tries = [(k, sw, gw) for sw in (64, 40, 24) for k in range(len(best), 0, -1) for gw in (64, 24)]
    text = ""
    for k, sw, gw in tries + [(0, 0, gw) for gw in (64, 24, 12)]:
        shown = best[:k]
        others = len([x for x in pool if x not in shown and x != name])
        text = f"{option} {shorten(name, gw)!r}: no such {kind}"
        if shown:
            text += f"; did you mean {_quoted([shorten(x, sw) for x in shown])}?"
            if others:
                text += f" ({others} other {_plural(kind, others)})"
        elif others and len(pool) <= 6:                  # a few: name them all
            text += f"; accepted: {', '.join(repr(shorten(x, sw or 24)) for x in pool if x != name)}"
        elif others:
            text += f"; none of the {others} {_plural(kind, others)} has a similar name"
        else:
            text += f"; there are no {_plural(kind, 2)}"
        if len(text) <= limit:
            return text
    return shorten(text, limit)

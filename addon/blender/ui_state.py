"""What the Flight tab shows, worked out once per change and never per redraw.

A panel redraws on every mouse move over the sidebar, so :mod:`.ui` reads only
simple properties and these caches. Each cache entry is keyed by a cheap
fingerprint of what it depends on (the comparison record's text; the action,
rotation mode, bake state and key poses), so the JSON is parsed and the F-curves
are read again only when one of those changed.
"""

import json

import numpy as np

from .gimbal import near_gimbal_lock

__all__ = ["ComparisonView", "comparison_view", "gimbal_warning", "clear"]

_comparisons = {}       # object pointer -> (record text, ComparisonView)
_gimbal = {}            # object pointer -> (fingerprint, warning or None)


class ComparisonView:
    """The comparison record as the tab shows it: table rows, verdicts, messages."""

    HEAD = ("Twin", "Peak °/fr", "Key jump", "Gimbal fr")

    def __init__(self, rows=(), verdicts=(), warnings=(), problem=None):
        self.rows = tuple(rows)                    # (twin, peak, key jump, gimbal frames) as text
        self.verdicts = tuple(verdicts)
        self.warnings = tuple(warnings)            # the record's own warnings, when it has any
        self.problem = problem                     # the record could not be read: why


def _number(m, key, fmt="{:.2f}"):
    value = m.get(key)
    return fmt.format(value) if isinstance(value, (int, float)) else "–"


def _parse(text):
    try:
        doc = json.loads(text)
        twins = doc["twins"]
        rows, verdicts = [], []
        for kind, m in twins.items():
            name = kind if kind in ("SLERP", "SQUAD") else kind.title()
            gimbal = _number(m, "gimbal_frame_count", "{:d}") if kind == "EULER" else "–"
            rows.append((name, _number(m, "peak_speed_deg_per_frame"),
                         _number(m, "max_key_velocity_jump_deg_per_frame"), gimbal))
            if m.get("verdict"):
                verdicts.append(str(m["verdict"]))
        warnings = [str(w) for w in doc.get("warnings", ())]
        return ComparisonView(rows, verdicts, warnings)
    except (ValueError, KeyError, TypeError, AttributeError) as exc:
        return ComparisonView(problem=f"The stored comparison cannot be read ({exc.__class__.__name__}): "
                                      "run Compare again")


def comparison_view(obj):
    """The parsed comparison of ``obj`` (None when it has none), parsed once per record."""
    text = obj.qflight.comparison
    if not text:
        return None
    key = obj.as_pointer()
    hit = _comparisons.get(key)
    if hit is None or hit[0] != text:
        hit = _comparisons[key] = (text, _parse(text))
    return hit[1]


def _fingerprint(obj):
    s = obj.qflight
    ad = obj.animation_data
    action = ad.action if ad is not None else None
    n = len(s.keys)
    poses = np.empty(5 * n, dtype=np.float32)
    if n:
        frames, rot = np.empty(n, dtype=np.float32), np.empty(4 * n, dtype=np.float32)
        s.keys.foreach_get("frame", frames)
        s.keys.foreach_get("rotation", rot)
        poses = np.concatenate([frames, rot])
    return (action.as_pointer() if action is not None else 0, obj.rotation_mode, s.is_baked,
            s.original_action.as_pointer() if s.original_action is not None else 0,
            s.original_rotation_mode, poses.tobytes())


def gimbal_warning(obj):
    """:func:`.gimbal.near_gimbal_lock` of ``obj``, read again only when its fingerprint changes."""
    key, fp = obj.as_pointer(), _fingerprint(obj)
    hit = _gimbal.get(key)
    if hit is None or hit[0] != fp:
        hit = _gimbal[key] = (fp, near_gimbal_lock(obj))
    return hit[1]


def clear():
    """Forget every cached entry (on unregister, and when a file is loaded)."""
    _comparisons.clear()
    _gimbal.clear()

"""Verdicts: the plain sentences said about a comparison, derived from its figures.

The one place where figures become words. The comparison record, its export
(JSON/CSV), the Flight panel, the clip and the report all show these sentences, so
they can never disagree with the numbers beside them.
"""

__all__ = ["KEY_JUMP_DEG_PER_FRAME", "DETOUR_RATIO", "SHRUNK_NORM", "OFF_SQUAD_DEG",
           "SHORT_RATIO", "verdict", "with_verdicts"]

# A speed jump at a key smaller than this (°/frame) is not mentioned: Blender's smooth
# Bezier curves measure ≈ 0.001 from float32 evaluation alone.
KEY_JUMP_DEG_PER_FRAME = 0.05
# Turning this many times the key-to-key geodesic or more is called a detour.
DETOUR_RATIO = 1.05
# Turning this fraction of the user's turn or less is called short of it.
SHORT_RATIO = 0.95
# A native quaternion interpolated this short or shorter is said to shrink.
SHRUNK_NORM = 0.99
# Farther than this (°) from the SQUAD twin is mentioned.
OFF_SQUAD_DEG = 0.01


def verdict(label, m, euler=False):
    """One plain sentence about a twin's figures ``m`` (a :func:`flight_metrics` dict).

    Gimbal lock only matters, and is only mentioned, for a twin that interpolates
    Euler angles (``euler``).
    """
    parts = []
    if euler and m.get("gimbal_frame_count"):
        n = m["gimbal_frame_count"]
        parts.append(f"{n} frame{'s' if n != 1 else ''} near gimbal lock")
    parts.append(f"peak speed {m['peak_speed_deg_per_frame']:.1f}°/frame at frame {m['peak_speed_frame']:g}")
    jump = m.get("max_key_velocity_jump_deg_per_frame", 0.0)
    if jump > KEY_JUMP_DEG_PER_FRAME:
        parts.append(f"speed jumps by up to {jump:.2f}°/frame at keys")
    else:
        parts.append("no speed jumps at keys")
    if m.get("travel_ratio", 1.0) > DETOUR_RATIO:
        parts.append(f"turns {100 * (m['travel_ratio'] - 1):.0f}% farther than needed")
    elif m.get("travel_ratio", 1.0) < SHORT_RATIO and m.get("user_turn_deg", 0.0) > m.get("geodesic_key_to_key_deg", 0.0):
        parts.append(f"turns {m['travelled_deg']:.0f}° where the animation turns {m['user_turn_deg']:.0f}°")
    if m.get("min_quaternion_norm", 1.0) < SHRUNK_NORM:
        parts.append(f"|q| shrinks to {m['min_quaternion_norm']:.2f} between keys")
    if m.get("max_deviation_from_squad_deg", 0.0) > OFF_SQUAD_DEG:
        parts.append(f"up to {m['max_deviation_from_squad_deg']:.1f}° off the SQUAD path")
    return f"{label}: " + ", ".join(parts)


def with_verdicts(metrics, labels):
    """``metrics`` (kind -> figures) with each twin's ``verdict`` sentence added.

    ``labels`` maps kind -> the twin's label; the kind ``'EULER'`` is the Euler twin.
    Returns a new dict, kind order kept.
    """
    return {k: dict(m, verdict=verdict(labels[k], m, euler=(k == "EULER"))) for k, m in metrics.items()}

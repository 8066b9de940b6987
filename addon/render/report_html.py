"""The HTML report: one self-contained folder that opens offline (no bpy, no network).

Written for animators: the clip with a speed plot that follows it, the verdicts in
words, the figures, the key poses as the user keyed them, the pictures with a line
saying how to read each, and the seed paper's claims as plain sentences.
"""

import html
import os

from .. import files

__all__ = ["write_report"]

_CSS = """
body{font:15px/1.45 system-ui,sans-serif;margin:2em auto;max-width:1100px;color:#222;padding:0 1em}
h1{font-size:1.6em;margin-bottom:.2em} h2{margin-top:1.6em;border-bottom:1px solid #ddd}
table{border-collapse:collapse;margin:.6em 0} td,th{border:1px solid #ccc;padding:.25em .6em;text-align:right}
th{background:#f3f3f3} td:first-child,th:first-child{text-align:left}
video,img{max-width:100%;border:1px solid #ccc} .verdict{margin:.2em 0} .muted{color:#666}
figure{margin:1em 0} figcaption{color:#444;font-size:.92em}
.swatch{display:inline-block;width:1.4em;height:.45em;margin:0 .35em 0 .9em;vertical-align:middle}
"""
_COLUMNS = (("peak_speed_deg_per_frame", "Peak speed (°/frame)", "{:.2f}"),
            ("peak_speed_frame", "at frame", "{:g}"),
            ("mean_speed_deg_per_frame", "Mean speed (°/frame)", "{:.2f}"),
            ("rms_acceleration_deg_per_frame2", "RMS accel. (°/frame²)", "{:.3f}"),
            ("max_key_velocity_jump_deg_per_frame", "Max jump at keys (°/frame)", "{:.2f}"),
            ("travel_ratio", "Travel / geodesic", "{:.3f}"),
            ("gimbal_frame_count", "Gimbal frames", "{:d}"),
            ("max_deviation_from_squad_deg", "Max off SQUAD (°)", "{:.2f}"))


def _cell(m, key, fmt):
    v = m.get(key)
    return "–" if v is None else fmt.format(v)


_PLOT_CAPTIONS = {
    "speed": "How fast each camera turns, frame by frame; dashed lines are the key poses.",
    "roll": "Horizon tilt (roll): how far each camera's picture is turned from level. An Euler camera near "
            "gimbal lock swings here although nobody keyed it.",
    "trace": "Where each camera looks, as a path on a globe: start, end, the key poses and the direction "
             "of travel.",
}
_MODES = {"QUATERNION": ("Quaternion", ("W", "X", "Y", "Z"), "{:.4f}"),
          "AXIS_ANGLE": ("Axis-angle", ("Angle (°)", "Axis X", "Axis Y", "Axis Z"), "{:.4f}")}
_DEFAULT_LABELS = {"EULER": "Euler (Blender)", "QUATERNION": "Quaternion (Blender)",
                   "SLERP": "SLERP (Quaternion Flight)", "SQUAD": "SQUAD (Quaternion Flight)"}


def _copy_in(folder, path, what):
    name = os.path.basename(path)
    if os.path.abspath(os.path.dirname(path)) != os.path.abspath(folder):
        files.copy_file(path, files.check_output(os.path.join(folder, name), what))
    return name


def _num(fmt, v):
    """``fmt.format(v)`` without a minus sign on a value that prints as zero."""
    text = fmt.format(v)
    return text[1:] if text.startswith("-") and not text.strip("-0.") else text


def _key_pose_table(key_poses):
    """Rows in the user's own rotation mode: Euler degrees in its order, quaternion, axis-angle."""
    e = html.escape
    mode = key_poses.get("mode", "QUATERNION")
    name, heads, fmt = _MODES.get(mode, (f"Euler {mode}", tuple(f"{a} (°)" for a in "XYZ"), "{:.2f}"))
    if mode == "AXIS_ANGLE":
        fmts = ("{:.2f}",) + (fmt,) * 3
    else:
        fmts = (fmt,) * len(heads)
    out = [f"<h2>Key poses</h2><p class=muted>As keyed, in the camera's own rotation mode: <b>{e(name)}</b>"
           f"{' (rotation order ' + e(mode) + ')' if mode not in _MODES else ''}; location in scene units.</p>"
           "<table id=keyposes><tr><th>Key</th><th>Frame</th><th>Location X</th><th>Y</th><th>Z</th>"
           + "".join(f"<th>{e(h)}</th>" for h in heads) + "</tr>"]
    for i, (f, loc, values) in enumerate(key_poses["rows"]):
        out.append(f"<tr><td>{i + 1}</td><td>{f:g}</td>" + "".join(f"<td>{_num('{:.3f}', v)}</td>" for v in loc)
                   + "".join(f"<td>{_num(fm, v)}</td>" for fm, v in zip(fmts, values)) + "</tr>")
    out.append("</table>")
    return out


def _fallback(key, c):
    """A sentence for a claim that carries no ``plain`` text of its own."""
    try:
        if key == "composition":
            return (f"Adding one turn to another takes {c['quaternion_product_multiplications']} multiplications "
                    f"with quaternions and {c['matrix_product_multiplications']} with rotation matrices.")
        if key == "linmat" and c.get("pairs"):
            return (f"Blending two key orientations number by number as matrices gives no rotation: the "
                    f"result is off by up to {c['max_orthonormality_error']:.3f} and can squash the picture.")
        if key == "gimbal_lock":
            return (f"The Euler camera spends {c['euler_gimbal_frames']} frames near gimbal lock and turns at "
                    f"up to {c['euler_peak_speed_deg_per_frame']:.1f}°/frame.")
        if key == "compactness":
            return (f"A quaternion needs {c['quaternion_numbers']} numbers, a rotation matrix "
                    f"{c['matrix_numbers']}.")
    except KeyError:
        return None
    return None


def _claims(c):
    """The seed paper's claims as plain sentences (each claim's ``plain`` text)."""
    e = html.escape
    names = {"composition": "Composing rotations", "linmat": "Blending rotation matrices (LinMat)",
             "gimbal_lock": "Gimbal lock", "compactness": "Compactness"}
    out = ["<h2>What the seed paper claims, measured here</h2><ul id=claims>"]
    for key in ("composition", "linmat", "gimbal_lock", "compactness"):
        claim = c.get(key)
        text = claim and (claim.get("plain") or _fallback(key, claim))
        if text:
            method = f" <span class=muted>({e(claim['method'])})</span>" if claim.get("method") else ""
            out.append(f"<li><b>{names[key]}.</b> {e(text)}{method}</li>")
    out.append("</ul>")
    return out


def _smoothing(s):
    """The smoothed flight against the recording itself (Compare with Smooth above 0)."""
    e = html.escape
    rows = [("Jitter (RMS angular acceleration), °/frame²", f"{s['jitter_before_deg_per_frame2']:.4f}",
             f"{s['jitter_after_deg_per_frame2']:.4f}"),
            ("Largest departure from the recording", "–",
             f"{s['max_departure_deg']:.3f}° at frame {s['max_departure_frame']:g}"),
            ("Rotation keys per channel", f"{s['recorded_poses']} recorded poses", f"{s['rotation_keys']}")]
    return [f"<h2>Smoothed recording</h2><p class=muted>Smooth {s['smooth_deg']:g}°: the smoothed flight "
            f"(<b>{e(s['smoothed_twin'])}</b>) against the recording itself (<b>{e(s['recording_twin'])}</b>, "
            "which passes through every recorded pose).</p><table id=smoothing><tr><th></th><th>Recording</th>"
            "<th>Smoothed</th></tr>"] + [f"<tr><td>{e(a)}</td><td>{e(b)}</td><td>{e(c)}</td></tr>" for a, b, c in rows] \
        + ["</table>"]


def write_report(folder, doc, clip_path=None, plot_paths=(), key_poses=None, title="Quaternion Flight",
                 speeds=None, clip=None, labels=None):
    """Write ``folder/index.html``: clip, synchronized speed plot, verdicts, figures,
    key poses, pictures and the seed's claims.

    Parameters
    ----------
    doc : dict, the comparison record (``addon.blender.output.metrics_files.comparison_document``)
    clip_path : str or None, the MP4 (copied into ``folder``, so the report travels as one piece)
    plot_paths : PNG pictures, shown with captions (``<base>_speed/roll/trace.png``)
    key_poses : dict ``{"mode": rotation mode, "rows": [(frame, (x, y, z), values), ...]}``, the
        values in the user's own units (Euler degrees, quaternion, axis-angle with the angle in degrees)
    speeds : ``(frames (n,), dict kind -> (n,) °/frame)`` for the synchronized plot, or None
    clip : dict ``first``, ``frames``, ``fps``: which scene frames the clip shows, at what rate
    labels : dict kind -> name (default: the method names)

    Returns the path of ``index.html``. Every file is written atomically.
    """
    from .report_plot import SYNC_SCRIPT, speed_svg

    os.makedirs(files.check_output(folder, "the report folder", folder=True), exist_ok=True)
    e = html.escape
    labels = labels or {k: _DEFAULT_LABELS.get(k, k.title()) for k in doc["twins"]}
    parts = [f"<!doctype html><html lang=en><head><meta charset=utf-8><title>{e(title)}</title>"
             f"<style>{_CSS}</style></head><body>",
             f"<h1>{e(title)}</h1><p class=muted>Flight of <b>{e(doc['source'])}</b>: "
             f"{len(doc['key_frames'])} key poses from frame {doc['key_frames'][0]:g} to "
             f"{doc['key_frames'][-1]:g}, compared four ways: Blender's own Euler and quaternion "
             "interpolation, and Quaternion Flight's SLERP and SQUAD.</p>"]
    if clip_path:
        name = _copy_in(folder, clip_path, "the report's clip")
        parts.append(f"<h2>Comparison clip</h2><video id=clip src='{e(name)}' controls muted playsinline "
                     "preload=auto width=960></video><p class=muted>Duration: <span id=duration>…</span> s "
                     "(<span id=size>…</span>)</p><script>var v=document.getElementById('clip');"
                     "v.addEventListener('loadedmetadata',function(){document.getElementById('duration')"
                     ".textContent=v.duration.toFixed(3);document.getElementById('size').textContent="
                     "v.videoWidth+'×'+v.videoHeight});</script>")
    if speeds is not None:
        parts.append(speed_svg(speeds[0], speeds[1], labels, doc["key_frames"], clip if clip_path else None))
        if clip_path and clip:
            parts.append("<p class=muted>The black line follows the video; click the plot to jump there.</p>"
                         + SYNC_SCRIPT)
    parts.append("<h2>Verdicts</h2>")
    parts += [f"<p class=verdict>{e(m['verdict'])}</p>" for m in doc["twins"].values()]
    if "smoothing" in doc:
        parts += _smoothing(doc["smoothing"])
    parts.append("<h2>Figures</h2><table id=figures><tr><th>Camera</th>"
                 + "".join(f"<th>{e(h)}</th>" for _, h, _ in _COLUMNS) + "</tr>")
    for kind, m in doc["twins"].items():
        parts.append(f"<tr data-twin={kind}><td>{e(labels.get(kind, kind))}</td>" + "".join(
            f"<td>{_cell(m, k, f) if k != 'gimbal_frame_count' or kind == 'EULER' else '–'}</td>"
            for k, _, f in _COLUMNS) + "</tr>")
    parts.append("</table><p class=muted>Measured from what Blender evaluates for each camera, "
                 f"{doc['samples_per_frame']} samples per frame.</p>")
    if key_poses:
        if not isinstance(key_poses, dict):                  # (frame, location, quaternion) rows
            key_poses = {"mode": "QUATERNION", "rows": list(key_poses)}
        parts += _key_pose_table(key_poses)
    if plot_paths:
        parts.append("<h2>Pictures</h2>")
        for p in plot_paths:
            name = _copy_in(folder, p, "the report's plot")
            kind = os.path.splitext(name)[0].rsplit("_", 1)[-1]
            cap = _PLOT_CAPTIONS.get(kind, "")
            parts.append(f"<figure><img src='{e(name)}' alt='{e(cap or name)}'><figcaption>{e(cap)}"
                         "</figcaption></figure>")
    parts += _claims(doc["seed_claims"])
    parts.append("</body></html>")
    return files.write_text(files.check_output(os.path.join(folder, "index.html"), "the report"), "\n".join(parts))

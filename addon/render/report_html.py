"""The HTML report: one self-contained folder that opens offline (no bpy, no network)."""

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


def write_report(folder, doc, clip_path=None, plot_paths=(), key_poses=(), title="Quaternion Flight"):
    """Write ``folder/index.html`` with the clip, plots, metrics, key poses and seed claims.

    ``doc`` is the comparison record (``addon.blender.report.comparison_document``);
    the clip and plots are copied into the folder so that it travels as one piece.
    Returns the path of ``index.html``. Every file is written atomically.
    """
    os.makedirs(files.check_output(folder, "the report folder", folder=True), exist_ok=True)
    e = html.escape
    parts = [f"<!doctype html><html lang=en><head><meta charset=utf-8><title>{e(title)}</title>"
             f"<style>{_CSS}</style></head><body>",
             f"<h1>{e(title)}</h1><p class=muted>Flight of <b>{e(doc['source'])}</b>: "
             f"{len(doc['key_frames'])} key poses, Euler order {e(doc['euler_order'])}, "
             f"{doc['samples_per_frame']} samples per frame.</p>"]
    if clip_path:
        name = os.path.basename(clip_path)
        if os.path.abspath(os.path.dirname(clip_path)) != os.path.abspath(folder):
            files.copy_file(clip_path, files.check_output(os.path.join(folder, name), "the report's clip"))
        parts.append(f"<h2>Comparison clip</h2><video id=clip src='{e(name)}' controls muted playsinline "
                     "preload=auto width=960></video><p class=muted>Duration: <span id=duration>…</span> s "
                     "(<span id=size>…</span>)</p><script>var v=document.getElementById('clip');"
                     "v.addEventListener('loadedmetadata',function(){document.getElementById('duration')"
                     ".textContent=v.duration.toFixed(3);document.getElementById('size').textContent="
                     "v.videoWidth+'×'+v.videoHeight});</script>")
    parts.append("<h2>Verdicts</h2>")
    parts += [f"<p class=verdict>{e(m['verdict'])}</p>" for m in doc["twins"].values()]
    parts.append("<h2>Metrics</h2><table><tr><th>Twin</th>"
                 + "".join(f"<th>{e(h)}</th>" for _, h, _ in _COLUMNS) + "</tr>")
    for kind, m in doc["twins"].items():
        label = kind if kind in ("SLERP", "SQUAD") else kind.title()
        parts.append(f"<tr><td>{e(label)}</td>" + "".join(
            f"<td>{_cell(m, k, f) if k != 'gimbal_frame_count' or kind == 'EULER' else '–'}</td>"
            for k, _, f in _COLUMNS) + "</tr>")
    parts.append("</table><p class=muted>Measured from what Blender evaluates for each twin.</p>")
    if plot_paths:
        parts.append("<h2>Plots</h2>")
        for p in plot_paths:
            name = os.path.basename(p)
            if os.path.abspath(os.path.dirname(p)) != os.path.abspath(folder):
                files.copy_file(p, files.check_output(os.path.join(folder, name), "the report's plot"))
            parts.append(f"<p><img src='{e(name)}' alt='{e(name)}'></p>")
    if key_poses:
        parts.append("<h2>Key poses</h2><table><tr><th>Frame</th><th>Location</th><th>Rotation (w, x, y, z)</th></tr>")
        for f, loc, q in key_poses:
            parts.append(f"<tr><td>{f:g}</td><td>{', '.join(f'{v:.2f}' for v in loc)}</td>"
                         f"<td>{', '.join(f'{v:.4f}' for v in q)}</td></tr>")
        parts.append("</table>")
    c = doc["seed_claims"]
    comp, lin, cmp_ = c["composition"], c["linmat"], c["compactness"]
    parts.append("<h2>The seed paper's claims, measured</h2><ul>")
    parts.append(f"<li>Composing rotations: a quaternion product takes {comp['quaternion_product_multiplications']} "
                 f"multiplications and {comp['quaternion_product_additions']} additions, a 3×3 matrix product "
                 f"{comp['matrix_product_multiplications']} and {comp['matrix_product_additions']}; in numpy here "
                 f"{comp['quaternion_product_ns_per_pair']:.0f} ns against {comp['matrix_product_ns_per_pair']:.0f} ns "
                 "per pair.</li>")
    if lin.get("pairs"):
        parts.append(f"<li>Linear matrix interpolation (LinMat) leaves the rotation group: (M0 + M1)/2 of the key "
                     f"poses is off orthonormal by up to {lin['max_orthonormality_error']:.3f} (Frobenius), with "
                     f"determinant down to {lin['min_determinant']:.3f}.</li>")
    if "gimbal_lock" in c:
        g = c["gimbal_lock"]
        parts.append(f"<li>Gimbal lock: the Euler twin spends {g['euler_gimbal_frames']} frames near it and peaks at "
                     f"{g['euler_peak_speed_deg_per_frame']:.1f}°/frame, "
                     f"{g['peak_speed_ratio_euler_to_squad']:.1f}× SQUAD's peak.</li>")
    parts.append(f"<li>Compactness: {cmp_['quaternion_numbers']} numbers and {cmp_['quaternion_constraints']} "
                 f"constraint ({e(cmp_['constraint_quaternion'])}) against {cmp_['matrix_numbers']} and "
                 f"{cmp_['matrix_constraints']} ({e(cmp_['constraints_matrix'])}).</li></ul>")
    parts.append("</body></html>")
    return files.write_text(files.check_output(os.path.join(folder, "index.html"), "the report"), "\n".join(parts))

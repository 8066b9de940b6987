"""The report's speed plot: an inline SVG that follows the clip and seeks it (no bpy).

The plot shows each twin's angular speed at every whole frame, the key frames, and
the part of the flight the clip covers. A cursor follows the video while it plays or
is scrubbed, a readout beside it prints each twin's speed at that frame, and a click
on the plot moves the video to the frame clicked. ``index.html#frame=37`` opens the
report at frame 37.
"""

import html
import json

import numpy as np

__all__ = ["speed_svg", "SYNC_SCRIPT"]

_W, _H, _L, _R, _T, _B = 960, 320, 58, 944, 34, 286
_COLORS = {"EULER": "#d9332a", "QUATERNION": "#f2990d", "SLERP": "#3373d9", "SQUAD": "#26a64d"}


def _nice_step(span, target=6):
    raw = span / target
    mag = 10 ** np.floor(np.log10(raw)) if raw > 0 else 1.0
    return next((m * mag for m in (1, 2, 2.5, 5, 10) if m * mag >= raw), 10 * mag)


def speed_svg(frames, speeds, labels, key_frames, clip=None):
    """SVG markup and the data the sync script needs.

    Parameters
    ----------
    frames : array_like, shape (n,), whole frames
    speeds : dict kind -> array_like, shape (n,), °/frame at each frame
    labels : dict kind -> name
    key_frames : array_like, shape (K,)
    clip : dict with ``first`` (the clip's first scene frame), ``frames`` (its length) and
        ``fps`` (frames per second, ``fps / fps_base``), or None without a clip
    """
    e = html.escape
    f = np.asarray(frames, dtype=np.float64)
    t0, t1 = float(f[0]), float(f[-1]) if f[-1] > f[0] else float(f[0]) + 1
    vmax = max(float(np.max(v)) for v in speeds.values()) * 1.1 or 1.0
    x = lambda t: _L + (np.asarray(t, dtype=np.float64) - t0) / (t1 - t0) * (_R - _L)   # noqa: E731
    y = lambda v: _B - np.asarray(v, dtype=np.float64) / vmax * (_B - _T)              # noqa: E731
    out = [f"<svg id=speedplot viewBox='0 0 {_W} {_H}' width='100%' role=img "
           "aria-label='Angular speed of each camera against frame' style='cursor:crosshair;max-width:960px'>",
           f"<rect x=0 y=0 width={_W} height={_H} fill='#fff'/>"]
    if clip:
        a, b = x(max(clip["first"], t0)), x(min(clip["first"] + clip["frames"] - 1, t1))
        out.append(f"<rect x={a:.1f} y={_T} width={max(b - a, 1):.1f} height={_B - _T} fill='#f4f7fb'/>")
    step = _nice_step(vmax)
    for v in np.arange(0, vmax, step):
        out.append(f"<line x1={_L} x2={_R} y1={y(v):.1f} y2={y(v):.1f} stroke='#e6e6e6'/>"
                   f"<text x={_L - 6} y={y(v) + 4:.1f} text-anchor=end font-size=12>{v:g}°</text>")
    tstep = max(_nice_step(t1 - t0), 1.0)
    for t in np.arange(np.ceil(t0 / tstep) * tstep, t1 + 1e-9, tstep):
        out.append(f"<text x={x(t):.1f} y={_B + 16} text-anchor=middle font-size=12>{t:g}</text>")
    out.append(f"<text x={_R} y={_H - 4} text-anchor=end font-size=12>Frame</text>"
               f"<text x={_L} y=14 font-size=13 font-weight=bold>Angular speed (°/frame)</text>")
    for i, k in enumerate(key_frames):
        out.append(f"<line class=key data-frame='{k:g}' x1={x(k):.1f} x2={x(k):.1f} y1={_T} y2={_B} "
                   f"stroke='#888' stroke-dasharray='4 4'/><text x={x(k):.1f} y={_T - 6} text-anchor=middle "
                   f"font-size=11 fill='#666'>key {i + 1}</text>")
    for kind, v in speeds.items():
        pts = " ".join(f"{a:.1f},{b:.1f}" for a, b in zip(x(f), y(v)))
        out.append(f"<polyline points='{pts}' fill=none stroke='{_COLORS.get(kind, '#222')}' stroke-width=2>"
                   f"<title>{e(labels[kind])}</title></polyline>")
    out.append(f"<line id=cursor x1={_L} x2={_L} y1={_T} y2={_B} stroke='#111' stroke-width=2 "
               f"visibility={'visible' if clip else 'hidden'}/>")
    out.append(f"<line x1={_L} x2={_L} y1={_T} y2={_B} stroke='#222'/><line x1={_L} x2={_R} y1={_B} y2={_B} "
               "stroke='#222'/></svg>")
    legend = " ".join(f"<span class=swatch style='background:{_COLORS.get(k, '#222')}'></span>{e(labels[k])}"
                      for k in speeds)
    data = {"t0": t0, "t1": t1, "left": _L, "right": _R, "frames": f.astype(int).tolist(),
            "speeds": {labels[k]: [round(float(s), 2) for s in v] for k, v in speeds.items()},
            "clip": clip}
    return ("<figure>" + "".join(out) + f"<figcaption>{legend}<br><span id=readout class=muted></span>"
            "</figcaption></figure>"
            f"<script type=application/json id=plotdata>{json.dumps(data)}</script>")


SYNC_SCRIPT = r"""<script>
(function(){
  var P = JSON.parse(document.getElementById('plotdata').textContent);
  var v = document.getElementById('clip'), svg = document.getElementById('speedplot');
  var cur = document.getElementById('cursor'), out = document.getElementById('readout');
  function xOf(f){ return P.left + (f - P.t0) / (P.t1 - P.t0) * (P.right - P.left); }
  function frameAt(t){                       // the scene frame the video shows at time t
    var i = Math.floor(t * P.clip.fps + 1e-6);
    return P.clip.first + Math.max(0, Math.min(P.clip.frames - 1, i));
  }
  function show(f){
    cur.setAttribute('x1', xOf(f)); cur.setAttribute('x2', xOf(f));
    cur.setAttribute('data-frame', f);
    cur.setAttribute('visibility', f >= P.t0 && f <= P.t1 ? 'visible' : 'hidden');   // off the plotted keys
    var i = P.frames.indexOf(f), parts = ['Frame ' + f];
    if (i >= 0) for (var k in P.speeds) parts.push(k + ': ' + P.speeds[k][i].toFixed(2) + '°/frame');
    out.textContent = parts.join(' · ');
  }
  function seek(f){
    f = Math.max(P.clip.first, Math.min(P.clip.first + P.clip.frames - 1, Math.round(f)));
    v.currentTime = (f - P.clip.first + 0.5) / P.clip.fps;     // the middle of the frame's time
    show(f);
  }
  if (!v || !P.clip) return;
  function tick(){ show(frameAt(v.currentTime)); if (!v.paused) requestAnimationFrame(tick); }
  ['timeupdate', 'seeked', 'seeking', 'play', 'loadedmetadata'].forEach(function(n){ v.addEventListener(n, tick); });
  svg.addEventListener('click', function(ev){
    var pt = svg.createSVGPoint(); pt.x = ev.clientX; pt.y = ev.clientY;
    var p = pt.matrixTransform(svg.getScreenCTM().inverse());
    seek(P.t0 + (p.x - P.left) / (P.right - P.left) * (P.t1 - P.t0));
  });
  var m = /frame=(-?\d+)/.exec(location.hash);
  if (m) { if (v.readyState >= 1) seek(+m[1]); else v.addEventListener('loadedmetadata', function(){ seek(+m[1]); }, {once: true}); }
  show(frameAt(0));
})();
</script>"""

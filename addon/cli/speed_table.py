"""The angular-speed table of the default sample flight, per method (what `make demo` measured first).

Takes the key poses of the ``gimbal_dive`` sample (a camera that dives and rolls
through 90° while turning, so its Euler 'XYZ' middle angle passes gimbal lock),
samples the orientation with Quaternion Flight's SLERP and SQUAD and with Blender's
own native interpolation (Euler F-curves with Bezier handles; the four independent
W/X/Y/Z curves of quaternion mode), and prints a table.

Run it with a bpy-wheel Python (``python -m addon.cli.speed_table``) or inside Blender
(``blender -b --python-exit-code 1 --python addon/cli/speed_table.py``).
"""

import os
import sys

import numpy as np

if __package__ in (None, ""):                        # blender --python addon/cli/speed_table.py
    sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))))

from addon import core  # noqa: E402
from addon.core.metrics import gimbal_frames, key_probe_times, key_velocity_jumps, speed_figures  # noqa: E402
from addon.samples.flights import gimbal_dive  # noqa: E402

GIMBAL_MARGIN_DEG = 5.0


def measure(step=0.25):
    """Rows of figures for each method on the gimbal dive: list of dicts."""
    from addon.blender.compare.native import native_orientations

    flight = gimbal_dive()
    kf, kq = flight.frames, flight.quaternions
    frames = core.sample_grid(kf, int(round(1 / step)))
    probes = key_probe_times(kf)
    # Each method evaluated at the samples, the keys and the one-sided probes around them.
    t = np.concatenate([frames, kf[1:-1], probes.ravel()])
    methods = {
        "SLERP (Quaternion Flight)": core.sample(kq, kf, t, "SLERP"),
        "SQUAD (Quaternion Flight)": core.sample(kq, kf, t, "SQUAD"),
        f"Euler {flight.euler_order} (Blender)": native_orientations(kf, kq, t, flight.euler_order),
        "Quaternion W/X/Y/Z (Blender)": native_orientations(kf, kq, t, "QUATERNION"),
    }
    n, j = len(frames), len(kf) - 2
    rows = []
    for name, q in methods.items():
        qs = q[:n]
        fig = speed_figures(qs, frames)
        fig["method"] = name
        fig["key_jump"] = float(key_velocity_jumps(q[n:n + j], q[n + j:].reshape(probes.shape + (4,)))[0].max()) \
            if j else 0.0
        fig["gimbal_frames"] = len(np.unique(np.round(gimbal_frames(qs, frames, flight.euler_order,
                                                                    GIMBAL_MARGIN_DEG))))
        rows.append(fig)
    return flight, rows


def format_table(flight, rows):
    lines = [f"Flight '{flight.name}': {flight.description}",
             f"{len(flight.frames)} key poses at frames {', '.join(f'{f:g}' for f in flight.frames)}; "
             f"sampled every 1/4 frame.",
             "",
             f"{'method':30s} {'peak °/fr':>9s} {'at frame':>8s} {'mean °/fr':>9s} "
             f"{'speed CV':>8s} {'key jump':>8s} {'gimbal fr':>9s}"]
    for r in rows:
        lines.append(f"{r['method']:30s} {r['peak']:9.2f} {r['peak_frame']:8.2f} {r['mean']:9.2f} "
                     f"{r['speed_cv']:8.3f} {r['key_jump']:8.3f} {r['gimbal_frames']:9d}")
    lines += ["",
              "peak/mean: angular speed in degrees per frame; speed CV: its standard deviation over",
              "its mean (0 = perfectly even); key jump: largest jump of the angular velocity at a",
              "key pose (°/frame, 0 where the curve is smooth); gimbal fr: frames within",
              f"{GIMBAL_MARGIN_DEG:g}° of the Euler {flight.euler_order} gimbal lock (middle angle ±90°)."]
    return "\n".join(lines)


def main():
    flight, rows = measure()
    print(format_table(flight, rows))
    return 0


if __name__ == "__main__":
    sys.exit(main())

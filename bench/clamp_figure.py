"""What Clamp Overshoot changes (numpy only): ``python bench/clamp_figure.py``.

Three flights, Shoemake's SQUAD (the default) against ``clamp=True``: how fast the camera
turns back along a segment (swinging past a pose and returning), and how far the two
curves are apart; and on random camera keys with steps up to 0.8 rad (even spacing),
how often the limits act and how far they move the curve.
"""

import os
import sys

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
from addon import core  # noqa: E402
from addon.core.squad import knot_velocities  # noqa: E402


def turn(steps):
    q = [np.array([1.0, 0, 0, 0])]
    for axis, deg in steps:
        q.append(core.multiply(q[-1], core.from_axis_angle(axis, np.radians(deg))))
    return np.array(q)


def backward(keys, kt, clamp):
    """Largest speed (degrees a frame) at which the camera turns *back* along a segment's
    chord: 0 when every segment keeps moving from its start pose towards its end pose."""
    ck = core.make_continuous(keys)
    worst = 0.0
    for i in range(len(kt) - 1):
        t = np.linspace(kt[i], kt[i + 1], 2001)
        w = core.angular_velocity(keys, kt, t, "SQUAD", clamp, body=True)      # rad/frame, body axes
        rel = core.multiply(core.conjugate(ck[i]), core.sample(keys, kt, t, "SQUAD", clamp))
        chord = core.log(core.multiply(core.conjugate(ck[i]), ck[i + 1]))[1:]
        along = core.rotate(rel, w) @ (chord / np.linalg.norm(chord))
        worst = max(worst, float(np.degrees(-along.min())))
    return worst


def main():
    cases = {
        "pan 60° right, then 50° back (10 + 10 frames)": (turn([([0, 0, 1], 60), ([0, 0, 1], -50)]), [0, 10, 20.0]),
        "70° in 1 frame, then 15° in 10 frames": (turn([([0, 0, 1], 70), ([0.3, 0, 1], 15), ([0, 0.3, 1], 65)]),
                                                 [0, 1, 11, 12.0]),
    }
    print("| flight | Shoemake's SQUAD turns back at | clamped | largest difference |")
    print("|---|---|---|---|")
    for name, (keys, kt) in cases.items():
        kt = np.array(kt)
        t = np.linspace(kt[0], kt[-1], 4001)
        diff = np.degrees(core.angle_between(core.sample(keys, kt, t, "SQUAD"),
                                             core.sample(keys, kt, t, "SQUAD", clamp=True))).max()
        print(f"| {name} | {backward(keys, kt, False):.2f}°/frame | {backward(keys, kt, True):.2f}°/frame | {diff:.2f}° |")
    rng = np.random.default_rng(2026)
    acts = knots = 0
    departs = []
    for _ in range(200):
        keys = turn([(rng.normal(size=3), np.degrees(rng.uniform(0, 0.8))) for _ in range(9)])
        kt = np.arange(10) * 12.0
        ck = core.make_continuous(keys)
        _, free = knot_velocities(ck, kt)
        _, lim = knot_velocities(ck, kt, clamp=True)
        acts += int(np.sum(np.abs(free - lim).max(1)[1:-1] > 1e-12))
        knots += 8
        t = np.linspace(kt[0], kt[-1], 1081)
        departs.append(np.degrees(core.angle_between(core.sample(keys, kt, t), core.sample(keys, kt, t, clamp=True))).max())
    print(f"\nRandom camera keys, steps up to 0.8 rad, 12 frames apart (200 flights of 10 keys): the limits act "
          f"at {acts / knots:.0%} of the inner keys; the clamped curve departs from Shoemake's by up to "
          f"{max(departs):.1f}° (median flight {np.median(departs):.1f}°).")


if __name__ == "__main__":
    main()

"""The flights of the rotation-key benchmark (numpy only): a fast dive, a gentle pan, a
long orbit on uneven key frames. Each gives ``(name, frames (K,), quaternions (K, 4))``."""

import numpy as np

from addon import core
from addon.samples.flights import gimbal_dive


def fast_dive():
    """The gimbal dive: 5 key poses, 96 frames, turning up to 8° a frame."""
    f = gimbal_dive()
    return "fast dive", f.frames, f.quaternions


def gentle_pan():
    """A layout pan: 5 key poses over 240 frames, 80° of heading, tilting down and up again."""
    frames = np.array([1.0, 61.0, 121.0, 181.0, 241.0])
    euler = np.radians([(85, 0, 0), (76, 0, 25), (82, 1, 40), (74, 0, 70), (84, -1, 80)])
    return "gentle pan", frames, core.from_euler(euler, "XYZ")


def long_orbit():
    """An orbit aimed at the subject: 9 key poses on uneven frames over 300 frames, 400°,
    rising and sinking as it goes round."""
    frames = np.array([1.0, 21.0, 61.0, 81.0, 131.0, 171.0, 201.0, 261.0, 301.0])
    ang = np.radians(np.interp(frames, [1, 301], [0, 400]) + 8 * np.sin(frames / 40))
    loc = np.stack([18 * np.cos(ang), 18 * np.sin(ang), 6 + 6 * np.sin(ang * 1.5)], axis=1)
    return "long orbit", frames, core.look_at(np.array([0.0, 0.0, 2.0]) - loc)


FLIGHTS = (fast_dive, gentle_pan, long_orbit)

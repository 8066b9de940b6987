"""Key poses of the sample flights (numpy only, no bpy).

A camera in Blender looks along its local −Z with local +Y up. In Euler 'XYZ' a
camera looking at the horizon has X = 90°; Z is then its heading and the middle angle
Y turns about the world Y axis, which after the X turn is the camera's view axis:
Y is its *roll*. At Y = ±90° the X and Z turns act about the same axis (gimbal lock).
"""

import numpy as np

from .. import core

__all__ = ["Flight", "FLIGHTS", "gimbal_dive", "barrel_roll", "flythrough", "orbit"]


class Flight:
    """Key poses of a camera flight.

    Attributes
    ----------
    name : str
    frames : ndarray, shape (K,), key frames
    locations : ndarray, shape (K, 3)
    quaternions : ndarray, shape (K, 4), key orientations (w, x, y, z)
    raw_quaternions : ndarray, shape (K, 4), as keyed (signs not made continuous)
    euler_order : str, the Euler order an animator would key it in
    key_mode : str, the rotation mode the sample camera is keyed in ('XYZ' ... or 'QUATERNION')
    description : str
    """

    def __init__(self, name, frames, locations, quaternions, euler_order, description, key_mode=None):
        self.name = name
        self.frames = np.asarray(frames, dtype=np.float64)
        self.locations = np.asarray(locations, dtype=np.float64)
        self.raw_quaternions = core.normalize(quaternions)
        self.quaternions = core.make_continuous(self.raw_quaternions)
        self.euler_order = euler_order
        self.key_mode = key_mode or euler_order
        self.description = description


def gimbal_dive():
    """The camera dives and rolls through 90° while turning: Euler 'XYZ' hits gimbal lock.

    Key poses as an animator would dial them in, (pitch-from-down, roll, heading) in
    degrees as Blender's 'XYZ' Euler; the key at frame 49 has roll exactly 90°, where
    Blender's own conversion folds heading into pitch (X 230°, Z 0°), so its Euler
    curves swing through a detour the camera never had to make.
    """
    frames = [1, 25, 49, 73, 97]
    euler_deg = [(90, 0, 0), (70, 40, 90), (50, 90, 180), (40, 130, 270), (35, 160, 330)]
    locations = [(0, -30, 12), (8, -18, 10), (14, -4, 7), (12, 10, 4), (4, 20, 3)]
    q = core.from_euler(np.radians(euler_deg), "XYZ")
    return Flight("gimbal_dive", frames, locations, q, "XYZ", gimbal_dive.__doc__.splitlines()[0])


def barrel_roll():
    """A barrel roll keyed in quaternion mode: 200° of roll between consecutive poses.

    Each key is stored as its own quaternion (the roll's half angle, so consecutive keys
    fall in opposite hemispheres): Blender's per-channel W/X/Y/Z curves then take the
    long way round, through shrunken quaternions, while SLERP and SQUAD take the
    shortest arc between the poses. More than 180° between two keys is ambiguous for
    any method that interpolates orientations; key the roll every 90° to mean it.
    """
    frames = [1, 31, 61, 91]
    roll = np.radians([0, 200, 400, 600])
    locations = [(0, -40, 6), (0, -15, 7), (0, 10, 6), (0, 35, 5)]
    level = core.from_euler([np.pi / 2, 0, 0], "XYZ")
    q = core.multiply(level, core.from_axis_angle([0, 0, -1], roll))      # roll about the view axis
    return Flight("barrel_roll", frames, locations, q, "XYZ", "A barrel roll: more than 180° between "
                  "consecutive key poses, keyed in quaternion mode", key_mode="QUATERNION")


def flythrough(n_poses=24):
    """A flythrough: 24 key poses weaving through the landmarks, looking ahead."""
    frames = 1 + 8 * np.arange(n_poses)
    u = np.linspace(0, 2 * np.pi, n_poses, endpoint=False)
    locations = np.stack([28 * np.sin(u), 22 * np.sin(2 * u), 4 + 2.5 * np.cos(3 * u)], axis=1)
    ahead = np.roll(locations, -1, axis=0) - locations
    ahead[:, 2] -= 1.5                                  # look slightly down
    q = core.look_at(ahead)
    return Flight("flythrough", frames, locations, q, "XYZ", flythrough.__doc__.splitlines()[0])


def orbit():
    """An orbit: the camera circles the subject through 480°, always aimed at it."""
    angles = np.radians(np.arange(0, 481, 40))
    frames = 1 + 10 * np.arange(len(angles))
    locations = np.stack([18 * np.cos(angles), 18 * np.sin(angles), 6 + np.sin(angles)], axis=1)
    q = core.look_at(np.array([0.0, 0.0, 3.0]) - locations)
    return Flight("orbit", frames, locations, q, "XYZ", orbit.__doc__.splitlines()[0])


# name -> builder; the first is the default sample.
FLIGHTS = {"gimbal_dive": gimbal_dive, "barrel_roll": barrel_roll, "flythrough": flythrough, "orbit": orbit}

"""Key poses of the sample flights (numpy only, no bpy).

A camera in Blender looks along its local −Z with local +Y up. In Euler 'XYZ' a
camera looking at the horizon has X = 90°; Z is then its heading and the middle angle
Y turns about the world Y axis, which after the X turn is the camera's view axis:
Y is its *roll*. At Y = ±90° the X and Z turns act about the same axis (gimbal lock).
"""

import numpy as np

from .. import core

__all__ = ["Flight", "FLIGHTS", "gimbal_dive"]


class Flight:
    """Key poses of a camera flight.

    Attributes
    ----------
    name : str
    frames : ndarray, shape (K,), key frames
    locations : ndarray, shape (K, 3)
    quaternions : ndarray, shape (K, 4), key orientations (w, x, y, z)
    euler_order : str, the Euler order an animator would key it in
    description : str
    """

    def __init__(self, name, frames, locations, quaternions, euler_order, description):
        self.name = name
        self.frames = np.asarray(frames, dtype=np.float64)
        self.locations = np.asarray(locations, dtype=np.float64)
        self.quaternions = core.make_continuous(core.normalize(quaternions))
        self.euler_order = euler_order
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


FLIGHTS = {"gimbal_dive": gimbal_dive}

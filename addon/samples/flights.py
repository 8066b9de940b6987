"""Key poses of the sample flights (numpy only, no bpy).

A camera in Blender looks along its local −Z with local +Y up. In Euler 'XYZ' a
camera looking at the horizon has X = 90°; Z is then its heading and the middle angle
Y turns about the world Y axis, which after the X turn is the camera's view axis:
Y is its *roll*. At Y = ±90° the X and Z turns act about the same axis (gimbal lock).
"""

import numpy as np

from .. import core

__all__ = ["Flight", "FLIGHTS", "RIGS", "SAMPLES", "gimbal_dive", "barrel_roll", "flythrough", "orbit",
           "shoulder_swing", "camera_crane"]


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


def shoulder_swing():
    """A character's shoulder swings about 170° through an awkward axis, keyed in quaternion mode.

    The upper arm's local rotation (pose bone ``UpperArm``, Blender's default quaternion mode)
    at five key poses 20 frames apart: up and forward about a tilted axis, across the body,
    back. Between keys 150–170° apart Blender's four W/X/Y/Z curves cut across the sphere:
    |q| dips to 0.80 and the arm races through the middle of each swing; SLERP and
    SQUAD keep the turn even.
    """
    frames = [1, 21, 41, 61, 81]
    axis = np.array([0.35, 0.8, -0.48])
    across = np.array([-0.6, 0.3, 0.75])
    q = np.array([[1.0, 0.0, 0.0, 0.0],
                  *core.from_axis_angle(axis / np.linalg.norm(axis), np.radians([170.0])),
                  *core.multiply(core.from_axis_angle(axis / np.linalg.norm(axis), np.radians([170.0])),
                                 core.from_axis_angle(across / np.linalg.norm(across), np.radians([-150.0]))),
                  *core.from_axis_angle(across / np.linalg.norm(across), np.radians([60.0])),
                  [1.0, 0.0, 0.0, 0.0]])
    f = Flight("shoulder_swing", frames, np.zeros((5, 3)), q, "XYZ", shoulder_swing.__doc__.splitlines()[0],
               key_mode="QUATERNION")
    f.bone = "UpperArm"
    return f


def camera_crane():
    """A camera on a crane arm: the arm bone swings and booms, keyed in quaternion mode.

    The camera is parented to the tail of the rig's ``Arm`` bone (parent type Bone); only
    the arm's rotation is keyed, so Capture and Bake on the camera write that bone and the
    camera's world rotation follows SLERP or SQUAD.
    """
    frames = [1, 25, 49, 73, 97]
    swing = np.radians([0.0, 70.0, 150.0, 220.0, 260.0])
    boom = np.radians([0.0, 25.0, -10.0, 35.0, 5.0])
    q = core.multiply(core.from_axis_angle([0.0, 0.0, 1.0], swing), core.from_axis_angle([1.0, 0.0, 0.0], boom))
    f = Flight("camera_crane", frames, np.zeros((5, 3)), q, "XYZ", camera_crane.__doc__.splitlines()[0],
               key_mode="QUATERNION")
    f.bone = "Arm"
    return f


# Samples with a rig: a bone's key poses (Flight.bone names it), in the same listing.
RIGS = {"shoulder_swing": shoulder_swing, "camera_crane": camera_crane}
# Every sample by name: camera flights first (the demo's), then the rigs.
SAMPLES = {**FLIGHTS, **RIGS}

"""Key poses of the sample flights (numpy only, no bpy).

A camera in Blender looks along its local −Z with local +Y up. In Euler 'XYZ' a
camera looking at the horizon has X = 90°; Z is then its heading and the middle angle
Y turns about the world Y axis, which after the X turn is the camera's view axis:
Y is its *roll*. At Y = ±90° the X and Z turns act about the same axis (gimbal lock).
"""

import numpy as np

from .. import core

__all__ = ["SampleFlight", "FLIGHTS", "RIGS", "SAMPLES", "gimbal_dive", "barrel_roll", "flythrough", "orbit",
           "RECORDINGS", "recording", "recorded_camera", "shoulder_swing", "arm_wave", "camera_crane"]


class SampleFlight:
    """Key poses of a sample flight (a camera, object or bone keyed at a few poses).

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
    return SampleFlight("gimbal_dive", frames, locations, q, "XYZ", gimbal_dive.__doc__.splitlines()[0])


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
    return SampleFlight("barrel_roll", frames, locations, q, "XYZ", "A barrel roll: more than 180° between "
                  "consecutive key poses, keyed in quaternion mode.", key_mode="QUATERNION")


def flythrough(n_poses=24):
    """A flythrough: 24 key poses weaving through the landmarks, looking ahead."""
    frames = 1 + 8 * np.arange(n_poses)
    u = np.linspace(0, 2 * np.pi, n_poses, endpoint=False)
    locations = np.stack([28 * np.sin(u), 22 * np.sin(2 * u), 4 + 2.5 * np.cos(3 * u)], axis=1)
    ahead = np.roll(locations, -1, axis=0) - locations
    ahead[:, 2] -= 1.5                                  # look slightly down
    q = core.look_at(ahead)
    return SampleFlight("flythrough", frames, locations, q, "XYZ", flythrough.__doc__.splitlines()[0])


def orbit():
    """An orbit: the camera circles the subject through 480°, always aimed at it."""
    angles = np.radians(np.arange(0, 481, 40))
    frames = 1 + 10 * np.arange(len(angles))
    locations = np.stack([18 * np.cos(angles), 18 * np.sin(angles), 6 + np.sin(angles)], axis=1)
    q = core.look_at(np.array([0.0, 0.0, 3.0]) - locations)
    return SampleFlight("orbit", frames, locations, q, "XYZ", orbit.__doc__.splitlines()[0])


def _recorded_truth(kind, f):
    """Euler 'XYZ' angles (degrees, (n, 3)) and locations (n, 3) of a smooth true path at frames ``f``."""
    u = (f - f[0]) / max(f[-1] - f[0], 1.0)
    if kind == "slow_pan":
        e = np.stack([80 + 0 * u, 3 * np.sin(2 * np.pi * u), 60 * u], axis=1)
    elif kind == "handheld":
        e = np.stack([85 + 10 * np.sin(2 * np.pi * f / 60), 8 * np.sin(2 * np.pi * f / 45),
                      120 * np.sin(np.pi * u) ** 2 + 20 * np.sin(2 * np.pi * f / 80)], axis=1)
    elif kind == "gimbal":                   # the roll (the middle angle) passes 90°: gimbal lock
        e = np.stack([90 - 30 * u, 60 + 60 * u, 200 * u], axis=1)
    else:                                    # "shot": a slow pan, a bank to 86° of roll, a quick move
        bank = 86 * np.exp(-((u - 0.5) / 0.12) ** 2)
        quick = 1 / (1 + np.exp(-(u - 0.8) * 40))
        e = np.stack([88 - 6 * np.sin(np.pi * u) + 10 * quick, bank, 50 * u + 70 * quick], axis=1)
    loc = np.stack([30 * np.cos(np.pi * u) - 10, 25 * np.sin(np.pi * u) - 5, 4 + 2 * np.sin(2 * np.pi * u)], axis=1)
    return e, loc


RECORDINGS = ("slow_pan", "handheld", "gimbal", "shot")


def recording(kind="shot", n_frames=240, seed=0, jitter_deg=0.15, jitter_location=0.01):
    """A recorded camera: a known smooth path with jitter, one pose on every frame 1 … ``n_frames``.

    The jitter is a small body-axis turn on each frame, white (``jitter_deg`` a axis, RMS)
    plus a correlated part (AR(1), factor 0.6, half the size), as a hand, a drone or a
    tracker shakes; locations get ``jitter_location`` (scene units a axis) of white noise.
    The truth is kept: ``truth_quaternions`` (n, 4) and ``truth_locations`` (n, 3).
    """
    if kind not in RECORDINGS:
        raise ValueError(f"unknown recording {kind!r}: use one of {', '.join(RECORDINGS)}")
    rng = np.random.default_rng(seed)
    f = np.arange(1, n_frames + 1, dtype=np.float64)
    e, loc = _recorded_truth(kind, f)
    truth = core.make_continuous(core.from_euler(np.radians(e), "XYZ"))
    sigma = np.radians(jitter_deg)
    shake = rng.normal(scale=0.5 * sigma, size=(n_frames, 3))
    for i in range(1, n_frames):             # AR(1): a per-frame loop of 3 numbers, for a sample's size
        shake[i] += 0.6 * shake[i - 1]
    noise = rng.normal(scale=sigma, size=(n_frames, 3)) + shake
    angle = np.linalg.norm(noise, axis=1)
    axis = noise / np.where(angle > 0, angle, 1.0)[:, None]
    recorded = core.multiply(truth, core.from_axis_angle(axis, angle))
    flight = SampleFlight(f"recorded_{kind}", f, loc + rng.normal(scale=jitter_location, size=loc.shape), recorded,
                    "XYZ", f"A recorded camera ({kind.replace('_', ' ')}): a pose on every frame, with jitter")
    flight.truth_quaternions, flight.truth_locations = truth, loc
    return flight


def recorded_camera():
    """A recorded camera: 240 frames of jitter on a slow pan, a bank near gimbal lock and a quick move."""
    f = recording("shot", 240, seed=7)
    f.name, f.description = "recorded_camera", recorded_camera.__doc__.splitlines()[0]
    f.smooth_deg, f.location_tolerance = 1.0, 0.05
    return f


# name -> builder; the first is the default sample.
FLIGHTS = {"gimbal_dive": gimbal_dive, "barrel_roll": barrel_roll, "flythrough": flythrough, "orbit": orbit,
           "recorded_camera": recorded_camera}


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
    f = SampleFlight("shoulder_swing", frames, np.zeros((5, 3)), q, "XYZ", shoulder_swing.__doc__.splitlines()[0],
               key_mode="QUATERNION")
    f.bone = "UpperArm"
    return f


def arm_wave():
    """An arm waves: the shoulder lifts and the elbow bends and twists, two bones keyed in quaternion mode.

    The rig of ``shoulder_swing`` with ``UpperArm`` and ``Forearm`` both keyed, at five key poses
    24 frames apart: the shoulder lifts up to 110° and swings forward, the elbow folds up to 150°
    while the forearm turns. Bake the two bones in one step (``--bone UpperArm --bone Forearm``,
    or both selected in Pose Mode); Blender's W/X/Y/Z curves dip in |q| on the big elbow folds.
    """
    frames = [1, 25, 49, 73, 97]
    lift_axis = np.array([0.2, 1.0, -0.3]) / np.linalg.norm([0.2, 1.0, -0.3])
    lift = core.multiply(core.from_axis_angle(lift_axis, np.radians([0.0, 70.0, 110.0, 90.0, 10.0])),
                         core.from_axis_angle([0.0, 0.0, 1.0], np.radians([0.0, 20.0, 35.0, -15.0, 0.0])))
    fold = core.multiply(core.from_axis_angle([0.0, 0.0, 1.0], np.radians([0.0, 150.0, 20.0, 140.0, 0.0])),
                         core.from_axis_angle([1.0, 0.0, 0.0], np.radians([0.0, 40.0, -30.0, 60.0, 0.0])))
    f = SampleFlight("arm_wave", frames, np.zeros((5, 3)), lift, "XYZ", arm_wave.__doc__.splitlines()[0],
               key_mode="QUATERNION")
    f.bone = "UpperArm"
    f.bones = {"UpperArm": f.quaternions, "Forearm": core.make_continuous(core.normalize(fold))}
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
    f = SampleFlight("camera_crane", frames, np.zeros((5, 3)), q, "XYZ", camera_crane.__doc__.splitlines()[0],
               key_mode="QUATERNION")
    f.bone = "Arm"
    return f


# Samples with a rig: a bone's key poses (Flight.bone names it), in the same listing.
RIGS = {"shoulder_swing": shoulder_swing, "arm_wave": arm_wave, "camera_crane": camera_crane}
# Every sample by name: camera flights first (the demo's), then the rigs.
SAMPLES = {**FLIGHTS, **RIGS}

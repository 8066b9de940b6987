"""Measure Flight: angular-speed figures of a target's rotation at its rotation keys, as Blender
evaluates it there (the whole stack: action, NLA, drivers, deltas), re-interpolated by Quaternion
Flight's SLERP or SQUAD (the library behind ``qflight.measure``)."""

import numpy as np

from ... import core
from ..poses.key_list import key_poses_with_turns
from ...core.metrics import speed_figures
from ..animation.curves import keyed_rotations
from ..poses.capture import matrix_poses
from ..stack import checks, sources
from ...problems import Refused, raise_refusals, refusal

__all__ = ["measure_flight"]


def _captured_turns(target, frames):
    """The turns Capture measured (K−1, 3) when the key poses are at the keyed ``frames``, else None."""
    pose_frames, _, _, turns, _ = key_poses_with_turns(target)
    if len(pose_frames) == len(frames) and np.allclose(pose_frames, frames, atol=1e-4):
        return turns
    return None


def measure_flight(target, method, subframes, clamp=None):
    """Angular-speed figures of ``target``'s rotation, as Blender evaluates it at its rotation keys'
    frames, re-interpolated by ``method``.

    Sampled on ``core.sample_grid(key frames, subframes)``; the speed jump at each
    interior key is the difference of the curve's analytic one-sided angular
    velocities there (:meth:`addon.core.flight.Flight.angular_velocity`, sides 'left' and 'right').
    ``clamp`` (default: the target's Clamp Overshoot setting) as in the bake. Where the key
    poses were captured at the same frames, the turns past 180° that Capture kept are followed.
    Returns ``(figures, message)``; raises ``ValueError`` with the reason when the
    object's animation cannot be measured.
    """
    frames, _ = keyed_rotations(target)
    if len(frames) < 2:
        raise Refused([refusal(f"'{target.name}' has {len(frames)} rotation key{'s' if len(frames) != 1 else ''}: "
                               "key its rotation at two or more frames first", target.name)])
    raise_refusals([checks.evaluation_problem(target)])
    scaled = sources.animated(target, ("scale", "delta_scale"))
    _, quats = matrix_poses(sources.evaluated_basis(target, frames),
                            sources.signed_columns(target, frames if scaled else None))
    clamp = target.settings.clamp if clamp is None else bool(clamp)
    turns = _captured_turns(target, frames)
    flight = core.Flight(quats, frames, method, clamp, turns)
    times = core.sample_grid(frames, subframes)
    fig = speed_figures(flight.sample(times), times)
    inner = frames[1:-1]
    left, right = (flight.angular_velocity(inner, side=side) for side in ("left", "right"))
    fig["max_key_jump"] = float(np.degrees(np.linalg.norm(right - left, axis=-1)).max()) if len(inner) else 0.0
    message = (f"{method} through {len(frames)} keys: peak {fig['peak']:.2f}°/frame at frame "
               f"{fig['peak_frame']:g}, mean {fig['mean']:.2f}°/frame, "
               f"largest speed jump at a key {fig['max_key_jump']:.3f}°/frame")
    return fig, message

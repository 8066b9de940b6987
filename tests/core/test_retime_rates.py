"""Constant-speed re-timing: its speed profile, its velocity, where it passes the key poses."""

import numpy as np
import pytest

from addon import core
from addon.core.timing import (constant_speed_times, constant_speed_velocity, ease_profile, ease_speed,
                               passing_times)
from tests_flights import dive


@pytest.mark.parametrize("ease", [(0.0, 0.0), (0.2, 0.3), (0.5, 0.5)])
def test_ease_speed_is_the_slope_of_the_profile(ease):
    tau = np.linspace(0.001, 0.999, 499)
    e = 1e-6
    fd = (ease_profile(tau + e, *ease) - ease_profile(tau - e, *ease)) / (2 * e)
    assert np.allclose(ease_speed(tau, *ease), fd, atol=1e-5)
    assert np.trapezoid(ease_speed(np.linspace(0, 1, 100001), *ease), dx=1e-5) == pytest.approx(1, abs=1e-8)


@pytest.mark.parametrize("method", list(core.METHODS))
def test_constant_speed_through_the_corners_and_past_the_poses(method):
    frames, quats = dive()
    t = np.linspace(frames[0], frames[-1], 3841)
    q = core.sample(quats, frames, constant_speed_times(quats, frames, t, method), method)
    speed = np.degrees(core.angle_between(q[1:], q[:-1]))
    passing = passing_times(quats, frames, method)
    # steps that hold a pose cut its corner (a chord is shorter than the path): left out
    cut = np.searchsorted(t, passing[1:-1]) - 1
    speed = np.delete(speed, cut)
    assert np.ptp(speed) < 2e-3 * speed.mean()              # no glitch where SLERP turns a corner
    assert np.allclose(constant_speed_times(quats, frames, passing, method), frames, atol=1e-9)
    assert np.all(np.diff(passing) > 0) and passing[0] == frames[0] and passing[-1] == frames[-1]


@pytest.mark.parametrize("method", list(core.METHODS))
def test_velocity_of_the_retimed_curve(method):
    frames, quats = dive()
    t = np.linspace(2, 96, 200)
    t = t[np.abs(t[:, None] - passing_times(quats, frames, method)[None]).min(1) > 0.01]
    curve, dq = constant_speed_velocity(quats, frames, t, method, 0.2, 0.2)
    f = lambda s: core.sample(quats, frames, constant_speed_times(quats, frames, s, method, 0.2, 0.2), method)
    e = 1e-3
    fd = (f(t + e) - f(t - e)) / (2 * e)
    assert np.abs(dq - fd).max() < 2e-3 * np.abs(fd).max()   # the table inverts to about this
    assert np.allclose(curve, constant_speed_times(quats, frames, t, method, 0.2, 0.2))

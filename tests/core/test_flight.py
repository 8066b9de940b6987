"""The Flight value: checked once where it is built, then sampled, differentiated and re-timed by its
methods. Oracles: the keys the test gives, the test's own finite differences and angles, scipy."""

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from addon import core
from addon.core import sampling
from tests_flights import dive


def _scipy(q):
    """scipy Rotations of scalar-first quaternions (scipy is scalar-last)."""
    return Rotation.from_quat(np.asarray(q)[..., [1, 2, 3, 0]])


def _angle_deg(a, b):
    """The test's own angle between rotations, through scipy."""
    return np.degrees((_scipy(a).inv() * _scipy(b)).magnitude())


@pytest.mark.parametrize("method", list(core.METHODS))
@pytest.mark.parametrize("timing", list(core.TIMINGS))
def test_a_flight_passes_its_key_poses_at_its_passing_frames(method, timing):
    frames, quats = dive()
    flight = core.Flight(quats, frames, method, timing=timing, ease_in=0.1, ease_out=0.2)
    passing = flight.passing_times()
    assert passing[0] == frames[0] and passing[-1] == frames[-1] and np.all(np.diff(passing) > 0)
    if timing == "KEYED":
        assert np.array_equal(passing, frames)
    else:
        assert not np.allclose(passing[1:-1], frames[1:-1], atol=0.1)       # passed at other frames
    assert _angle_deg(flight.sample(passing), quats).max() < 1e-4      # found on a fine grid


@pytest.mark.parametrize("method", list(core.METHODS))
@pytest.mark.parametrize("timing", list(core.TIMINGS))
def test_velocity_is_the_slope_of_the_samples(method, timing):
    frames, quats = dive()
    flight = core.Flight(quats, frames, method, timing=timing, ease_in=0.2, ease_out=0.1)
    t = np.linspace(frames[0] + 0.5, frames[-1] - 0.5, 301)
    t = t[np.abs(t[:, None] - flight.passing_times()[None]).min(1) > 0.01]     # off SLERP's corners
    h = 1e-3 if flight.retimed else 1e-5
    rel = 2e-3 if flight.retimed else 1e-5     # re-timed: the inverse of a dense arc table's chords
    fd = (flight.sample(t + h) - flight.sample(t - h)) / (2 * h)
    q, dq = flight.sample_with_velocity(t)
    assert np.allclose(q, flight.sample(t), atol=1e-12)
    assert np.abs(dq - fd).max() < rel * np.abs(fd).max()
    assert np.abs(flight.velocity(t) - fd).max() < rel * np.abs(fd).max()
    # angular velocity: the angle turned per frame along the axis, from scipy's rotation vectors
    w = flight.angular_velocity(t)
    step = (_scipy(flight.sample(t - h)).inv() * _scipy(flight.sample(t + h))).as_rotvec() / (2 * h)
    world = _scipy(flight.sample(t)).apply(step)
    assert np.abs(w - world).max() < rel * np.abs(world).max()
    assert np.abs(flight.angular_velocity(t, body=True) - step).max() < rel * np.abs(step).max()


def test_constant_speed_turns_at_one_speed_over_the_keys_duration():
    frames, quats = dive()
    keyed = core.Flight(quats, frames, "SQUAD")
    steady = keyed.with_timing("CONSTANT_SPEED")
    t = np.linspace(frames[0], frames[-1], 2001)
    speeds = np.linalg.norm(steady.angular_velocity(t), axis=-1)
    total = np.radians(_angle_deg(keyed.sample(t[:-1]), keyed.sample(t[1:])).sum())   # the keyed path's length
    assert np.allclose(speeds, total / (frames[-1] - frames[0]), rtol=1e-3)
    assert np.ptp(np.linalg.norm(keyed.angular_velocity(t), axis=-1)) > 0.1 * speeds.mean()   # keyed does not
    assert steady.arc_table() is keyed.arc_table()                                        # built once, shared


def test_a_flight_is_checked_once_where_it_is_built(monkeypatch):
    frames, quats = dive()
    calls = []
    real = sampling.prepare_keys
    monkeypatch.setattr(sampling, "prepare_keys", lambda *a, **k: calls.append(1) or real(*a, **k))
    flight = core.Flight(quats, frames, "SLERP", timing="CONSTANT_SPEED", ease_in=0.25)
    t = np.linspace(frames[0], frames[-1], 500)
    for _ in range(3):
        flight.sample(t), flight.velocity(t, "left"), flight.passing_times(), flight.corners()
    assert len(calls) == 1


@pytest.mark.parametrize("kw, said", [
    (dict(method="CUBIC"), "unknown method 'CUBIC': use one of SLERP, SQUAD"),
    (dict(timing="FAST"), "unknown timing 'FAST': use one of KEYED, CONSTANT_SPEED"),
    (dict(ease_in=0.7, ease_out=0.6), "ease_in (0.7) and ease_out (0.6) must be in [0, 1] and add up to at most 1"),
    (dict(turns=np.zeros((2, 3))), "turns must have shape (4, 3)"),
])
def test_bad_input_is_refused_where_the_flight_is_built(kw, said):
    frames, quats = dive()
    with pytest.raises(ValueError) as info:
        core.Flight(quats, frames, **kw)
    assert said in str(info.value)


def test_negating_keys_changes_nothing_and_one_key_holds():
    frames, quats = dive()
    signs = np.where(np.arange(len(quats)) % 2, -1.0, 1.0)[:, None]
    t = np.linspace(frames[0] - 3, frames[-1] + 3, 400)
    a = core.Flight(quats, frames, "SQUAD", timing="CONSTANT_SPEED").sample(t)
    b = core.Flight(quats * signs, frames, "SQUAD", timing="CONSTANT_SPEED").sample(t)
    assert _angle_deg(a, b).max() < 1e-9
    one = core.Flight(quats[:1], frames[:1], "SLERP", timing="CONSTANT_SPEED")
    assert _angle_deg(one.sample(t), np.broadcast_to(quats[0], (len(t), 4))).max() < 1e-9
    assert np.array_equal(one.velocity(t), np.zeros((len(t), 4)))

"""One bake builds one Flight: its keys checked once, its tracks and arc-length table built once,
whatever the timing, method, tolerance or number of bones; and what it writes is the Flight's.
Oracle for the values: the depsgraph's world rotations at the frames where the flight passes its
key poses, against the captured key poses."""

import numpy as np
import pytest

from addon import core
from addon.core import flight as flight_module, sampling
from addon.samples.flights import SampleFlight, gimbal_dive
from flight_scene import evaluated_rotations, keyed_camera, run


def _six_key_dive():
    """The gimbal dive with a sixth key pose, a quarter turn about the view axis at frame 121."""
    dive = gimbal_dive()
    last = core.multiply(dive.quaternions[-1], core.from_axis_angle([0.0, 0.0, 1.0], np.pi / 2))
    return SampleFlight("six", np.append(dive.frames, 121.0), np.vstack([dive.locations, dive.locations[-1]]),
                        np.vstack([dive.quaternions, last]), "XYZ", "")


@pytest.fixture
def counted(monkeypatch):
    """Counts of Flights built, key checks and arc-length tables built while a test runs."""
    counts = {"flights": 0, "key checks": 0, "arc tables": 0}
    real_init, real_prepare, real_arc = flight_module.Flight.__init__, sampling.prepare_keys, flight_module.Flight.arc_table

    def init(self, *a, **kw):
        counts["flights"] += 1
        real_init(self, *a, **kw)

    def prepare(*a, **kw):
        counts["key checks"] += 1
        return real_prepare(*a, **kw)

    def arc(self):
        counts["arc tables"] += "arc" not in self._curve_tables
        return real_arc(self)
    monkeypatch.setattr(flight_module.Flight, "__init__", init)
    monkeypatch.setattr(sampling, "prepare_keys", prepare)
    monkeypatch.setattr(flight_module.Flight, "arc_table", arc)
    return counts


@pytest.mark.parametrize("method, timing, tolerance", [
    ("SLERP", "CONSTANT_SPEED", 0.01), ("SQUAD", "CONSTANT_SPEED", 0.0), ("SQUAD", "KEYED", 0.01),
    ("SLERP", "KEYED", 0.0)])
def test_a_bake_builds_its_flight_once(registered, counted, method, timing, tolerance):
    flight = _six_key_dive()
    cam = keyed_camera(flight=flight)
    assert run("capture_keys", cam) == {"FINISHED"}
    for key in counted:
        counted[key] = 0
    assert run("bake", cam, method=method, timing=timing, tolerance_deg=tolerance, ease_in=0.1) == {"FINISHED"}
    retimed = timing == "CONSTANT_SPEED"
    assert counted == {"flights": 1, "key checks": 1, "arc tables": int(retimed)}
    # the keys written are that Flight's: the depsgraph passes the key poses where it says
    passing = core.Flight(flight.quaternions, flight.frames, method, timing=timing, ease_in=0.1).passing_times()
    assert np.array_equal(passing == flight.frames, [True] + [not retimed] * 4 + [True])
    held = evaluated_rotations(cam, passing)
    assert np.degrees(core.angle_between(held, flight.quaternions)).max() < tolerance + 2e-3


def test_a_measure_builds_one_flight(registered, counted):
    cam = keyed_camera(mode="QUATERNION")
    for key in counted:
        counted[key] = 0
    assert run("measure", cam, method="SLERP") == {"FINISHED"}
    assert counted["flights"] == 1 and counted["key checks"] == 1

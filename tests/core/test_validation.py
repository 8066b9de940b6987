"""Every validation rule raises ValueError with a message naming the problem."""

import numpy as np
import pytest

from addon import core

KEYS = [[1, 0, 0, 0], [0.9, 0.1, 0, 0], [0.8, 0, 0.2, 0]]
TIMES = [0, 10, 20]


@pytest.mark.parametrize("fn", [core.multiply, core.dot])
def test_binary_ops_reject_non_finite(fn):
    with pytest.raises(ValueError, match=r"b\[1\] is not finite"):
        fn([1, 0, 0, 0], [[1, 0, 0, 0], [np.nan, 0, 0, 0]])


def test_wrong_trailing_shape_is_named():
    with pytest.raises(ValueError, match=r"q must have shape \(\.\.\., 4\).*got shape \(3,\)"):
        core.normalize([1, 2, 3])
    with pytest.raises(ValueError, match=r"v must have shape \(\.\.\., 3\)"):
        core.rotate([1, 0, 0, 0], [1, 2])
    with pytest.raises(ValueError, match=r"m must have shape \(\.\.\., 3, 3\)"):
        core.from_matrix(np.eye(4))


def test_zero_quaternions_are_rejected_where_they_mean_nothing():
    with pytest.raises(ValueError, match=r"q\[1\] has zero norm"):
        core.normalize([[1, 0, 0, 0], [0, 0, 0, 0]])
    with pytest.raises(ValueError, match="zero norm and no inverse"):
        core.inverse([0, 0, 0, 0])
    with pytest.raises(ValueError, match="zero norm and no logarithm"):
        core.log([0, 0, 0, 0])
    with pytest.raises(ValueError, match=r"q0 has zero norm"):
        core.slerp([0, 0, 0, 0], [1, 0, 0, 0], 0.5)
    with pytest.raises(ValueError, match="axis has zero length"):
        core.from_axis_angle([0, 0, 0], 1.0)


def test_sample_keys_zero_norm_names_the_index():
    with pytest.raises(ValueError, match=r"keys\[1\] has zero norm"):
        core.sample([[1, 0, 0, 0], [0, 0, 0, 0]], [0, 1], [0.5])


def test_sample_keys_nan_names_the_index():
    with pytest.raises(ValueError, match=r"keys\[2\] is not finite"):
        core.sample([[1, 0, 0, 0], [1, 0, 0, 0], [1, np.inf, 0, 0]], TIMES, [0.5])


@pytest.mark.parametrize("bad, message", [
    ([0, 10, 10], r"key_times must be strictly increasing: key_times\[2\] = 10 comes after key_times\[1\] = 10"),
    ([0, 20, 10], r"key_times\[2\] = 10 comes after key_times\[1\] = 20"),
    ([0, np.nan, 20], r"key_times\[1\] is not finite"),
    ([0, 10], r"key_times has 2 entries but there are 3 keys"),
    ([[0, 10, 20]], r"key_times must be 1-D"),
])
def test_sample_key_time_rules(bad, message):
    for method in core.METHODS:
        with pytest.raises(ValueError, match=message):
            core.sample(KEYS, bad, [5.0], method)


def test_sample_times_must_be_finite():
    with pytest.raises(ValueError, match=r"times\[3\] is not finite"):
        core.sample(KEYS, TIMES, [0, 1, 2, np.nan])


def test_sample_key_shape_and_count():
    with pytest.raises(ValueError, match=r"keys must have shape \(K, 4\).*got shape \(3, 3\)"):
        core.sample(np.ones((3, 3)), TIMES, [1.0])
    with pytest.raises(ValueError, match="SQUAD needs at least 1 key, got 0"):
        core.sample(np.zeros((0, 4)), [], [1.0], "SQUAD")


def test_unknown_method_and_order():
    with pytest.raises(ValueError, match="unknown method 'CUBIC': use one of SLERP, SQUAD"):
        core.sample(KEYS, TIMES, [1.0], "CUBIC")
    with pytest.raises(ValueError, match="unknown Euler order 'XXY'"):
        core.from_euler([0, 0, 0], "XXY")
    with pytest.raises(ValueError, match="unknown Euler order 'xyz'"):
        core.to_euler([1, 0, 0, 0], "xyz")


def test_euler_compatible_shape():
    with pytest.raises(ValueError, match=r"compatible must have shape \(\.\.\., 3\)"):
        core.to_euler([1, 0, 0, 0], "XYZ", compatible=[0, 0])


def test_from_matrix_rejects_non_finite():
    m = np.eye(3)
    m[1, 1] = np.nan
    with pytest.raises(ValueError, match="m is not finite"):
        core.from_matrix(m)


def test_make_continuous_needs_a_sequence():
    with pytest.raises(ValueError, match=r"qs must have shape \(\.\.\., N, 4\)"):
        core.make_continuous([1, 0, 0, 0])


def test_validation_changes_nothing():
    keys = np.array(KEYS, dtype=float)
    before = keys.copy()
    with pytest.raises(ValueError):
        core.sample(keys, [0, 5, 5], [1.0])
    core.sample(keys, TIMES, [1.0])            # normalizing works on a copy
    assert np.array_equal(keys, before)


def test_rules_documented_in_sample_docstring():
    doc = core.sample.__doc__
    for phrase in ("strictly increasing", "zero norm", "hold the first key", "One key is a constant hold",
                   "normalized"):
        assert phrase in doc


def test_interpolation_parameters_must_be_finite():
    with pytest.raises(ValueError, match=r"t\[1\] is not finite"):
        core.slerp([1, 0, 0, 0], [0, 1, 0, 0], [0.5, np.nan])
    with pytest.raises(ValueError, match=r"angle is not finite"):
        core.from_axis_angle([0, 0, 1], np.inf)
    with pytest.raises(ValueError, match=r"t is not finite"):
        core.power([1, 0, 0, 0], np.nan)


def test_metrics_inputs():
    from addon.core.metrics import angular_velocity
    with pytest.raises(ValueError, match=r"qs \(n, 4\) and times \(n,\) must match"):
        angular_velocity(np.tile([1.0, 0, 0, 0], (3, 1)), [0, 1])
    with pytest.raises(ValueError, match=r"times must be strictly increasing: times\[2\]"):
        angular_velocity(np.tile([1.0, 0, 0, 0], (3, 1)), [0, 1, 1])

"""The sample grid holds every key time and every frame/subframe step between the ends."""

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

from addon.core import sample_grid


@settings(max_examples=200, deadline=None)
@given(st.lists(st.floats(-500, 500, allow_nan=False), min_size=1, max_size=12, unique=True),
       st.integers(1, 8))
def test_grid_contains_keys_and_steps(keys, per_frame):
    kt = np.sort(np.array(keys))
    if len(kt) > 1 and np.diff(kt).min() < 1e-5:
        return
    g = sample_grid(kt, per_frame)
    assert np.all(np.diff(g) > 0)
    assert np.isin(kt, g).all(), "every key time is a sample"
    assert g[0] == kt[0] and g[-1] == kt[-1]
    # Every step k/per_frame inside the range is a sample or within 1e-6 of a key time.
    k = np.arange(np.ceil(kt[0] * per_frame), np.floor(kt[-1] * per_frame) + 1)
    steps = k / per_frame
    steps = steps[(steps >= kt[0]) & (steps <= kt[-1])]
    nearest = np.abs(steps[:, None] - g[None, :]).min(axis=1)
    assert (nearest <= 1e-6).all()
    # Nothing else is sampled.
    extra = g[~np.isin(g, kt)]
    assert np.allclose(extra * per_frame, np.round(extra * per_frame), atol=1e-9)


def test_fractional_and_negative_keys():
    g = sample_grid([-2.5, 0.0, 10.25], 1)
    assert g[0] == -2.5 and g[-1] == 10.25
    assert set(np.arange(-2, 11)) <= set(g)
    assert len(g) == 13 + 2


@pytest.mark.parametrize("bad", [0, -1, 1.5, True])
def test_bad_per_frame(bad):
    with pytest.raises(ValueError, match="per_frame"):
        sample_grid([0, 1], bad)

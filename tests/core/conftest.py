import os

import numpy as np
import pytest
from hypothesis import HealthCheck, settings, strategies as st
from hypothesis.extra.numpy import arrays

# "ci" (the default) keeps `make test` quick; HYPOTHESIS_PROFILE=thorough searches harder.
settings.register_profile("ci", deadline=None, max_examples=60,
                          suppress_health_check=[HealthCheck.too_slow])

FINITE = st.floats(-1e3, 1e3, allow_nan=False, allow_infinity=False)


def _nonzero(a):
    return np.linalg.norm(a, axis=-1).min() > 1e-3


def quats(n=None):
    """Hypothesis strategy for quaternions, shape (4,) or (n, 4), not near zero."""
    shape = (4,) if n is None else (n, 4)
    return arrays(np.float64, shape, elements=st.floats(-1, 1)).filter(_nonzero)


@pytest.fixture
def rng():
    return np.random.default_rng(20010221)


def random_unit(rng, *shape):
    q = rng.normal(size=shape + (4,))
    return q / np.linalg.norm(q, axis=-1, keepdims=True)


def same_rotation(a, b, atol=1e-12):
    """True where a and b are the same rotation (q or -q)."""
    a, b = np.broadcast_arrays(np.asarray(a), np.asarray(b))
    return np.minimum(np.abs(a - b).max(-1), np.abs(a + b).max(-1)) <= atol
settings.register_profile("thorough", deadline=None, max_examples=1000,
                          suppress_health_check=[HealthCheck.too_slow])
settings.load_profile(os.environ.get("HYPOTHESIS_PROFILE", "ci"))

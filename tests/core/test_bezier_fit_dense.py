"""The sparse fit where every candidate is a key pose (a recording keyed on every frame, issue 27):
nothing can be dropped, so no span is tried, and a mix of neighbours and free spans keeps its keys."""

import numpy as np

from addon import core
from addon.core import bezier_fit
from addon.core.bezier_fit import ExactCurve, fit_keys


def recording(n=200, seed=3):
    """A wobbling rotation with a key pose on every frame 1..n."""
    rng = np.random.default_rng(seed)
    frames = np.arange(1.0, n + 1)
    axis = np.array([0.3, 0.8, 0.5]) / np.linalg.norm([0.3, 0.8, 0.5])
    angles = np.cumsum(rng.normal(0.0, 0.02, n)) + 0.01 * frames
    quats = core.from_axis_angle(np.tile(axis, (n, 1)), angles)
    t, tc = core.sample_grid(frames, 1), core.sample_grid(frames, 8)
    curve = ExactCurve(t, core.sample(quats, frames, t, "SQUAD"),
                       core.derivative(quats, frames, t, "SQUAD", side="left"),
                       core.derivative(quats, frames, t, "SQUAD", side="right"),
                       tc, core.sample(quats, frames, tc, "SQUAD"))
    return frames, curve


def test_every_candidate_a_key_pose_tries_no_span(monkeypatch):
    frames, curve = recording()
    tried = []
    real = bezier_fit._span_closeness
    monkeypatch.setattr(bezier_fit, "_span_closeness", lambda *a, **kw: tried.append(a[1:3]) or real(*a, **kw))
    keep, lam_l, lam_r = fit_keys(curve, 0.01, np.arange(len(frames)))
    assert keep.tolist() == list(range(len(frames)))
    assert (lam_l == 1.0).all() and (lam_r == 1.0).all()
    assert tried == [], f"{len(tried)} spans tried where every candidate must be kept"


def test_neighbours_kept_free_spans_still_fitted():
    frames, curve = recording()
    n = len(frames)
    must = np.r_[0:40, 120:n]                      # a free stretch in the middle, neighbours elsewhere
    keep, _, _ = fit_keys(curve, 0.5, must)
    assert np.isin(must, keep).all()
    assert len(keep) < n                           # the free stretch lost keys
    inner = keep[(keep > 39) & (keep < 120)]
    assert len(inner) < 80

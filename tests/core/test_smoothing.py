"""Smoothing a recording within a bound (addon.core.smoothing, addon.core.spline_fit).

Oracles: scipy's Rotation and Slerp (angles, the recording between its frames, angular
velocities), the test's own numpy (the Hermite cubic of the keys, dense least squares).
The recordings have a known truth (addon.samples.flights.recording).
"""

import numpy as np
import pytest
from scipy.spatial.transform import Rotation, Slerp

from addon.core.smoothing import smooth_locations, smooth_rotations
from addon.core.spline_fit import fit, solve_block_tridiagonal
from addon.samples.flights import recording

KINDS = ("slow_pan", "handheld", "gimbal", "shot")
SEEDS = (0, 1, 2)
DEG = 1.0
# Jitter (° a axis, RMS) of the 1° cases: some recorded poses lie more than 1° off the truth, so a curve
# that follows the truth breaks the bound there and the bound, not the noise test, shapes the fit.
JITTER_DEG = 0.3


def _rot(q):
    q = np.asarray(q, dtype=float)
    return Rotation.from_quat(q[:, [1, 2, 3, 0]])


def _deg(a, b):
    return np.degrees((_rot(a).inv() * _rot(b)).magnitude())


def _hermite(knots, values, slopes, t):
    """The test's own cubic Hermite evaluation of the keys (what Bezier keys with handles a
    third of the interval along the slopes give)."""
    j = np.clip(np.searchsorted(knots, t, side="right") - 1, 0, len(knots) - 2)
    h = knots[j + 1] - knots[j]
    u = ((t - knots[j]) / h)[:, None]
    return ((2 * u ** 3 - 3 * u ** 2 + 1) * values[j] + (u ** 3 - 2 * u ** 2 + u) * h[:, None] * slopes[j]
            + (-2 * u ** 3 + 3 * u ** 2) * values[j + 1] + (u ** 3 - u ** 2) * h[:, None] * slopes[j + 1])


def _rms_acceleration(q, t):
    """RMS angular acceleration, degrees per frame², from scipy's relative rotations."""
    r = _rot(q)
    w = np.degrees((r[1:] * r[:-1].inv()).as_rotvec()) / np.diff(t)[:, None]
    mid = 0.5 * (t[1:] + t[:-1])
    acc = np.diff(w, axis=0) / np.diff(mid)[:, None]
    return float(np.sqrt((acc ** 2).sum(axis=1).mean()))


def _check_grid(f, per=8):
    return np.arange(f[0] * per, f[-1] * per + 1) / per


def _smoothed(kind, seed, n=240, deg=DEG, jitter_deg=0.15):
    rec = recording(kind, n, seed, jitter_deg=jitter_deg)
    f = rec.frames
    tc = _check_grid(f)
    qc = Slerp(f, _rot(rec.quaternions))(tc).as_quat()[:, [3, 0, 1, 2]]
    out = smooth_rotations(f, rec.quaternions, tc, qc, deg)
    s = out.spline
    track = _hermite(s.knots, s.values, s.slopes, tc)
    return rec, tc, qc, out, track


@pytest.mark.parametrize("seed", SEEDS)
@pytest.mark.parametrize("kind", KINDS)
def test_a_smoothed_recording_keeps_the_bound_and_comes_closer_to_the_truth(kind, seed):
    rec, tc, qc, out, track = _smoothed(kind, seed, jitter_deg=JITTER_DEG)
    f = rec.frames
    assert _deg(rec.quaternions, rec.truth_quaternions).max() > DEG        # the truth alone breaks the bound
    departure = _deg(track, qc)
    assert departure.max() <= DEG, f"departs {departure.max():.3f}° from the recording"
    assert departure.max() == pytest.approx(out.max_departure, abs=1e-6)
    at_frames = track[np.searchsorted(tc, f)]
    to_truth = np.sqrt(np.mean(_deg(at_frames, rec.truth_quaternions) ** 2))
    recorded = np.sqrt(np.mean(_deg(rec.quaternions, rec.truth_quaternions) ** 2))
    assert to_truth < 0.7 * recorded, f"{to_truth:.3f}° from the truth, the recording {recorded:.3f}°"
    jitter = _rms_acceleration(at_frames, f)
    assert jitter < 0.5 * _rms_acceleration(rec.quaternions, f)
    assert len(out.knots) <= 0.1 * len(f)
    assert set(out.knots) <= set(f)                       # keys on the recording's frames


def test_the_smoothing_has_no_preferred_axes():
    """Turning the whole recording turns the smoothed curve with it: no gimbal lock, no
    channel-by-channel bending."""
    rec = recording("gimbal", 240, 3)
    f, tc = rec.frames, _check_grid(rec.frames)
    turn = Rotation.from_euler("xyz", [37, -80, 145], degrees=True)
    results = []
    for r in (Rotation.identity(), turn):
        q = (r * _rot(rec.quaternions)).as_quat()[:, [3, 0, 1, 2]]
        qc = Slerp(f, _rot(q))(tc).as_quat()[:, [3, 0, 1, 2]]
        out = smooth_rotations(f, q, tc, qc, DEG)
        results.append((out, _hermite(out.knots, out.spline.values, out.spline.slopes, tc)))
    (a, ta), (b, tb) = results
    assert np.array_equal(a.knots, b.knots)
    turned = (turn * _rot(ta)).as_quat()[:, [3, 0, 1, 2]]
    assert _deg(turned, tb).max() < 1e-6


@pytest.mark.parametrize("deg", [0.3, 2.0, 5.0])
def test_any_bound_is_kept(deg):
    rec, tc, qc, out, track = _smoothed("shot", 4, deg=deg)
    assert _deg(track, qc).max() <= deg


def test_a_tighter_bound_needs_more_keys():
    counts = [len(_smoothed("handheld", 5, deg=d)[3].knots) for d in (2.0, 0.5, 0.3)]
    assert counts[0] <= counts[1] < counts[2]


@pytest.mark.parametrize("seed", SEEDS)
def test_locations_within_their_bound_and_closer_to_the_truth(seed):
    rec = recording("shot", 240, seed, jitter_location=0.02)
    f, tc = rec.frames, _check_grid(rec.frames)
    pc = np.stack([np.interp(tc, f, rec.locations[:, i]) for i in range(3)], axis=1)
    out = smooth_locations(f, rec.locations, tc, pc, 0.08)
    track = _hermite(out.knots, out.spline.values, out.spline.slopes, tc)
    assert np.linalg.norm(track - pc, axis=1).max() <= 0.08
    at = track[np.searchsorted(tc, f)]
    assert np.sqrt(np.mean(np.sum((at - rec.truth_locations) ** 2, axis=1))) < \
        0.7 * np.sqrt(np.mean(np.sum((rec.locations - rec.truth_locations) ** 2, axis=1)))
    assert len(out.knots) <= 0.1 * len(f)


def test_ten_thousand_frames():
    rec = recording("handheld", 10_000, 0)
    f, tc = rec.frames, _check_grid(rec.frames)
    qc = Slerp(f, _rot(rec.quaternions))(tc).as_quat()[:, [3, 0, 1, 2]]
    out = smooth_rotations(f, rec.quaternions, tc, qc, DEG)
    track = _hermite(out.knots, out.spline.values, out.spline.slopes, tc)
    assert _deg(track, qc).max() <= DEG
    assert len(out.knots) <= 0.1 * len(f)


def test_the_fit_is_least_squares():
    """Against a dense least-squares solve of the test's own Hermite design matrix."""
    rng = np.random.default_rng(0)
    t = np.sort(rng.uniform(0, 50, 300))
    y = np.stack([np.sin(t / 6), np.cos(t / 4), t / 50], axis=1) + rng.normal(scale=0.01, size=(300, 3))
    knots = np.array([t[0], 7.0, 13.0, 20.0, 31.0, 44.0, t[-1]])
    spline = fit(knots, t, y, alpha=0.0)
    cols = []
    for k in range(len(knots)):
        for part in (0, 1):
            v = np.zeros((len(knots), 1))
            s = np.zeros((len(knots), 1))
            (v if part == 0 else s)[k] = 1.0
            cols.append(_hermite(knots, v, s, t)[:, 0])
    x = np.linalg.lstsq(np.stack(cols, axis=1), y, rcond=None)[0].reshape(len(knots), 2, 3)
    assert np.allclose(spline.values, x[:, 0], atol=1e-9) and np.allclose(spline.slopes, x[:, 1], atol=1e-9)


@pytest.mark.parametrize("n", [1, 2, 3, 6, 17, 64])
def test_block_tridiagonal_solve(n):
    rng = np.random.default_rng(n)
    diag = rng.normal(size=(n, 2, 2))
    diag = diag @ np.swapaxes(diag, 1, 2) + 8 * np.eye(2)
    upper = rng.normal(size=(n, 2, 2))
    rhs = rng.normal(size=(n, 2, 3))
    dense = np.zeros((2 * n, 2 * n))
    for j in range(n):
        dense[2 * j:2 * j + 2, 2 * j:2 * j + 2] = diag[j]
        if j + 1 < n:
            dense[2 * j:2 * j + 2, 2 * j + 2:2 * j + 4] = upper[j]
            dense[2 * j + 2:2 * j + 4, 2 * j:2 * j + 2] = upper[j].T
    x = solve_block_tridiagonal(diag, upper, rhs)
    assert np.allclose(x.reshape(2 * n, 3), np.linalg.solve(dense, rhs.reshape(2 * n, 3)))


@pytest.mark.parametrize("deg", [0.02, 0.1])
def test_a_fine_bound_on_a_smoothly_read_recording_is_kept(deg):
    """The recording read with a C1 curve between its frames (scipy's RotationSpline here):
    a spline with a knot on every frame can follow it, so any bound is kept."""
    from scipy.spatial.transform import RotationSpline
    rec = recording("handheld", 240, 6)
    f, tc = rec.frames, _check_grid(rec.frames)
    qc = RotationSpline(f, _rot(rec.quaternions))(tc).as_quat()[:, [3, 0, 1, 2]]
    out = smooth_rotations(f, rec.quaternions, tc, qc, deg)
    assert _deg(_hermite(out.knots, out.spline.values, out.spline.slopes, tc), qc).max() <= deg

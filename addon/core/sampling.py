"""``sample``: orientations of a keyed flight at arbitrary times, by a chosen method."""

import numpy as np

from ._checks import as_unit_quaternions, as_key_times, as_times
from ._tracks import great_circle, segment_of, run_slerp, run_squad
from .rotation import make_continuous
from .squad import knot_velocities, squad_controls
from .turns import as_turns, wind_keys, wound_track, control_logs

__all__ = ["METHODS", "sample", "evaluate", "prepare_keys", "prepare_segments", "segment_tracks", "squad"]

# Method name -> the fewest keys it needs. A single key is a constant hold for every
# method, so each needs one; the table is where a method needing more would say so.
METHODS = {"SLERP": 1, "SQUAD": 1}


def prepare_keys(keys, key_times, method="SLERP", turns=None):
    """Validate and canonicalize keys: unit, sign-continuous, first key with ``w ≥ 0``.

    The sign of the first nonzero component of the first key is made positive, so
    negating any key, or all of them, leaves every result unchanged. With ``turns``
    (K−1, 3) the signs follow the segments wound past half a turn
    (:func:`addon.core.turns.wind_keys`: a 360° segment ends on the key's negative).

    Returns
    -------
    keys : ndarray, shape (K, 4)
    key_times : ndarray, shape (K,)
    """
    if method not in METHODS:
        raise ValueError(f"unknown method {method!r}: use one of {', '.join(METHODS)}")
    arr = np.asarray(keys, dtype=np.float64)
    if arr.ndim != 2 or arr.shape[-1] != 4:
        raise ValueError(f"keys must have shape (K, 4) (w, x, y, z), got shape {arr.shape}")
    need = METHODS[method]
    if len(arr) < need:
        raise ValueError(f"{method} needs at least {need} key, got {len(arr)}")
    q = make_continuous(as_unit_quaternions(arr, "keys"))
    lead = q[0][np.argmax(q[0] != 0)]
    if lead < 0:
        q = -q
    kt = as_key_times(key_times, len(q))
    turns = as_turns(turns, len(q))
    if turns is not None:
        q = wind_keys(q, turns)[0]
    return q, kt


def prepare_segments(keys, key_times, method="SLERP", turns=None):
    """:func:`prepare_keys` and each segment's log: ``(q, kt, L (K−1, 3) or None, long (K−1,))``.

    ``L`` is None where no segment is wound past half a turn (everything as without turns).
    """
    q, kt = prepare_keys(keys, key_times, method)
    turns = as_turns(turns, len(q))
    q, L, long = wind_keys(q, turns)
    return q, kt, (L if long.any() else None), long


def segment_tracks(q, kt, L, long, method, clamp=False):
    """Each segment's key track and, for SQUAD, its control track, wound where ``long``.

    Returns ``(p (S, 4), theta (S,))`` for SLERP and ``(p, theta, a, b, ap, theta2)``
    for SQUAD: the tracks ``cos(uθ) q_i + sin(uθ) p_i`` and ``cos(uθ₂) a_i + sin(uθ₂) ap_i``.
    """
    p, theta = great_circle(q[:-1], q[1:])
    if L is not None:
        p[long], theta[long] = wound_track(q[:-1][long], L[long])
    if method == "SLERP":
        return p, theta
    a, b = squad_controls(q, kt, clamp, L)
    ap, theta2 = great_circle(a, b)
    if L is not None:
        _, omega = knot_velocities(q, kt, clamp, L)
        h = np.diff(kt)[:, None]
        X, Y = (omega[:-1] * h - L) / 2, (L - omega[1:] * h) / 2          # a = q_i exp(X), b = q_{i+1} exp(Y)
        M = control_logs(a[long], b[long], q[:-1][long], L[long], L[long] - X[long] + Y[long])
        ap[long], theta2[long] = wound_track(a[long], M)
    return p, theta, a, b, ap, theta2


def sample(keys, key_times, times, method="SQUAD", clamp=False, turns=None):
    """Orientation of a keyed flight at ``times``.

    Rules, checked before anything is computed (each violation raises ``ValueError``
    naming the argument and the first bad index):

    - ``keys`` has shape (K, 4), finite, none of zero norm; keys need not be unit
      length (they are normalized) nor sign-continuous (they are made so);
    - ``key_times`` has shape (K,), finite and strictly increasing (frames);
    - ``times`` is finite, of any shape;
    - ``method`` is one of ``METHODS``, and there are at least as many keys as it needs.

    Times before the first key hold the first key and times after the last key hold
    the last key. One key is a constant hold. At a key time the result is the key.

    Parameters
    ----------
    keys : array_like, shape (K, 4)
    key_times : array_like, shape (K,)
    times : array_like, shape (n,) or any shape
    method : {'SLERP', 'SQUAD'}
        ``'SLERP'``: great-circle segments at constant angular speed (C0 at keys).
        ``'SQUAD'``: C1 spherical cubic (see :mod:`addon.core.squad`).
    clamp : bool, default False
        SQUAD only: limit the tangents at keys so the curve never turns back or
        overshoots a key (see :mod:`addon.core.squad`); False is Shoemake's SQUAD.
    turns : array_like, shape (K−1, 3), optional
        Each segment's measured turn, a rotation vector (radians) in its start key's own
        axes; segments past half a turn follow it (:mod:`addon.core.turns`), the others
        are as without.

    Returns
    -------
    ndarray, shape times.shape + (4,)
        Unit quaternions, sign-continuous along sorted times. The array is a
        transposed view of a component-major ``(4, n)`` buffer (F-contiguous), so
        ``out[:, k]`` is contiguous, as per-channel F-curve writes want.
    """
    q, kt, L, long = prepare_segments(keys, key_times, method, turns)
    tracks = segment_tracks(q, kt, L, long, method, clamp) if len(q) > 1 else None
    return evaluate(q, kt, tracks, method, times)


def evaluate(q, kt, tracks, method, times, name="times"):
    """The curve of prepared keys (:func:`prepare_segments`) at ``times``, given its segment
    ``tracks`` (:func:`segment_tracks`; None for one key): what :func:`sample` returns.

    This is the one evaluation of the curve; :class:`addon.core.flight.Flight` calls it with the
    tracks it built once.
    """
    t_in = as_times(times, name)
    shape = t_in.shape
    t = np.clip(t_in.ravel(), kt[0], kt[-1])
    n = len(t)
    out = np.empty((4, n))
    if len(q) == 1 or n == 0:
        out[:] = q[0][:, None]
        return out.T.reshape(shape + (4,))
    seg = segment_of(kt, t)
    h = np.diff(kt)
    q0 = q[:-1]
    p, theta = tracks[:2]
    q0T, pT = np.ascontiguousarray(q0.T), np.ascontiguousarray(p.T)
    if method == "SLERP":
        run_slerp(out, t, seg, kt[:-1], 0.5 * theta / h, q0T, pT)
    else:
        a, b, ap, theta2 = tracks[2:]
        run_squad(out, t, seg, kt[:-1], 1.0 / h, 0.5 * theta, q0T, pT,
                  0.5 * theta2, np.ascontiguousarray(a.T), np.ascontiguousarray(ap.T))
    # The last key exactly, rather than the end of the last segment up to rounding.
    out[:, t >= kt[-1]] = q[-1][:, None]
    return out.T.reshape(shape + (4,))


def squad(keys, key_times, times, clamp=False, turns=None):
    """SQUAD through ``keys`` at ``key_times``, evaluated at ``times``.

    Equivalent to ``sample(keys, key_times, times, 'SQUAD', clamp=clamp)``; see :func:`sample` for
    the validation rules and the module docstring for the tangent formula.

    Parameters
    ----------
    keys : array_like, shape (K, 4)
    key_times : array_like, shape (K,), strictly increasing, in frames
    times : array_like, shape (n,) or any shape
    clamp : bool, default False
        Shoemake's SQUAD (False) or the overshoot limits of the module docstring.

    Returns
    -------
    ndarray, shape times.shape + (4,), unit, sign-continuous
    """
    return sample(keys, key_times, times, "SQUAD", clamp=clamp, turns=turns)

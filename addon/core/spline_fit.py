"""Least-squares C1 cubic Hermite splines on chosen knots (numpy only).

A spline on knots ``τ_0 < … < τ_K`` holds a value ``v_j`` and a slope ``m_j`` (per
channel) at each knot; on ``[τ_j, τ_{j+1}]`` (length ``h``, ``u = (t − τ_j)/h``) it is

    f(t) = h00(u) v_j + h h10(u) m_j + h01(u) v_{j+1} + h h11(u) m_{j+1},

the cubic Hermite curve, which is exactly the Bezier segment whose handles sit a third
of the interval away along the slopes (:mod:`.hermite`, ``λ = 1``): the fitted spline is
what Blender evaluates from keys at the knots. :func:`fit` finds the values and slopes
that minimize ``Σ ‖f(t_i) − y_i‖² + α ∫ ‖f''‖²`` (the small ``α`` only keeps knots with
few samples determined). Each sample touches two neighbouring knots, so the normal
equations are block tridiagonal (2 × 2 blocks): :func:`solve_block_tridiagonal` solves
them by cyclic reduction, vectorized over the blocks (``O(K)`` work, ``log K`` steps).
"""

import numpy as np

__all__ = ["HermiteSpline", "fit", "solve_block_tridiagonal"]

# Gauss–Legendre points on [0, 1] for ∫ f''² (f'' is linear on a segment: 2 points are exact).
_GAUSS_U = 0.5 + np.array([-0.5, 0.5]) / np.sqrt(3.0)


class HermiteSpline:
    """Knots ``knots`` (K + 1,), values ``values`` and slopes ``slopes`` (K + 1, C) per frame."""

    def __init__(self, knots, values, slopes):
        self.knots, self.values, self.slopes = knots, values, slopes

    def segment(self, t):
        """Segment index of each time ``t`` (m,): ``j`` with ``τ_j ≤ t < τ_{j+1}`` (clipped)."""
        return np.clip(np.searchsorted(self.knots, t, side="right") - 1, 0, max(len(self.knots) - 2, 0))

    def __call__(self, t, derivative=0):
        """Values (``derivative=0``), first or second derivatives (per frame) at ``t``: (m, C)."""
        t = np.asarray(t, dtype=np.float64)
        if len(self.knots) == 1:
            return np.repeat(self.values if derivative == 0 else 0 * self.values, len(t), axis=0)
        j, w = _weights(self.knots, t, derivative)
        x = np.stack([self.values, self.slopes], axis=1)                  # (K + 1, 2, C)
        return (np.einsum("mk,mkc->mc", w[:, :2], x[j]) + np.einsum("mk,mkc->mc", w[:, 2:], x[j + 1]))


def _weights(knots, t, derivative=0):
    """Segment ``j`` (m,) and the weights (m, 4) of ``(v_j, m_j, v_{j+1}, m_{j+1})`` at ``t``."""
    j = np.clip(np.searchsorted(knots, t, side="right") - 1, 0, len(knots) - 2)
    h = knots[j + 1] - knots[j]
    u = (t - knots[j]) / h
    if derivative == 0:
        w = [(2 * u - 3) * u * u + 1, h * ((u - 2) * u + 1) * u, (3 - 2 * u) * u * u, h * (u - 1) * u * u]
    elif derivative == 1:
        w = [6 * u * (u - 1) / h, (3 * u - 4) * u + 1, 6 * u * (1 - u) / h, (3 * u - 2) * u]
    else:
        w = [(12 * u - 6) / h ** 2, (6 * u - 4) / h, (6 - 12 * u) / h ** 2, (6 * u - 2) / h]
    return j, np.stack(w, axis=1)


def _segment_sums(j, w, y, n_seg):
    """Per segment (n_seg, 4, 4 + C): Σ wᵀw and Σ wᵀy over the rows ``w`` (m, 4) on segments ``j``
    (m,), non-decreasing (samples sorted in time), with targets ``y`` (m, C) (None: zero)."""
    c = 0 if y is None else y.shape[1]
    out = np.zeros((n_seg, 4, 4 + c))
    if len(j) == 0:
        return out
    rows = w[:, :, None] * (w[:, None, :] if y is None else np.concatenate([w, y], axis=1)[:, None, :])
    starts = np.flatnonzero(np.concatenate([[True], j[1:] != j[:-1]]))
    out[j[starts], :, :rows.shape[2]] = np.add.reduceat(rows, starts, axis=0)
    return out


def _accumulate(sums, n_knots):
    """Normal-equation blocks (diagonal, upper, right-hand side) from the segment sums."""
    diag = np.zeros((n_knots, 2, 2))
    diag[:-1] += sums[:, :2, :2]
    diag[1:] += sums[:, 2:, 2:4]
    upper = np.zeros((n_knots, 2, 2))
    upper[:-1] = sums[:, :2, 2:4]
    rhs = np.zeros((n_knots, 2, sums.shape[2] - 4))
    rhs[:-1] += sums[:, :2, 4:]
    rhs[1:] += sums[:, 2:, 4:]
    return diag, upper, rhs


def fit(knots, t, y, alpha=1e-3, weights=None):
    """The least-squares :class:`HermiteSpline` on ``knots`` through samples ``y`` at ``t``.

    Parameters
    ----------
    knots : array_like, shape (K + 1,), strictly increasing, K ≥ 1, spanning ``t``
    t : array_like, shape (m,), sample times
    y : array_like, shape (m, C), samples
    alpha : float, ≥ 0, weight of ``∫ ‖f''‖² dt`` (frames)
    weights : array_like, shape (m,), optional sample weights (default 1)

    Returns
    -------
    HermiteSpline
    """
    knots = np.asarray(knots, dtype=np.float64)
    t = np.asarray(t, dtype=np.float64)
    y = np.asarray(y, dtype=np.float64)
    j, w = _weights(knots, t)
    if weights is not None:
        sw = np.sqrt(np.asarray(weights, dtype=np.float64))
        w, y = w * sw[:, None], y * sw[:, None]
    # the curvature penalty: two exact Gauss points per segment as extra rows with target 0
    seg = np.arange(len(knots) - 1)
    h = np.diff(knots)
    gt = (knots[:-1, None] + h[:, None] * _GAUSS_U[None, :]).ravel()
    gj, gw = _weights(knots, gt, derivative=2)
    gj = np.repeat(seg, 2)
    gw = gw * np.sqrt(0.5 * alpha * np.repeat(h, 2))[:, None]
    if len(j) > 1 and (np.diff(j) < 0).any():          # the sums run over segments in time order
        order = np.argsort(t, kind="stable")
        j, w, y = j[order], w[order], y[order]
    sums = _segment_sums(j, w, y, len(knots) - 1)
    sums[:, :, :4] += _segment_sums(gj, gw, None, len(knots) - 1)[:, :, :4]
    diag, upper, rhs = _accumulate(sums, len(knots))
    x = solve_block_tridiagonal(diag, upper, rhs)
    return HermiteSpline(knots, x[:, 0, :], x[:, 1, :])


def solve_block_tridiagonal(diag, upper, rhs):
    """Solve the symmetric block tridiagonal system ``U_{j−1}ᵀ x_{j−1} + D_j x_j + U_j x_{j+1} = r_j``.

    Parameters
    ----------
    diag : ndarray, shape (N, b, b), the diagonal blocks ``D_j``
    upper : ndarray, shape (N, b, b), ``U_j`` couples block ``j`` with ``j + 1`` (the last is unused)
    rhs : ndarray, shape (N, b, R)

    Returns
    -------
    ndarray, shape (N, b, R)
    """
    n = len(diag)
    lower = np.zeros_like(upper)
    lower[1:] = np.swapaxes(upper[:-1], 1, 2)
    up = upper.copy()
    up[-1] = 0.0
    return _cyclic_reduction(lower, np.array(diag, dtype=np.float64), up, np.array(rhs, dtype=np.float64)) \
        if n > 1 else np.linalg.solve(diag, rhs)


def _cyclic_reduction(a, b, c, d):
    """``a_j x_{j−1} + b_j x_j + c_j x_{j+1} = d_j`` (``a_0 = c_{N−1} = 0``) by odd–even reduction."""
    n = len(b)
    if n == 1:
        return np.linalg.solve(b, d)
    ev, od = np.arange(0, n, 2), np.arange(1, n, 2)
    binv = np.linalg.inv(b[od])
    ai, ci, di = binv @ a[od], binv @ c[od], binv @ d[od]            # x_odd = di − ai x_left − ci x_right
    a2, b2, c2, d2 = np.zeros_like(a[ev]), b[ev].copy(), np.zeros_like(c[ev]), d[ev].copy()
    left = ev[1:]                                                      # evens with an odd on their left
    k = np.arange(1, len(ev))
    b2[k] -= a[left] @ ci[k - 1]
    d2[k] -= a[left] @ di[k - 1]
    a2[k] = -a[left] @ ai[k - 1]
    r = np.arange(len(od))                                             # evens 2r with an odd 2r + 1 on their right
    b2[r] -= c[ev[r]] @ ai[r]
    d2[r] -= c[ev[r]] @ di[r]
    c2[r] = -c[ev[r]] @ ci[r]
    xe = _cyclic_reduction(a2, b2, c2, d2)
    x = np.empty_like(d)
    x[ev] = xe
    right = np.zeros_like(di)
    has_right = 2 * r + 2 < n
    right[has_right] = ci[has_right] @ xe[r[has_right] + 1]
    x[od] = di - ai @ xe[r] - right
    return x

"""Up-front validation shared by the core functions.

Every public function validates its input here before computing anything, so a bad
argument raises one ``ValueError`` that names the argument, the problem and, for
arrays of quaternions or times, the first offending index.
"""

import numpy as np

__all__ = ["as_quaternions", "as_unit_quaternions", "as_vectors", "as_key_times", "as_times", "vector_norm", "unit_and_norm"]


def _first_index(mask):
    """Index tuple of the first True entry of a boolean array (as ints)."""
    idx = np.unravel_index(int(np.argmax(mask)), mask.shape)
    return tuple(int(i) for i in idx)


def _where(name, idx):
    return f"{name}[{', '.join(map(str, idx))}]" if idx else name


def vector_norm(a):
    """Euclidean norm over the last axis, without underflow or overflow.

    ``sqrt(Σ a²)`` loses all precision once the squares go subnormal (components
    below about 1e-154) and overflows above 1e154; such rows are rescaled by their
    largest component first. The common case costs one ``einsum`` and ``sqrt``.
    """
    n2 = np.einsum("...i,...i->...", a, a)
    bad = (n2 < 1e-290) | (n2 > 1e290)
    if not bad.any():
        return np.sqrt(n2)
    m = np.abs(a).max(axis=-1)
    scaled = a / np.where(m > 0, m, 1.0)[..., None]
    return np.where(bad, m * np.sqrt(np.einsum("...i,...i->...", scaled, scaled)), np.sqrt(n2))


def unit_and_norm(v):
    """Unit vectors along the last axis and their norms, accurate down to subnormals.

    Dividing by the largest component first keeps full precision for vectors whose
    components are tiny (a rotation within 1e-150 rad of the identity, or of a half
    turn). Zero vectors give a zero "unit" vector and norm 0.

    Returns
    -------
    unit : ndarray, same shape as ``v``
    norm : ndarray, shape ``v.shape[:-1]``
    """
    m = np.abs(v).max(axis=-1)
    safe = m > 0
    s = v / np.where(safe, m, 1.0)[..., None]
    ns = np.sqrt(np.einsum("...i,...i->...", s, s))
    unit = s / np.where(safe, ns, 1.0)[..., None]
    return unit, m * ns


def as_quaternions(q, name="q"):
    """Return ``q`` as a float64 array of shape ``(..., 4)``; reject NaN and inf."""
    arr = np.asarray(q, dtype=np.float64)
    if arr.ndim == 0 or arr.shape[-1] != 4:
        raise ValueError(f"{name} must have shape (..., 4) (w, x, y, z), got shape {arr.shape}")
    bad = ~np.isfinite(arr).all(axis=-1)
    if bad.any():
        raise ValueError(f"{_where(name, _first_index(bad))} is not finite")
    return arr


def as_unit_quaternions(q, name="q"):
    """Validate like :func:`as_quaternions`, reject zero norm, and normalize."""
    arr = as_quaternions(q, name)
    n = vector_norm(arr)
    bad = ~(n > 0.0)
    if bad.any():
        raise ValueError(f"{_where(name, _first_index(bad))} has zero norm and is no rotation")
    return arr / n[..., None]


def as_vectors(v, name="v"):
    arr = np.asarray(v, dtype=np.float64)
    if arr.ndim == 0 or arr.shape[-1] != 3:
        raise ValueError(f"{name} must have shape (..., 3), got shape {arr.shape}")
    bad = ~np.isfinite(arr).all(axis=-1)
    if bad.any():
        raise ValueError(f"{_where(name, _first_index(bad))} is not finite")
    return arr


def as_key_times(key_times, n_keys, name="key_times"):
    """Key times as a 1-D float64 array of length ``n_keys``, finite, strictly increasing."""
    t = np.asarray(key_times, dtype=np.float64)
    if t.ndim != 1:
        raise ValueError(f"{name} must be 1-D, got shape {t.shape}")
    if len(t) != n_keys:
        raise ValueError(f"{name} has {len(t)} entries but there are {n_keys} keys; "
                         "give one time per key")
    bad = ~np.isfinite(t)
    if bad.any():
        raise ValueError(f"{name}[{int(np.argmax(bad))}] is not finite")
    steps = np.diff(t)
    if (steps <= 0).any():
        i = int(np.argmax(steps <= 0)) + 1
        raise ValueError(f"{name} must be strictly increasing: {name}[{i}] = {t[i]:g} "
                         f"comes after {name}[{i - 1}] = {t[i - 1]:g}")
    return t


def as_times(times, name="times"):
    """Sample times as a float64 array of any shape; reject NaN and inf."""
    t = np.asarray(times, dtype=np.float64)
    bad = ~np.isfinite(t)
    if bad.any():
        raise ValueError(f"{_where(name, _first_index(bad))} is not finite")
    return t

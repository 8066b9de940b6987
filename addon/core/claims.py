"""The seed paper's section 4 claims for quaternions, as measured facts (numpy only).

Lust 2001 argues: composing rotations is cheaper with quaternions; linear matrix
interpolation (its LinMat) leaves the rotation group; Euler angles suffer gimbal lock;
quaternions are compact (4 numbers, 1 constraint, against 9 and 6). The seed also
quotes "8 multiplications and 4 divisions" for a quaternion product from Bobick 1998;
the plain Hamilton product, as implemented here, takes 16 multiplications and 12
additions, which is what is reported.

Every claim carries a ``plain`` sentence for animators next to its figures.
"""

import time

import numpy as np

from .rotation import to_matrix

__all__ = ["composition", "linmat", "compactness", "gimbal_claim", "seed_claims"]


def _best_time(fn, repeats=5):
    best = np.inf
    for _ in range(repeats):
        t0 = time.perf_counter()
        fn()
        best = min(best, time.perf_counter() - t0)
    return best


def _quaternion_products(a, b):
    """Hamilton products of component arrays ``a, b`` (4, n): 16 multiplications, 12 additions each."""
    aw, ax, ay, az = a
    bw, bx, by, bz = b
    return (aw * bw - ax * bx - ay * by - az * bz,
            aw * bx + ax * bw + ay * bz - az * by,
            aw * by - ax * bz + ay * bw + az * bx,
            aw * bz + ax * by - ay * bx + az * bw)


def _matrix_products(a, b):
    """3×3 matrix products of component arrays ``a, b`` (3, 3, n): 27 multiplications, 18 additions each."""
    return [[a[i][0] * b[0][j] + a[i][1] * b[1][j] + a[i][2] * b[2][j] for j in range(3)] for i in range(3)]


def composition(n=100_000, seed=0):
    """Operation counts and a like-for-like numpy timing of ``n`` compositions both ways.

    Both products are written the same way: component by component on arrays of
    ``n`` rotations (structure of arrays), so each costs its own multiplications and
    additions on whole arrays and the same numpy overhead; best of 5 runs.
    """
    rng = np.random.default_rng(seed)
    qa, qb = rng.normal(size=(2, n, 4))
    qa /= np.linalg.norm(qa, axis=1, keepdims=True)
    qb /= np.linalg.norm(qb, axis=1, keepdims=True)
    ma = np.ascontiguousarray(np.moveaxis(to_matrix(qa), 0, -1))       # (3, 3, n)
    mb = np.ascontiguousarray(np.moveaxis(to_matrix(qb), 0, -1))
    qa, qb = np.ascontiguousarray(qa.T), np.ascontiguousarray(qb.T)    # (4, n)
    t_q = _best_time(lambda: _quaternion_products(qa, qb))
    t_m = _best_time(lambda: _matrix_products(ma, mb))
    q_ns, m_ns = t_q / n * 1e9, t_m / n * 1e9
    ratio = m_ns / q_ns
    faster = (f"quaternions took {q_ns:.1f} ns and matrices {m_ns:.1f} ns per turn "
              f"({ratio:.1f}× {'faster' if ratio >= 1 else 'slower'} with quaternions)")
    return {
        "quaternion_product_multiplications": 16, "quaternion_product_additions": 12,
        "matrix_product_multiplications": 27, "matrix_product_additions": 18,
        "pairs": n,
        "quaternion_product_ns_per_pair": q_ns,
        "matrix_product_ns_per_pair": m_ns,
        "matrix_to_quaternion_time_ratio": ratio,
        "method": f"{n:,} compositions each, component-wise numpy on both sides, best of 5",
        "note": "numpy timings on this machine; the counts are per product",
        "plain": ("Adding one turn to another (say a camera's pan on top of its tilt) takes 16 multiplications "
                  f"with quaternions and 27 with rotation matrices. Timed on {n:,} turns at once, both written "
                  f"the same way, {faster}."),
    }


def linmat(key_quats):
    """How far LinMat, ``(M0 + M1)/2`` of consecutive key poses, is from a rotation.

    Returns the largest orthonormality error ``‖MᵀM − I‖_F``, the smallest determinant
    and the smallest singular value (a rotation has 0, 1 and 1).
    """
    m = to_matrix(np.asarray(key_quats, dtype=np.float64))
    if len(m) < 2:
        return {"pairs": 0, "plain": "One key pose only: there is nothing to blend."}
    mid = 0.5 * (m[:-1] + m[1:])
    err = np.linalg.norm(np.swapaxes(mid, -1, -2) @ mid - np.eye(3), axis=(-2, -1))
    sv = np.linalg.svd(mid, compute_uv=False)
    return {
        "pairs": len(mid),
        "max_orthonormality_error": float(err.max()),
        "min_determinant": float(np.linalg.det(mid).min()),
        "min_singular_value": float(sv.min()),
        "plain": ("Blending two orientations number by number, as rotation matrices (the paper's LinMat), "
                  "does not give an orientation: halfway between your key poses the camera would be squashed, "
                  f"one of its axes shrunk to {100 * float(sv.min()):.0f}% of its length. "
                  "SLERP and SQUAD stay true rotations all the way."),
    }


def compactness():
    return {"quaternion_numbers": 4, "quaternion_constraints": 1,
            "matrix_numbers": 9, "matrix_constraints": 6,
            "constraint_quaternion": "unit length",
            "constraints_matrix": "3 unit rows and 3 orthogonal pairs",
            "plain": ("A quaternion stores an orientation in 4 numbers bound by 1 rule (unit length); a "
                      "rotation matrix needs 9 numbers bound by 6 rules, so it has more ways to drift out of "
                      "shape.")}


def gimbal_claim(twin_metrics):
    """The gimbal-lock claim measured on the twins (kind -> figures), or None without
    both an Euler and a SQUAD twin."""
    if not twin_metrics or "EULER" not in twin_metrics or "SQUAD" not in twin_metrics:
        return None
    e, s = twin_metrics["EULER"], twin_metrics["SQUAD"]
    ratio = e["peak_speed_deg_per_frame"] / max(s["peak_speed_deg_per_frame"], 1e-12)
    n = e["gimbal_frame_count"]
    if n:
        lead = (f"Keyed in Euler angles, this flight spends {n} frame{'s' if n != 1 else ''} near gimbal "
                "lock, where two of the three rotation dials turn the camera about the same axis")
    else:
        lead = "Keyed in Euler angles, this flight stays clear of gimbal lock"
    return {
        "euler_gimbal_frames": n,
        "euler_peak_speed_deg_per_frame": e["peak_speed_deg_per_frame"],
        "squad_peak_speed_deg_per_frame": s["peak_speed_deg_per_frame"],
        "peak_speed_ratio_euler_to_squad": ratio,
        "plain": (f"{lead}; the Euler camera turns at up to {e['peak_speed_deg_per_frame']:.1f}°/frame, "
                  f"{ratio:.1f}× the fastest turn of the SQUAD camera through the same key poses."),
    }


def seed_claims(key_quats, twin_metrics=None):
    """All four claims; ``twin_metrics`` (kind -> figures) adds the measured gimbal case."""
    out = {"composition": composition(), "linmat": linmat(key_quats), "compactness": compactness()}
    g = gimbal_claim(twin_metrics)
    if g is not None:
        out["gimbal_lock"] = g
    return out

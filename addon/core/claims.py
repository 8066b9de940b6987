"""The seed paper's section 4 claims for quaternions, as measured facts (numpy only).

Lust 2001 argues: composing rotations is cheaper with quaternions; linear matrix
interpolation (its LinMat) leaves the rotation group; Euler angles suffer gimbal lock;
quaternions are compact (4 numbers, 1 constraint, against 9 and 6). The seed also
quotes "8 multiplications and 4 divisions" for a quaternion product from Bobick 1998;
the plain Hamilton product, as implemented here, takes 16 multiplications and 12
additions, which is what is reported.
"""

import time

import numpy as np

from .algebra import multiply
from .rotation import to_matrix

__all__ = ["composition", "linmat", "compactness", "seed_claims"]


def _best_time(fn, repeats=5):
    best = np.inf
    for _ in range(repeats):
        t0 = time.perf_counter()
        fn()
        best = min(best, time.perf_counter() - t0)
    return best


def composition(n=100_000, seed=0):
    """Operation counts and a numpy timing of composing ``n`` rotation pairs both ways."""
    rng = np.random.default_rng(seed)
    qa, qb = rng.normal(size=(2, n, 4))
    ma, mb = to_matrix(qa), to_matrix(qb)
    t_q = _best_time(lambda: multiply(qa, qb))
    t_m = _best_time(lambda: np.matmul(ma, mb))
    return {
        "quaternion_product_multiplications": 16, "quaternion_product_additions": 12,
        "matrix_product_multiplications": 27, "matrix_product_additions": 18,
        "pairs": n,
        "quaternion_product_ns_per_pair": t_q / n * 1e9,
        "matrix_product_ns_per_pair": t_m / n * 1e9,
        "note": "numpy timings on this machine; the counts are per product",
    }


def linmat(key_quats):
    """How far LinMat, ``(M0 + M1)/2`` of consecutive key poses, is from a rotation.

    Returns the largest orthonormality error ``‖MᵀM − I‖_F``, the smallest determinant
    and the smallest singular value (a rotation has 0, 1 and 1).
    """
    m = to_matrix(np.asarray(key_quats, dtype=np.float64))
    if len(m) < 2:
        return {"pairs": 0}
    mid = 0.5 * (m[:-1] + m[1:])
    err = np.linalg.norm(np.swapaxes(mid, -1, -2) @ mid - np.eye(3), axis=(-2, -1))
    sv = np.linalg.svd(mid, compute_uv=False)
    return {
        "pairs": len(mid),
        "max_orthonormality_error": float(err.max()),
        "min_determinant": float(np.linalg.det(mid).min()),
        "min_singular_value": float(sv.min()),
    }


def compactness():
    return {"quaternion_numbers": 4, "quaternion_constraints": 1,
            "matrix_numbers": 9, "matrix_constraints": 6,
            "constraint_quaternion": "unit length",
            "constraints_matrix": "3 unit rows and 3 orthogonal pairs"}


def seed_claims(key_quats, twin_metrics=None):
    """All four claims; ``twin_metrics`` (kind -> metrics) adds the measured gimbal case."""
    out = {"composition": composition(), "linmat": linmat(key_quats), "compactness": compactness()}
    if twin_metrics and "EULER" in twin_metrics and "SQUAD" in twin_metrics:
        e, s = twin_metrics["EULER"], twin_metrics["SQUAD"]
        out["gimbal_lock"] = {
            "euler_gimbal_frames": e["gimbal_frame_count"],
            "euler_peak_speed_deg_per_frame": e["peak_speed_deg_per_frame"],
            "squad_peak_speed_deg_per_frame": s["peak_speed_deg_per_frame"],
            "peak_speed_ratio_euler_to_squad": e["peak_speed_deg_per_frame"] / max(s["peak_speed_deg_per_frame"], 1e-12),
        }
    return out

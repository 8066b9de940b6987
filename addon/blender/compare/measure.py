"""Measuring the twins: what the depsgraph evaluates for each, and its figures."""

import numpy as np

from ... import core
from ...core.metrics import flight_metrics, key_probe_times, travel_figures
from ..animation import depsgraph
from ..animation.bone_target import twin_target
from ..stack import sources

__all__ = ["evaluate_twin", "evaluate_twins", "measure_twins"]


def evaluate_twin(twin, times):
    """What the depsgraph evaluates for a twin's rotation at ``times``.

    Returns ``(quats (n, 4), euler (n, 3) or None, raw_norms (n,) or None)``: the
    twin's world orientation (after parents and constraints); for an Euler twin its
    own channel values, for a quaternion-mode twin the length of the per-channel
    interpolated quaternion before Blender normalizes it.
    """
    return evaluate_twins({"twin": twin}, times)["twin"]


def evaluate_twins(twins, times):
    """:func:`evaluate_twin` of every twin (dict kind -> twin) in one pass over ``times``."""
    out = {}
    targets = [twin_target(t) for t in twins.values()]
    for kind, (q, channel, path) in zip(twins, depsgraph.evaluated_rotations(targets, times)):
        euler = channel if path == "rotation_euler" else None
        norms = np.linalg.norm(channel, axis=1) if path == "rotation_quaternion" else None
        out[kind] = (q, euler, norms)
    return out


def measure_twins(twins, key_frames, options, key_turns_deg=None):
    """Figures of every twin from what the depsgraph evaluates (``key_turns_deg`` (K−1,):
    the user's turn per segment, see ``core.metrics.flight_metrics``).

    Sampled on ``core.sample_grid(key_frames, options.subframes)``, plus the one-sided
    samples around each interior key that the velocity jumps are measured from.

    Returns
    -------
    metrics : dict kind -> figures (``core.metrics.flight_metrics``)
    times : ndarray (n,), the grid
    evaluated : dict kind -> ``(quats, euler, raw_norms)`` on the grid
    """
    kf = np.asarray(key_frames, dtype=np.float64)
    t = core.sample_grid(kf, options.subframes)
    probes = key_probe_times(kf)
    both = evaluate_twins(twins, np.concatenate([t, probes.ravel()]))
    n = len(t)
    evaluated = {k: (q[:n], None if e is None else e[:n], None if r is None else r[:n])
                 for k, (q, e, r) in both.items()}
    reference = evaluated["SQUAD"][0] if "SQUAD" in evaluated else None
    out = {}
    for kind, (q, euler, norms) in evaluated.items():
        # |q| shrinking between keys is only seen where the curves decide the rotation
        shrink = kind == "QUATERNION" and not sources.overriding_constraints(twin_target(twins[kind]))
        m = flight_metrics(q, t, kf, reference, options.euler_order, options.margin_deg, euler,
                           norms if shrink else None,
                           key_probes=both[kind][0][n:].reshape(probes.shape + (4,)))
        m.update(travel_figures(q[np.abs(t[:, None] - kf).argmin(axis=0)], m["travelled_deg"], key_turns_deg))
        m["name"] = twins[kind].name
        out[kind] = m
    return out, t, evaluated

"""Measuring the twins: what the depsgraph evaluates for each, and its figures.

The one home of what each figure is measured on. The motion figures (angular speed,
acceleration, velocity jumps, travel, deviation from SQUAD, channel steps, quaternion
norms) are the compared target's own: an object's, or a pose bone's world rotation.
Gimbal proximity is a property of rotation channels: it is counted on the rotation the
twin's own channels hold (the Euler twin's angles; the other twins' quaternion channels in
the same Euler order), which for a parented object or a bone is not its world rotation.
The view figures (the horizon tilt and where the twin looks: the roll
and trace pictures) are measured on what the twin's clip panel sees through
(:func:`view_target`): for a camera carried by a bone, that camera, whose axes are not the
bone's. A constant mount changes no motion figure (the world angular velocity of
``q · mount`` is that of ``q``), but it turns the horizon and the view.
"""

import numpy as np

from ... import core
from ...core.metrics import flight_metrics, key_probe_times, travel_figures
from ..animation import depsgraph
from ..animation.bone_target import twin_target
from ..animation.target import Target
from ..animation.twin_marks import carried_camera
from ..stack import sources

__all__ = ["evaluate_twin", "evaluate_twins", "view_target", "measure_twins"]


def evaluate_twin(twin, times):
    """What the depsgraph evaluates for a twin's rotation at ``times``.

    Returns ``(quats (n, 4), euler (n, 3) or None, raw_norms (n,) or None)``: the
    twin's world orientation (after parents and constraints); for an Euler twin its
    own channel values, for a quaternion-mode twin the length of the per-channel
    interpolated quaternion before Blender normalizes it.
    """
    return evaluate_twins({"twin": twin}, times)["twin"]


def evaluate_twins(twins, times, views=None, channels=None):
    """:func:`evaluate_twin` of every twin (dict kind -> twin) in one pass over ``times``.

    With a dict ``views``, also fills it with kind -> the world orientation (n, 4) of each
    twin's :func:`view_target`, in the same pass; with a dict ``channels``, with kind -> the
    rotation (n, 4) a quaternion-mode twin's own channels hold (normalized, as Blender does)."""
    out = {}
    targets = [twin_target(t) for t in twins.values()]
    seen = [view_target(t) for t in twins.values()] if views is not None else targets
    extra = {k: v for k, v, own in zip(twins, seen, targets) if v != own}      # cameras bone twins carry
    rotations = depsgraph.evaluated_rotations(targets + list(extra.values()), times)
    for kind, (q, channel, path) in zip(twins, rotations):
        euler = channel if path == "rotation_euler" else None
        norms = np.linalg.norm(channel, axis=1) if path == "rotation_quaternion" else None
        out[kind] = (q, euler, norms)
        if channels is not None and norms is not None:
            channels[kind] = np.where(norms[:, None] > 0, channel / np.where(norms > 0, norms, 1.0)[:, None],
                                      [1.0, 0.0, 0.0, 0.0])
    if views is not None:
        views.update({k: out[k][0] for k in twins})
        views.update({k: q for k, (q, _, _) in zip(extra, rotations[len(targets):])})
    return out


def view_target(twin):
    """What a twin's view figures are measured on: the camera a bone twin carries (what its clip panel
    shows), else the twin's own target (an object twin is the camera; a bone that carries no camera is
    seen by its own axes)."""
    camera = carried_camera(twin)
    return Target(camera) if camera is not None else twin_target(twin)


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
    views : dict kind -> (n, 4), the world orientation of each twin's :func:`view_target` on the grid
    """
    kf = np.asarray(key_frames, dtype=np.float64)
    t = core.sample_grid(kf, options.subframes)
    probes = key_probe_times(kf)
    views, channels = {}, {}
    both = evaluate_twins(twins, np.concatenate([t, probes.ravel()]), views, channels)
    n = len(t)
    views = {k: q[:n] for k, q in views.items()}
    evaluated = {k: (q[:n], None if e is None else e[:n], None if r is None else r[:n])
                 for k, (q, e, r) in both.items()}
    reference = evaluated["SQUAD"][0] if "SQUAD" in evaluated else None
    out = {}
    for kind, (q, euler, norms) in evaluated.items():
        # |q| shrinking between keys is only seen where the curves decide the rotation
        shrink = kind == "QUATERNION" and not sources.overriding_constraints(twin_target(twins[kind]))
        held = channels.get(kind)
        m = flight_metrics(q, t, kf, reference, options.euler_order, options.margin_deg, euler,
                           norms if shrink else None,
                           key_probes=both[kind][0][n:].reshape(probes.shape + (4,)),
                           gimbal_euler=None if held is None else core.to_euler(held[:n], options.euler_order))
        m.update(travel_figures(q[np.abs(t[:, None] - kf).argmin(axis=0)], m["travelled_deg"], key_turns_deg))
        m["name"] = twins[kind].name
        out[kind] = m
    return out, t, evaluated, views

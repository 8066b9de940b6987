"""Key poses for the rotation-key tests (the sample gimbal dive, as (frames, quaternions))."""

from addon.samples.flights import gimbal_dive


def dive():
    f = gimbal_dive()
    return f.frames, f.quaternions

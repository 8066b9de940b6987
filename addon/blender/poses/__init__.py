"""Key poses: read from the target's animation, added by hand, listed for a bake."""

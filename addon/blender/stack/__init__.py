"""The user's animation and transform stack: what a bake or a twin must keep, warn about or refuse."""

"""The bake: key poses in, ordinary Bezier keyframes out, the user's animation kept."""

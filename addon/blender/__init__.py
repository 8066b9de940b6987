"""The Blender library, in data-flow order: animation (what is animated: targets, actions, F-curves),
stack (the user's transform stack), poses (key poses), bake, compare, output (metrics, clips, farm
files) and operations (what the operators and the CLI share). Properties, operators and panels are
:mod:`addon.ui`'s.

Imports bpy; imports ``addon.core``, never the other way round.
"""

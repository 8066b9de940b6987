"""Everything Blender-facing: properties, operators, panels, F-curve access.

Imports bpy; imports ``addon.core``, never the other way round.
"""

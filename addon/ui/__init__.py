"""The Blender UI: properties, operators, the Flight tab and registration (above the library)."""

"""Pictures and clips: numpy rasterized charts (this package), Blender renders (later)."""

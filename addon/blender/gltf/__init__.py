"""glTF export of baked flights, exact (issue 25).

``flights.py`` finds the scene's baked flights and reads their own rotation keys; ``extension.py``
is the glTF-Blender-IO user extension (``glTF2ExportUserExtension``) that writes each flight's
rotation sampler as CUBICSPLINE from those keys (or LINEAR slerp samples within the bake's
tolerance), through the exporter's own axis conversion and camera correction; ``gltf_file.py``
reads a written .gltf/.glb; ``checker.py`` plays it by the specification against Blender's playback.
"""

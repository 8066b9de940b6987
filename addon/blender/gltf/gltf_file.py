"""A written .gltf/.glb read back and played by the specification (no bpy): accessors, nodes, and each
node's world matrix at any times under one animation (:func:`addon.core.gltf_curves.evaluate_sampler`)."""

import base64
import json
import os
import struct

import numpy as np

from ... import core
from ...core import gltf_curves as gc
from ...problems import Refused, refusal

__all__ = ["GltfFile", "read", "glb_to_embedded_gltf"]

_COMPONENTS = {5126: ("<f4", None), 5120: ("<i1", 127.0), 5121: ("<u1", 255.0), 5122: ("<i2", 32767.0),
               5123: ("<u2", 65535.0), 5125: ("<u4", None)}
_WIDTH = {"SCALAR": 1, "VEC2": 2, "VEC3": 3, "VEC4": 4, "MAT4": 16}


def read(path):
    """The file at ``path`` (.glb by its magic, else .gltf JSON): :class:`GltfFile`. Raises ``ValueError``
    with one line where it is no glTF file."""
    with open(path, "rb") as f:
        data = f.read()
    folder = os.path.dirname(os.path.abspath(path))
    if data[:4] == b"glTF":
        if len(data) < 20:
            raise Refused([refusal(f"{path}: a truncated .glb", path)])
        length, kind = struct.unpack_from("<II", data, 12)
        doc = json.loads(data[20:20 + length].decode("utf-8"))
        rest = data[20 + length:]
        binary = rest[8:8 + struct.unpack_from("<I", rest, 0)[0]] if len(rest) >= 8 else b""
        return GltfFile(doc, folder, binary)
    try:
        doc = json.loads(data.decode("utf-8"))
    except (UnicodeDecodeError, json.JSONDecodeError):
        raise Refused([refusal(f"{path}: is neither a .glb nor a .gltf (JSON) file", path)]) from None
    if not isinstance(doc, dict) or "asset" not in doc:
        raise Refused([refusal(f"{path}: is JSON but no glTF (no asset)", path)])
    return GltfFile(doc, folder, None)


def glb_to_embedded_gltf(glb, gltf):
    """Write the .glb ``glb`` as the one-file .gltf ``gltf`` (its binary chunk a base64 data URI)."""
    g = read(glb)
    doc = dict(g.doc)
    if g._glb is not None and doc.get("buffers"):
        doc["buffers"] = [dict(doc["buffers"][0], uri="data:application/octet-stream;base64,"
                               + base64.b64encode(g._glb).decode("ascii"))] + doc["buffers"][1:]
    with open(gltf, "w", encoding="utf-8") as f:
        json.dump(doc, f, separators=(",", ":"))


class GltfFile:
    def __init__(self, doc, folder, binary):
        self.doc, self.folder, self._glb = doc, folder, binary
        self._buffers = {}
        self.nodes = doc.get("nodes", [])
        self.animations = doc.get("animations", [])
        self.parent = {}
        for i, n in enumerate(self.nodes):
            for c in n.get("children", []):
                self.parent[c] = i

    def buffer(self, i):
        if i not in self._buffers:
            uri = self.doc["buffers"][i].get("uri")
            if uri is None:
                self._buffers[i] = self._glb
            elif uri.startswith("data:"):
                self._buffers[i] = base64.b64decode(uri.split(",", 1)[1])
            else:
                with open(os.path.join(self.folder, uri), "rb") as f:
                    self._buffers[i] = f.read()
        return self._buffers[i]

    def accessor(self, i):
        """Accessor ``i`` as float64 (count, width) (normalized integers scaled as the spec says)."""
        acc = self.doc["accessors"][i]
        dtype, scale = _COMPONENTS[acc["componentType"]]
        width, count = _WIDTH[acc["type"]], acc["count"]
        view = self.doc["bufferViews"][acc["bufferView"]]
        data = self.buffer(view["buffer"])
        start = view.get("byteOffset", 0) + acc.get("byteOffset", 0)
        item = np.dtype(dtype).itemsize * width
        stride = view.get("byteStride", item)
        rows = np.array([np.frombuffer(data, dtype, width, start + k * stride) for k in range(count)]) \
            if stride != item else np.frombuffer(data, dtype, width * count, start).reshape(count, width)
        out = rows.astype(np.float64)
        if acc.get("normalized") and scale:
            out = np.maximum(out / scale, -1.0)
        return out

    def animation_bytes(self):
        """Bytes of the accessors the animations' samplers use."""
        seen = {s[k] for a in self.animations for s in a.get("samplers", []) for k in ("input", "output")}
        out = 0
        for i in seen:
            acc = self.doc["accessors"][i]
            out += acc["count"] * _WIDTH[acc["type"]] * np.dtype(_COMPONENTS[acc["componentType"]][0]).itemsize
        return out

    def find_node(self, name, under=None):
        """The index of the node named ``name`` (below node ``under`` where given), or None."""
        for i, n in enumerate(self.nodes):
            if n.get("name") == name and (under is None or self._below(i, under)):
                return i
        return None

    def _below(self, i, top):
        while i in self.parent:
            i = self.parent[i]
            if i == top:
                return True
        return False

    def channel(self, animation, node, path="rotation"):
        """``(times, values, interpolation)`` of ``animation``'s channel on ``node``'s ``path``, or None."""
        anim = self.animations[animation]
        for ch in anim.get("channels", []):
            if ch["target"].get("node") == node and ch["target"]["path"] == path:
                s = anim["samplers"][ch["sampler"]]
                return self.accessor(s["input"])[:, 0], self.accessor(s["output"]), s.get("interpolation", "LINEAR")
        return None

    def animation_of(self, node, name=None):
        """The animation with a rotation channel on ``node`` (the one named ``name`` first), or None."""
        hits = [i for i in range(len(self.animations)) if self.channel(i, node) is not None]
        named = [i for i in hits if self.animations[i].get("name") == name]
        return (named or hits or [None])[0]

    def world_matrices(self, node, animation, seconds):
        """World 4×4 matrices (m, 4, 4) of ``node`` at ``seconds`` under ``animation`` (None: the rest)."""
        t = np.atleast_1d(np.asarray(seconds, np.float64))
        out = np.broadcast_to(np.eye(4), (len(t), 4, 4)).copy()
        chain = [node]
        while chain[-1] in self.parent:
            chain.append(self.parent[chain[-1]])
        for i in reversed(chain):
            out = out @ self._local(i, animation, t)
        return out

    def _local(self, i, animation, t):
        n, m = self.nodes[i], len(t)
        if "matrix" in n:
            return np.broadcast_to(np.array(n["matrix"], np.float64).reshape(4, 4).T, (m, 4, 4)).copy()
        trs = {"translation": np.array(n.get("translation", [0, 0, 0]), float),
               "rotation": np.array(n.get("rotation", [0, 0, 0, 1]), float),
               "scale": np.array(n.get("scale", [1, 1, 1]), float)}
        vals = {k: np.broadcast_to(v, (m, len(v))) for k, v in trs.items()}
        if animation is not None:
            for path in trs:
                ch = self.channel(animation, i, path)
                if ch is not None:
                    vals[path] = gc.evaluate_sampler(ch[0], ch[1], ch[2], t, rotation=(path == "rotation"))
        out = np.zeros((m, 4, 4))
        out[:, :3, :3] = core.to_matrix(gc.from_gltf_order(vals["rotation"])) * vals["scale"][:, None, :]
        out[:, :3, 3] = vals["translation"]
        out[:, 3, 3] = 1.0
        return out

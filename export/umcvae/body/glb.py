"""A minimal glTF 2.0 binary (.glb) container: pack numpy arrays into one BIN chunk, read them back.

Only what the body asset needs (one buffer, tightly packed accessors, no sparse accessors, no
strides): small enough to read, and deterministic (same arrays and JSON -> same bytes).
"""
import json
import struct

import numpy as np

GLB_MAGIC = 0x46546C67  # b"glTF"
CHUNK_JSON = 0x4E4F534A
CHUNK_BIN = 0x004E4942

# glTF componentType codes <-> numpy dtypes
COMPONENT_TYPES = {5121: np.uint8, 5123: np.uint16, 5125: np.uint32, 5126: np.float32}
COMPONENT_CODES = {np.dtype(v): k for k, v in COMPONENT_TYPES.items()}
TYPE_SIZES = {"SCALAR": 1, "VEC2": 2, "VEC3": 3, "VEC4": 4, "MAT4": 16}
TYPE_BY_SIZE = {1: "SCALAR", 2: "VEC2", 3: "VEC3", 4: "VEC4", 16: "MAT4"}


class GlbBuilder:
    """Collects arrays as accessors of one binary buffer; `to_bytes(gltf)` writes the file."""

    def __init__(self):
        self.accessors, self.buffer_views, self._chunks, self._length = [], [], [], 0

    def add(self, array, target=None, normalized=False, with_bounds=False, type_=None):
        """Adds an array [count, n] (or [count] for SCALAR, [count, 4, 4] for MAT4); returns the accessor index."""
        a = np.ascontiguousarray(array)
        if a.dtype not in COMPONENT_CODES:
            raise TypeError(f"dtype {a.dtype} has no glTF component type")
        count = a.shape[0]
        width = int(np.prod(a.shape[1:])) if a.ndim > 1 else 1
        if a.ndim == 3:  # MAT4: glTF stores column-major, numpy rows are rows -> transpose
            a = np.ascontiguousarray(np.transpose(a, (0, 2, 1)))
        pad = (-self._length) % 4  # every bufferView starts 4-byte aligned (float data needs it)
        if pad:
            self._chunks.append(b"\0" * pad)
            self._length += pad
        data = a.tobytes()
        view = {"buffer": 0, "byteOffset": self._length, "byteLength": len(data)}
        if target is not None:
            view["target"] = target
        self.buffer_views.append(view)
        self._chunks.append(data)
        self._length += len(data)
        accessor = {
            "bufferView": len(self.buffer_views) - 1,
            "componentType": COMPONENT_CODES[a.dtype],
            "count": int(count),
            "type": type_ or TYPE_BY_SIZE[width],
        }
        if normalized:
            accessor["normalized"] = True
        if with_bounds:  # required by glTF for POSITION and morph-target POSITION
            flat = a.reshape(count, width)
            accessor["min"] = [float(v) for v in flat.min(0)]
            accessor["max"] = [float(v) for v in flat.max(0)]
        self.accessors.append(accessor)
        return len(self.accessors) - 1

    def binary(self):
        """The BIN chunk payload (padded to 4 bytes with zeros)."""
        data = b"".join(self._chunks)
        return data + b"\0" * ((-len(data)) % 4)

    def to_bytes(self, gltf):
        """gltf: the JSON document without accessors/bufferViews/buffers; returns the .glb bytes."""
        binary = self.binary()
        doc = dict(gltf, accessors=self.accessors, bufferViews=self.buffer_views,
                   buffers=[{"byteLength": len(binary)}])
        text = json.dumps(doc, separators=(",", ":"), sort_keys=True).encode("utf-8")
        text += b" " * ((-len(text)) % 4)  # the JSON chunk is padded with spaces (spec)
        total = 12 + 8 + len(text) + 8 + len(binary)
        return b"".join((
            struct.pack("<III", GLB_MAGIC, 2, total),
            struct.pack("<II", len(text), CHUNK_JSON), text,
            struct.pack("<II", len(binary), CHUNK_BIN), binary,
        ))


def read_glb(data):
    """bytes -> (gltf JSON dict, BIN chunk bytes). Raises ValueError on a damaged container."""
    if len(data) < 20:
        raise ValueError(f"body asset truncated: {len(data)} bytes is shorter than a glb header")
    magic, version, total = struct.unpack_from("<III", data, 0)
    if magic != GLB_MAGIC:
        raise ValueError("body asset is not a glb file (bad magic)")
    if version != 2:
        raise ValueError(f"body asset has glTF version {version}, expected 2")
    if total != len(data):
        raise ValueError(f"body asset truncated: header says {total} bytes, file has {len(data)}")
    json_len, json_type = struct.unpack_from("<II", data, 12)
    if json_type != CHUNK_JSON or 20 + json_len > len(data):
        raise ValueError("body asset truncated: JSON chunk incomplete")
    gltf = json.loads(data[20:20 + json_len].decode("utf-8"))
    offset = 20 + json_len
    binary = b""
    if offset + 8 <= len(data):
        bin_len, bin_type = struct.unpack_from("<II", data, offset)
        if bin_type != CHUNK_BIN or offset + 8 + bin_len > len(data):
            raise ValueError("body asset truncated: BIN chunk incomplete")
        binary = data[offset + 8:offset + 8 + bin_len]
    return gltf, binary


def read_accessor(gltf, binary, index):
    """Accessor `index` as a numpy array [count, n] ([count] for SCALAR, [count, 4, 4] for MAT4)."""
    acc = gltf["accessors"][index]
    view = gltf["bufferViews"][acc["bufferView"]]
    dtype = np.dtype(COMPONENT_TYPES[acc["componentType"]])
    width = TYPE_SIZES[acc["type"]]
    start = view.get("byteOffset", 0) + acc.get("byteOffset", 0)
    nbytes = acc["count"] * width * dtype.itemsize
    if start + nbytes > len(binary) or nbytes > view["byteLength"]:
        raise ValueError(f"body asset truncated: accessor {index} runs past the binary buffer")
    a = np.frombuffer(binary, dtype=dtype, count=acc["count"] * width, offset=start)
    if acc.get("normalized"):
        a = a.astype(np.float32) / np.iinfo(dtype).max
    if acc["type"] == "MAT4":
        return a.reshape(-1, 4, 4).transpose(0, 2, 1)
    return a.reshape(-1, width) if width > 1 else a.copy()

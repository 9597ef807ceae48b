"""The body asset (public/models/body.glb): a skinned mesh rigged to SMPL's 24 joints.

File contract: docs/architecture.md, "Body asset". Rest pose = SMPL-style T-pose with
world-aligned joint frames; metres, Y up, +Z forward, +X the body's left, soles at y = 0.
`write_body` and `load_body` are exact inverses (float32 on disk); both validate, so a broken
asset is refused where it is made and where it is read, with a message naming the problem.
"""
import dataclasses
import hashlib

import numpy as np

from umcvae.body.glb import GlbBuilder, read_accessor, read_glb
from umcvae.skeleton import NUM_JOINTS, SMPL_JOINTS, SMPL_PARENTS

WEIGHT_SUM_TOLERANCE = 1e-3  # float32 weights of 4 influences sum to 1 within ~1e-6; 1e-3 catches real damage
BIND_TOLERANCE_M = 1e-4


@dataclasses.dataclass
class BodyAsset:
    """Arrays of one body (float32 / int64 numpy). V vertices, F triangles, S shape blend shapes.

    vertices [V,3] rest (T-pose) positions in metres; faces [F,3]; uvs [V,2] (or None);
    joints_rest [24,3]; parents [24] (SMPL_PARENTS); skin_joints [V,4] joint indices;
    skin_weights [V,4] summing to 1; shape_names [S]; shape_vertex_dirs [S,V,3] and
    shape_joint_dirs [S,24,3]: offsets in metres per unit of each shape value;
    unique_vertex_count: vertices [unique_vertex_count:] are copies made at UV seams (same
    position and skinning as an earlier vertex), so a vertex loss can skip them;
    info: free-form metadata written to the glb's asset.extras (license, credits, source).
    """
    vertices: np.ndarray
    faces: np.ndarray
    uvs: np.ndarray | None
    joints_rest: np.ndarray
    parents: tuple
    skin_joints: np.ndarray
    skin_weights: np.ndarray
    shape_names: list
    shape_vertex_dirs: np.ndarray
    shape_joint_dirs: np.ndarray
    joint_names: tuple = SMPL_JOINTS
    unique_vertex_count: int = -1
    info: dict = dataclasses.field(default_factory=dict)

    def __post_init__(self):
        if self.unique_vertex_count < 0:
            self.unique_vertex_count = len(self.vertices)

    @property
    def num_vertices(self):
        return len(self.vertices)


def check_parents_tree(parents):
    """Raises ValueError unless `parents` (-1 = root) describes one tree over all joints."""
    n = len(parents)
    roots = [j for j, p in enumerate(parents) if p == -1]
    if len(roots) != 1:
        raise ValueError(f"body asset: joint parents are not a tree ({len(roots)} roots, expected 1)")
    for j, p in enumerate(parents):
        if p != -1 and not 0 <= p < n:
            raise ValueError(f"body asset: joint parents are not a tree (joint {j} has parent {p})")
    for j in range(n):  # walking up from every joint must reach the root within n steps
        k, steps = j, 0
        while parents[k] != -1:
            k, steps = parents[k], steps + 1
            if steps > n:
                raise ValueError(f"body asset: joint parents are not a tree (cycle through joint {j})")


def validate(asset):
    """Raises ValueError naming the first inconsistency of a BodyAsset."""
    v = asset.num_vertices
    if asset.vertices.ndim != 2 or asset.vertices.shape[1] != 3 or v == 0:
        raise ValueError(f"body asset: vertices have shape {asset.vertices.shape}, expected [V,3]")
    for name, arr, width in (("skin_joints", asset.skin_joints, 4), ("skin_weights", asset.skin_weights, 4),
                             ("uvs", asset.uvs, 2)):
        if arr is None and name == "uvs":
            continue
        if arr.shape != (v, width):
            raise ValueError(f"body asset: {name} has shape {tuple(arr.shape)}, expected ({v}, {width}) "
                             "(one row per vertex)")
    if asset.faces.ndim != 2 or asset.faces.shape[1] != 3:
        raise ValueError(f"body asset: faces have shape {asset.faces.shape}, expected [F,3]")
    if asset.faces.size and (asset.faces.min() < 0 or asset.faces.max() >= v):
        raise ValueError(f"body asset: face index {int(asset.faces.max())} out of range for {v} vertices")
    for j, name in enumerate(SMPL_JOINTS):
        got = asset.joint_names[j] if j < len(asset.joint_names) else ""
        if got != name:
            raise ValueError(f"body asset: joint names differ from SMPL_JOINTS (joint {j} is '{got}', expected '{name}')")
    if len(asset.parents) != NUM_JOINTS or asset.joints_rest.shape != (NUM_JOINTS, 3):
        raise ValueError(f"body asset: skin has {len(asset.parents)} joints, expected {NUM_JOINTS}")
    check_parents_tree(list(asset.parents))
    if tuple(asset.parents) != SMPL_PARENTS:
        raise ValueError("body asset: joint parents are a tree but differ from SMPL_PARENTS")
    if asset.skin_joints.min() < 0 or asset.skin_joints.max() >= NUM_JOINTS:
        bad = int(np.argwhere((asset.skin_joints < 0) | (asset.skin_joints >= NUM_JOINTS))[0, 0])
        raise ValueError(f"body asset: joint index out of range at vertex {bad}")
    sums = asset.skin_weights.astype(np.float64).sum(1)
    bad = np.flatnonzero(np.abs(sums - 1.0) > WEIGHT_SUM_TOLERANCE)
    if bad.size:
        raise ValueError(f"body asset: skin weights of vertex {int(bad[0])} sum to {sums[bad[0]]:.6f}, expected 1 "
                         f"({bad.size} vertices off)")
    s = len(asset.shape_names)
    if asset.shape_vertex_dirs.shape != (s, v, 3):
        raise ValueError(f"body asset: shape_vertex_dirs has shape {tuple(asset.shape_vertex_dirs.shape)}, "
                         f"expected ({s}, {v}, 3)")
    if asset.shape_joint_dirs.shape != (s, NUM_JOINTS, 3):
        raise ValueError(f"body asset: shape_joint_dirs has shape {tuple(asset.shape_joint_dirs.shape)}, "
                         f"expected ({s}, {NUM_JOINTS}, 3)")
    if not 0 < asset.unique_vertex_count <= v:
        raise ValueError(f"body asset: unique_vertex_count {asset.unique_vertex_count} not in 1..{v}")
    for name in ("vertices", "joints_rest", "skin_weights", "shape_vertex_dirs", "shape_joint_dirs"):
        if not np.isfinite(getattr(asset, name)).all():
            raise ValueError(f"body asset: {name} has non-finite values")


def vertex_normals(vertices, faces):
    """[V,3] unit normals, area-weighted, shared by vertices at the same position so UV seams shade smoothly."""
    v = vertices.astype(np.float64)
    face_n = np.cross(v[faces[:, 1]] - v[faces[:, 0]], v[faces[:, 2]] - v[faces[:, 0]])
    _, weld = np.unique(vertices, axis=0, return_inverse=True)
    weld = weld.reshape(-1)
    acc = np.zeros((weld.max() + 1, 3))
    for k in range(3):
        np.add.at(acc, weld[faces[:, k]], face_n)
    n = acc[weld]
    return (n / np.maximum(np.linalg.norm(n, axis=1, keepdims=True), 1e-12)).astype(np.float32)


def to_glb_bytes(asset):
    """BodyAsset -> .glb bytes (deterministic). asset.extras records the BIN chunk's sha256."""
    validate(asset)
    v = asset.num_vertices
    b = GlbBuilder()
    index_dtype = np.uint16 if v < 65535 else np.uint32  # 65535 is reserved as primitive restart
    indices = b.add(asset.faces.reshape(-1).astype(index_dtype), target=34963)
    positions = b.add(asset.vertices.astype(np.float32), target=34962, with_bounds=True)
    normals = b.add(vertex_normals(asset.vertices.astype(np.float32), asset.faces), target=34962)
    attributes = {"POSITION": positions, "NORMAL": normals}
    if asset.uvs is not None:
        attributes["TEXCOORD_0"] = b.add(asset.uvs.astype(np.float32), target=34962)
    attributes["JOINTS_0"] = b.add(asset.skin_joints.astype(np.uint8), target=34962)
    attributes["WEIGHTS_0"] = b.add(asset.skin_weights.astype(np.float32), target=34962)
    targets = [{"POSITION": b.add(d.astype(np.float32), target=34962, with_bounds=True)}
               for d in asset.shape_vertex_dirs]
    joints_rest = asset.joints_rest.astype(np.float32) + np.float32(0.0)  # -0.0 -> 0.0, as a reader's sums give
    inverse_bind = np.tile(np.eye(4, dtype=np.float32), (NUM_JOINTS, 1, 1))
    inverse_bind[:, :3, 3] = -joints_rest  # rest frames are world-aligned: bind = pure translation
    ibm = b.add(inverse_bind, type_="MAT4")

    joint_nodes = []
    exact = joints_rest.astype(np.float64)  # float32 differences are exact in float64, so a reader's
    for j, name in enumerate(SMPL_JOINTS):  # running sum of the translations gives joints_rest back bit for bit
        p = asset.parents[j]
        offset = exact[j] - (exact[p] if p >= 0 else 0.0)
        node = {"name": name, "translation": [float(x) for x in offset]}
        children = [1 + c for c in range(NUM_JOINTS) if asset.parents[c] == j]
        if children:
            node["children"] = children
        joint_nodes.append(node)
    primitive = {"attributes": attributes, "indices": indices, "mode": 4, "material": 0}
    if targets:
        primitive["targets"] = targets
    mesh = {
        "name": "body",
        "primitives": [primitive],
        "extras": {
            "targetNames": list(asset.shape_names),
            "jointOffsets": [[[float(x) for x in row] for row in d.astype(np.float32)]
                             for d in asset.shape_joint_dirs],
            "uniqueVertexCount": int(asset.unique_vertex_count),
        },
    }
    if targets:
        mesh["weights"] = [0.0] * len(targets)
    info = dict(asset.info)
    bin_sha = hashlib.sha256(b.binary()).hexdigest()
    gltf = {
        "asset": {"version": "2.0", "generator": "umcvae.body (numpy glb writer)",
                  "copyright": info.pop("copyright", ""),
                  "extras": dict(info, binSha256=bin_sha)},
        "scene": 0,
        "scenes": [{"nodes": [0, 1]}],
        "nodes": [{"name": "body", "mesh": 0, "skin": 0}] + joint_nodes,
        "meshes": [mesh],
        "skins": [{"name": "smpl24", "joints": list(range(1, NUM_JOINTS + 1)), "skeleton": 1,
                   "inverseBindMatrices": ibm}],
        "materials": [{"name": "skin", "pbrMetallicRoughness": {
            "baseColorFactor": [0.80, 0.62, 0.52, 1.0], "metallicFactor": 0.0, "roughnessFactor": 0.7}}],
    }
    return b.to_bytes(gltf)


def write_body(asset, path):
    """Writes the asset to `path` (atomically: a half-written glb would be read as truncated; a
    failed write leaves no temporary behind)."""
    from umcvae.io_utils import atomic_write_bytes
    data = to_glb_bytes(asset)
    atomic_write_bytes(path, data)
    return data


def parse_body(data):
    """.glb bytes -> BodyAsset; ValueError naming the problem if the file is damaged or inconsistent."""
    gltf, binary = read_glb(data)
    try:
        mesh = gltf["meshes"][0]
        prim = mesh["primitives"][0]
        skin = gltf["skins"][0]
        nodes = gltf["nodes"]
    except (KeyError, IndexError) as e:
        raise ValueError(f"body asset has no skinned mesh ({e!r} missing)") from None
    attrs = prim["attributes"]
    for key in ("POSITION", "JOINTS_0", "WEIGHTS_0"):
        if key not in attrs:
            raise ValueError(f"body asset: mesh has no {key} attribute")
    get = lambda i: read_accessor(gltf, binary, i)  # noqa: E731
    vertices = get(attrs["POSITION"]).astype(np.float32)
    counts = {key: gltf["accessors"][i]["count"] for key, i in attrs.items()}
    for key, n in counts.items():
        if n != len(vertices):
            raise ValueError(f"body asset: {key} has {n} entries, expected {len(vertices)} (one per vertex)")
    faces = get(prim["indices"]).astype(np.int64)
    if faces.size % 3:
        raise ValueError(f"body asset: {faces.size} indices is not a whole number of triangles")
    faces = faces.reshape(-1, 3)
    joint_nodes = skin["joints"]
    names = tuple(nodes[n].get("name", "") for n in joint_nodes)
    if len(joint_nodes) != NUM_JOINTS:
        raise ValueError(f"body asset: skin has {len(joint_nodes)} joints, expected {NUM_JOINTS}")
    parents = joint_parents_from_nodes(nodes, joint_nodes)
    check_parents_tree(parents)
    local = np.array([nodes[n].get("translation", [0.0, 0.0, 0.0]) for n in joint_nodes], dtype=np.float64)
    joints_rest = np.zeros((NUM_JOINTS, 3))
    for j in range(NUM_JOINTS):  # parents precede children in SMPL order; checked below otherwise
        joints_rest[j] = local[j] + (joints_rest[parents[j]] if parents[j] >= 0 else 0.0)
    if any(p >= j for j, p in enumerate(parents)):
        raise ValueError("body asset: joint parents are not in topological order (parent after child)")
    if "inverseBindMatrices" in skin:
        ibm = get(skin["inverseBindMatrices"])
        expect = np.tile(np.eye(4), (NUM_JOINTS, 1, 1))
        expect[:, :3, 3] = -joints_rest
        if ibm.shape != (NUM_JOINTS, 4, 4) or np.abs(ibm - expect).max() > BIND_TOLERANCE_M:
            raise ValueError("body asset: inverse bind matrices are not translations by -joints_rest "
                             "(rest pose must be the world-aligned T-pose)")
    targets = prim.get("targets", [])
    extras = mesh.get("extras", {})
    shape_names = list(extras.get("targetNames", []))
    joint_offsets = extras.get("jointOffsets", [])
    if len(shape_names) != len(targets) or len(joint_offsets) != len(targets):
        raise ValueError(f"body asset: {len(targets)} morph targets but {len(shape_names)} targetNames and "
                         f"{len(joint_offsets)} jointOffsets")
    shape_vertex_dirs = np.stack([get(t["POSITION"]) for t in targets]).astype(np.float32) if targets \
        else np.zeros((0, len(vertices), 3), np.float32)
    for t in targets:
        if gltf["accessors"][t["POSITION"]]["count"] != len(vertices):
            raise ValueError(f"body asset: morph target POSITION has {gltf['accessors'][t['POSITION']]['count']} "
                             f"entries, expected {len(vertices)} (one per vertex)")
    shape_joint_dirs = np.asarray(joint_offsets, dtype=np.float32).reshape(len(targets), -1, 3) if targets \
        else np.zeros((0, NUM_JOINTS, 3), np.float32)
    uvs = get(attrs["TEXCOORD_0"]).astype(np.float32) if "TEXCOORD_0" in attrs else None
    asset = BodyAsset(
        vertices=vertices, faces=faces, uvs=uvs, joints_rest=joints_rest.astype(np.float32),
        parents=tuple(parents), skin_joints=get(attrs["JOINTS_0"]).astype(np.int64),
        skin_weights=get(attrs["WEIGHTS_0"]).astype(np.float32), shape_names=shape_names,
        shape_vertex_dirs=shape_vertex_dirs, shape_joint_dirs=shape_joint_dirs, joint_names=names,
        unique_vertex_count=int(extras.get("uniqueVertexCount", len(vertices))),
        info=dict(gltf.get("asset", {}).get("extras", {}), copyright=gltf.get("asset", {}).get("copyright", "")),
    )
    validate(asset)
    return asset


def joint_parents_from_nodes(nodes, joint_nodes):
    """Parent joint index of every skin joint from the node hierarchy (-1 = not under another joint)."""
    position = {n: j for j, n in enumerate(joint_nodes)}
    parent_node = {}
    for i, node in enumerate(nodes):
        for c in node.get("children", []):
            if c in parent_node:
                raise ValueError(f"body asset: joint parents are not a tree (node {c} has two parents)")
            parent_node[c] = i
    return [position.get(parent_node.get(n, -1), -1) for n in joint_nodes]


def load_body(path):
    """Reads public/models/body.glb (or a converted user SMPL) into a BodyAsset."""
    with open(path, "rb") as f:
        return parse_body(f.read())


def leg_length_m(asset):
    """Rest leg length in metres: hip -> knee -> ankle segment lengths plus the ankle's height
    above the soles (y = 0), averaged over both legs. Measured along the leg (not hip height) so
    it is the same quantity for bodies whose rest legs splay; in the T-pose both agree closely.
    The dataset scales root translation by target / source leg length."""
    j = asset.joints_rest.astype(np.float64)
    idx = {n: i for i, n in enumerate(SMPL_JOINTS)}
    total = 0.0
    for side in ("left", "right"):
        hip, knee, ankle = (j[idx[f"{side}_{n}"]] for n in ("hip", "knee", "ankle"))
        total += np.linalg.norm(knee - hip) + np.linalg.norm(ankle - knee) + (ankle[1] - sole_height_m(asset))
    return float(total / 2)


def sole_height_m(asset):
    """Lowest rest vertex height (0 for the built asset; a user SMPL file may stand elsewhere)."""
    return float(asset.vertices[:, 1].min())


def pelvis_height_m(asset):
    """Rest pelvis height above the soles: the pose's root-translation Y is relative to it."""
    return float(asset.joints_rest[0, 1] - sole_height_m(asset))

/**
 * Parses the body asset (public/models/body.glb, contract in docs/architecture.md "Body asset")
 * into typed arrays, with the same checks and messages as export/umcvae/body/asset.py.
 */
import { NUM_JOINTS, SMPL_JOINTS, SMPL_PARENTS } from './skeleton';

export class BodyAssetError extends Error {
  override readonly name = 'BodyAssetError';
}

export interface BodyAsset {
  readonly vertexCount: number;
  /** vertices [uniqueVertexCount, vertexCount) are UV-seam copies of earlier ones */
  readonly uniqueVertexCount: number;
  /** [V*3] rest (T-pose) positions, metres, Y up, +Z forward, +X the body's left */
  readonly positions: Float32Array;
  readonly normals: Float32Array | null;
  readonly uvs: Float32Array | null;
  /** [F*3] triangle vertex indices */
  readonly indices: Uint16Array | Uint32Array;
  /** [V*4] joint indices and weights (rows sum to 1) */
  readonly skinJoints: Uint8Array | Uint16Array;
  readonly skinWeights: Float32Array;
  /** [24*3] rest joint positions */
  readonly jointsRest: Float64Array;
  readonly parents: readonly number[];
  readonly jointNames: readonly string[];
  readonly shapeNames: readonly string[];
  /** per shape: [V*3] vertex offsets and [24*3] joint offsets, metres per unit of shape */
  readonly shapeVertexDirs: readonly Float32Array[];
  readonly shapeJointDirs: readonly Float64Array[];
  /** the glb's asset.extras (license, credits, source) plus its copyright line */
  readonly info: Readonly<Record<string, unknown>>;
}

const WEIGHT_SUM_TOLERANCE = 1e-3;
const BIND_TOLERANCE_M = 1e-4;
const GLB_MAGIC = 0x46546c67;
const CHUNK_JSON = 0x4e4f534a;
const CHUNK_BIN = 0x004e4942;
const TYPE_SIZES: Record<string, number> = { SCALAR: 1, VEC2: 2, VEC3: 3, VEC4: 4, MAT4: 16 };

type TypedArray = Uint8Array | Uint16Array | Uint32Array | Float32Array;
interface Accessor { bufferView: number; componentType: number; count: number; type: string; byteOffset?: number; normalized?: boolean }
interface BufferView { byteOffset?: number; byteLength: number }
interface GltfNode { name?: string; children?: number[]; translation?: number[] }
interface Gltf {
  asset?: { copyright?: string; extras?: Record<string, unknown> };
  accessors: Accessor[];
  bufferViews: BufferView[];
  nodes: GltfNode[];
  meshes: { primitives: { attributes: Record<string, number>; indices: number; targets?: { POSITION: number }[] }[];
    extras?: { targetNames?: string[]; jointOffsets?: number[][][]; uniqueVertexCount?: number } }[];
  skins: { joints: number[]; inverseBindMatrices?: number }[];
}

function fail(message: string): never {
  throw new BodyAssetError(message);
}

function readContainer(bytes: Uint8Array): { gltf: Gltf; bin: Uint8Array } {
  if (bytes.length < 20) fail(`body asset truncated: ${bytes.length} bytes is shorter than a glb header`);
  const view = new DataView(bytes.buffer, bytes.byteOffset, bytes.byteLength);
  if (view.getUint32(0, true) !== GLB_MAGIC) fail('body asset is not a glb file (bad magic)');
  const version = view.getUint32(4, true);
  if (version !== 2) fail(`body asset has glTF version ${version}, expected 2`);
  const total = view.getUint32(8, true);
  if (total !== bytes.length) fail(`body asset truncated: header says ${total} bytes, file has ${bytes.length}`);
  const jsonLength = view.getUint32(12, true);
  if (view.getUint32(16, true) !== CHUNK_JSON || 20 + jsonLength > bytes.length) {
    fail('body asset truncated: JSON chunk incomplete');
  }
  let gltf: Gltf;
  try {
    gltf = JSON.parse(new TextDecoder().decode(bytes.subarray(20, 20 + jsonLength))) as Gltf;
  } catch {
    fail('body asset: JSON chunk is not valid JSON');
  }
  const offset = 20 + jsonLength;
  let bin: Uint8Array = new Uint8Array(0);
  if (offset + 8 <= bytes.length) {
    const binLength = view.getUint32(offset, true);
    if (view.getUint32(offset + 4, true) !== CHUNK_BIN || offset + 8 + binLength > bytes.length) {
      fail('body asset truncated: BIN chunk incomplete');
    }
    bin = bytes.subarray(offset + 8, offset + 8 + binLength);
  }
  return { gltf, bin };
}

/** Accessor `index` as a fresh typed array (copied: Node's Buffers may sit unaligned in a pool). */
function readAccessor(gltf: Gltf, bin: Uint8Array, index: number): TypedArray {
  const acc = gltf.accessors[index];
  const view = acc ? gltf.bufferViews[acc.bufferView] : undefined;
  if (!acc || !view) fail(`body asset: accessor ${index} missing`);
  const width = TYPE_SIZES[acc.type] ?? fail(`body asset: accessor ${index} has unknown type ${acc.type}`);
  const start = (view.byteOffset ?? 0) + (acc.byteOffset ?? 0);
  const n = acc.count * width;
  const make = (size: number, ctor: (b: ArrayBuffer) => TypedArray): TypedArray => {
    if (start + n * size > bin.length || n * size > view.byteLength) {
      fail(`body asset truncated: accessor ${index} runs past the binary buffer`);
    }
    const copy = bin.slice(start, start + n * size);
    return ctor(copy.buffer);
  };
  let out: TypedArray;
  switch (acc.componentType) {
    case 5121: out = make(1, (b) => new Uint8Array(b)); break;
    case 5123: out = make(2, (b) => new Uint16Array(b)); break;
    case 5125: out = make(4, (b) => new Uint32Array(b)); break;
    case 5126: out = make(4, (b) => new Float32Array(b)); break;
    default: fail(`body asset: accessor ${index} has unsupported componentType ${acc.componentType}`);
  }
  if (acc.normalized && !(out instanceof Float32Array)) {
    const max = out instanceof Uint8Array ? 255 : out instanceof Uint16Array ? 65535 : 4294967295;
    out = Float32Array.from(out, (v) => v / max);
  }
  return out;
}

/** Raises unless `parents` (-1 = root) describes one tree over all joints. */
export function checkParentsTree(parents: readonly number[]): void {
  const n = parents.length;
  const roots = parents.filter((p) => p === -1).length;
  if (roots !== 1) fail(`body asset: joint parents are not a tree (${roots} roots, expected 1)`);
  parents.forEach((p, j) => {
    if (p !== -1 && !(p >= 0 && p < n)) fail(`body asset: joint parents are not a tree (joint ${j} has parent ${p})`);
  });
  for (let j = 0; j < n; j++) {
    let k = j;
    let steps = 0;
    while (parents[k] !== -1) {
      k = parents[k] as number;
      steps += 1;
      if (steps > n) fail(`body asset: joint parents are not a tree (cycle through joint ${j})`);
    }
  }
}

function jointParentsFromNodes(nodes: GltfNode[], jointNodes: number[]): number[] {
  const parentNode = new Map<number, number>();
  nodes.forEach((node, i) => {
    for (const c of node.children ?? []) {
      if (parentNode.has(c)) fail(`body asset: joint parents are not a tree (node ${c} has two parents)`);
      parentNode.set(c, i);
    }
  });
  return jointNodes.map((n) => {
    const p = parentNode.get(n);
    return p === undefined ? -1 : jointNodes.indexOf(p);
  });
}

/** The checks of asset.py's validate(), in the same order, with the same messages. */
export function validateBody(a: BodyAsset): void {
  const v = a.vertexCount;
  if (v === 0 || a.positions.length !== 3 * v) fail(`body asset: vertices have ${a.positions.length} values, expected [V,3]`);
  if (a.skinJoints.length !== 4 * v) fail(`body asset: skin_joints has shape (${a.skinJoints.length / 4}, 4), expected (${v}, 4) (one row per vertex)`);
  if (a.skinWeights.length !== 4 * v) fail(`body asset: skin_weights has shape (${a.skinWeights.length / 4}, 4), expected (${v}, 4) (one row per vertex)`);
  if (a.uvs && a.uvs.length !== 2 * v) fail(`body asset: uvs has shape (${a.uvs.length / 2}, 2), expected (${v}, 2) (one row per vertex)`);
  let maxIndex = 0;
  for (const i of a.indices) maxIndex = Math.max(maxIndex, i);
  if (a.indices.length && maxIndex >= v) fail(`body asset: face index ${maxIndex} out of range for ${v} vertices`);
  SMPL_JOINTS.forEach((name, j) => {
    if (a.jointNames[j] !== name) fail(`body asset: joint names differ from SMPL_JOINTS (joint ${j} is '${a.jointNames[j]}', expected '${name}')`);
  });
  if (a.parents.length !== NUM_JOINTS || a.jointsRest.length !== NUM_JOINTS * 3) {
    fail(`body asset: skin has ${a.parents.length} joints, expected ${NUM_JOINTS}`);
  }
  checkParentsTree(a.parents);
  if (a.parents.some((p, j) => p !== SMPL_PARENTS[j])) fail('body asset: joint parents are a tree but differ from SMPL_PARENTS');
  for (let i = 0; i < a.skinJoints.length; i++) {
    if ((a.skinJoints[i] as number) >= NUM_JOINTS) fail(`body asset: joint index out of range at vertex ${Math.floor(i / 4)}`);
  }
  let off = 0;
  let first = -1;
  let firstSum = 0;
  for (let i = 0; i < v; i++) {
    const s = (a.skinWeights[4 * i] as number) + (a.skinWeights[4 * i + 1] as number)
      + (a.skinWeights[4 * i + 2] as number) + (a.skinWeights[4 * i + 3] as number);
    if (!(Math.abs(s - 1) <= WEIGHT_SUM_TOLERANCE)) {
      if (first < 0) { first = i; firstSum = s; }
      off += 1;
    }
  }
  if (off) fail(`body asset: skin weights of vertex ${first} sum to ${firstSum.toFixed(6)}, expected 1 (${off} vertices off)`);
  const s = a.shapeNames.length;
  if (a.shapeVertexDirs.length !== s || a.shapeVertexDirs.some((d) => d.length !== 3 * v)) {
    fail(`body asset: shape_vertex_dirs has ${a.shapeVertexDirs.length} targets, expected (${s}, ${v}, 3)`);
  }
  if (a.shapeJointDirs.length !== s || a.shapeJointDirs.some((d) => d.length !== 3 * NUM_JOINTS)) {
    fail(`body asset: shape_joint_dirs has ${a.shapeJointDirs.length} targets, expected (${s}, ${NUM_JOINTS}, 3)`);
  }
  if (!(a.uniqueVertexCount > 0 && a.uniqueVertexCount <= v)) {
    fail(`body asset: unique_vertex_count ${a.uniqueVertexCount} not in 1..${v}`);
  }
  const finite = (x: ArrayLike<number>): boolean => { for (let i = 0; i < x.length; i++) if (!Number.isFinite(x[i])) return false; return true; };
  const named: [string, ArrayLike<number>[]][] = [['vertices', [a.positions]], ['joints_rest', [a.jointsRest]],
    ['skin_weights', [a.skinWeights]], ['shape_vertex_dirs', [...a.shapeVertexDirs]], ['shape_joint_dirs', [...a.shapeJointDirs]]];
  for (const [name, arrays] of named) if (!arrays.every(finite)) fail(`body asset: ${name} has non-finite values`);
}

/** body.glb bytes -> BodyAsset; throws BodyAssetError naming the problem. */
export function parseBody(data: ArrayBuffer | Uint8Array): BodyAsset {
  const bytes = data instanceof Uint8Array ? data : new Uint8Array(data);
  const { gltf, bin } = readContainer(bytes);
  const mesh = gltf.meshes?.[0];
  const prim = mesh?.primitives?.[0];
  const skin = gltf.skins?.[0];
  const nodes = gltf.nodes;
  if (!mesh || !prim || !skin || !nodes) fail('body asset has no skinned mesh (meshes, skins or nodes missing)');
  const attrs = prim.attributes;
  for (const key of ['POSITION', 'JOINTS_0', 'WEIGHTS_0']) {
    if (attrs[key] === undefined) fail(`body asset: mesh has no ${key} attribute`);
  }
  const get = (i: number): TypedArray => readAccessor(gltf, bin, i);
  const positions = get(attrs.POSITION as number);
  if (!(positions instanceof Float32Array)) fail('body asset: POSITION must be float32');
  const vertexCount = positions.length / 3;
  for (const [key, i] of Object.entries(attrs)) {
    const n = gltf.accessors[i]?.count ?? 0;
    if (n !== vertexCount) fail(`body asset: ${key} has ${n} entries, expected ${vertexCount} (one per vertex)`);
  }
  const indices = get(prim.indices);
  if (!(indices instanceof Uint16Array || indices instanceof Uint32Array)) fail('body asset: indices must be uint16 or uint32');
  if (indices.length % 3) fail(`body asset: ${indices.length} indices is not a whole number of triangles`);
  const jointNodes = skin.joints;
  if (jointNodes.length !== NUM_JOINTS) fail(`body asset: skin has ${jointNodes.length} joints, expected ${NUM_JOINTS}`);
  const parents = jointParentsFromNodes(nodes, jointNodes);
  checkParentsTree(parents);
  if (parents.some((p, j) => p >= j)) fail('body asset: joint parents are not in topological order (parent after child)');
  const jointsRest = new Float64Array(NUM_JOINTS * 3);
  jointNodes.forEach((n, j) => {
    const t = nodes[n]?.translation ?? [0, 0, 0];
    const p = parents[j] as number;
    for (let k = 0; k < 3; k++) jointsRest[3 * j + k] = (t[k] ?? 0) + (p >= 0 ? (jointsRest[3 * p + k] as number) : 0);
  });
  if (skin.inverseBindMatrices !== undefined) {
    const ibm = get(skin.inverseBindMatrices); // column-major 4x4 each
    let ok = ibm.length === NUM_JOINTS * 16;
    for (let j = 0; ok && j < NUM_JOINTS; j++) {
      for (let c = 0; c < 4; c++) {
        for (let r = 0; r < 4; r++) {
          const expect = c === 3 && r < 3 ? -(jointsRest[3 * j + r] as number) : r === c ? 1 : 0;
          if (Math.abs((ibm[16 * j + 4 * c + r] as number) - expect) > BIND_TOLERANCE_M) ok = false;
        }
      }
    }
    if (!ok) fail('body asset: inverse bind matrices are not translations by -joints_rest (rest pose must be the world-aligned T-pose)');
  }
  const targets = prim.targets ?? [];
  const extras = mesh.extras ?? {};
  const shapeNames = extras.targetNames ?? [];
  const jointOffsets = extras.jointOffsets ?? [];
  if (shapeNames.length !== targets.length || jointOffsets.length !== targets.length) {
    fail(`body asset: ${targets.length} morph targets but ${shapeNames.length} targetNames and ${jointOffsets.length} jointOffsets`);
  }
  const shapeVertexDirs = targets.map((t) => {
    const n = gltf.accessors[t.POSITION]?.count ?? 0;
    if (n !== vertexCount) fail(`body asset: morph target POSITION has ${n} entries, expected ${vertexCount} (one per vertex)`);
    return get(t.POSITION) as Float32Array;
  });
  const shapeJointDirs = jointOffsets.map((rows) => Float64Array.from(rows.flat()));
  const weights = get(attrs.WEIGHTS_0 as number);
  const skinJoints = get(attrs.JOINTS_0 as number);
  if (!(skinJoints instanceof Uint8Array || skinJoints instanceof Uint16Array)) fail('body asset: JOINTS_0 must be uint8 or uint16');
  const asset: BodyAsset = {
    vertexCount,
    uniqueVertexCount: extras.uniqueVertexCount ?? vertexCount,
    positions,
    normals: attrs.NORMAL !== undefined ? (get(attrs.NORMAL) as Float32Array) : null,
    uvs: attrs.TEXCOORD_0 !== undefined ? (get(attrs.TEXCOORD_0) as Float32Array) : null,
    indices,
    skinJoints,
    skinWeights: weights instanceof Float32Array ? weights : Float32Array.from(weights),
    jointsRest,
    parents,
    jointNames: jointNodes.map((n) => nodes[n]?.name ?? ''),
    shapeNames,
    shapeVertexDirs,
    shapeJointDirs,
    info: { ...(gltf.asset?.extras ?? {}), copyright: gltf.asset?.copyright ?? '' },
  };
  validateBody(asset);
  return asset;
}

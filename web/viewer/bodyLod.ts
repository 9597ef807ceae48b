/**
 * A low-detail body for slow renderers: the same vertex buffers (skin, shape morphs, normals)
 * with a simplified triangle list, from meshoptimizer's simplifier as three.js ships it
 * (three/examples/jsm/libs, WebAssembly; loaded only when a page first needs it). A software
 * renderer (SwiftShader, llvmpipe) pays per triangle, not per pixel or per shader instruction:
 * the full body's 27k triangles, drawn twice (shadow map, then the view), are most of its frame
 * (docs/page-bench.md). Only the index changes, so skinning and shapes work unchanged.
 */
import { BufferAttribute, BufferGeometry } from 'three';

/** triangles kept of the full mesh */
export const LOD_RATIO = 0.12;
/** simplification error bound, relative to the mesh extent (meshoptimizer's target_error) */
const LOD_ERROR = 0.02;

export interface Simplifier {
  readonly ready: Promise<void>;
  simplify(indices: Uint32Array, positions: Float32Array, stride: number, targetIndexCount: number, targetError: number, flags?: string[]): [Uint32Array, number];
}

/** A simplified index of `geometry` (about `ratio` of its triangles); attributes are shared. */
export function simplifiedGeometry(geometry: BufferGeometry, simplifier: Simplifier, ratio = LOD_RATIO): BufferGeometry {
  const index = geometry.getIndex();
  const position = geometry.getAttribute('position');
  if (!index || !(position.array instanceof Float32Array) || position.itemSize !== 3) throw new Error('simplifiedGeometry needs indexed Float32 positions');
  const indices = Uint32Array.from(index.array as ArrayLike<number>);
  const target = Math.max(3, Math.floor((indices.length * ratio) / 3) * 3);
  const [simplified] = simplifier.simplify(indices, position.array, 3, target, LOD_ERROR);
  const lod = new BufferGeometry();
  for (const [name, attr] of Object.entries(geometry.attributes)) lod.setAttribute(name, attr);
  lod.morphAttributes = geometry.morphAttributes;
  lod.morphTargetsRelative = geometry.morphTargetsRelative;
  lod.setIndex(new BufferAttribute(position.count < 65536 ? Uint16Array.from(simplified) : simplified, 1));
  lod.boundingSphere = geometry.boundingSphere;
  lod.boundingBox = geometry.boundingBox;
  lod.name = `${geometry.name || 'body'}-lod`;
  lod.userData.fullDetail = geometry;
  return lod;
}

/** The full mesh a simplified geometry was made from (itself for any other geometry): what every
 * download carries, whatever the page happens to draw. */
export function fullDetail(geometry: BufferGeometry): BufferGeometry {
  return (geometry.userData.fullDetail as BufferGeometry | undefined) ?? geometry;
}

let loading: Promise<Simplifier> | null = null;
/** three.js's copy of the meshoptimizer simplifier, loaded once. */
export function loadSimplifier(): Promise<Simplifier> {
  loading ??= import('three/examples/jsm/libs/meshopt_simplifier.module.js').then(async ({ MeshoptSimplifier }) => {
    await MeshoptSimplifier.ready;
    return MeshoptSimplifier;
  });
  return loading;
}

import { describe, expect, it } from 'vitest';
import { BodyAssetError, checkParentsTree, parseBody } from '../../../web/body/asset';
import { SMPL_JOINTS, SMPL_PARENTS } from '../../../web/body/skeleton';
import { bodyBytes, patchGlb } from './helpers';

const J = (name: string): number => SMPL_JOINTS.indexOf(name as (typeof SMPL_JOINTS)[number]);

describe('parseBody', () => {
  it('reads the committed body.glb per docs/architecture.md', () => {
    const a = parseBody(bodyBytes());
    expect(a.jointNames).toEqual([...SMPL_JOINTS]);
    expect(a.parents).toEqual(SMPL_PARENTS);
    expect(a.vertexCount).toBeGreaterThan(10000);
    expect(a.indices.length % 3).toBe(0);
    expect(a.uvs?.length).toBe(2 * a.vertexCount);
    expect(a.shapeNames).toEqual(['height', 'weight']);
    expect(a.shapeJointDirs[0]!.length).toBe(72);
    let minY = Infinity;
    for (let i = 1; i < a.positions.length; i += 3) minY = Math.min(minY, a.positions[i]!);
    expect(Math.abs(minY)).toBeLessThan(1e-6); // soles at y = 0
    expect(a.jointsRest[3 * J('left_shoulder')]).toBeGreaterThan(0.1); // +X is the body's left
    expect(String(a.info.copyright)).toMatch(/CC0/);
  });

  it('refuses a truncated file', () => {
    const bytes = bodyBytes();
    expect(() => parseBody(bytes.subarray(0, bytes.length >> 1))).toThrow(/truncated: header says/);
    expect(() => parseBody(bytes.subarray(0, 10))).toThrow(/truncated: 10 bytes/);
    expect(() => parseBody(new Uint8Array(64).fill(120))).toThrow(/not a glb file/);
    expect(() => parseBody(bytes.subarray(0, 10))).toThrow(BodyAssetError);
  });

  it('refuses arrays of the wrong length, naming the attribute', () => {
    const bad = patchGlb(bodyBytes(), (g) => { g.accessors[g.meshes[0].primitives[0].attributes.TEXCOORD_0].count -= 1; });
    expect(() => parseBody(bad)).toThrow(/TEXCOORD_0 has 14897 entries, expected 14898 \(one per vertex\)/);
  });

  it('refuses weights that do not sum to one, naming the vertex', () => {
    const bad = patchGlb(bodyBytes(), (g, bin) => {
      const acc = g.accessors[g.meshes[0].primitives[0].attributes.WEIGHTS_0];
      const at = (g.bufferViews[acc.bufferView].byteOffset ?? 0) + 7 * 16; // vertex 7, 4 float32 each
      new DataView(bin.buffer, bin.byteOffset).setFloat32(at, 0, true);
      new DataView(bin.buffer, bin.byteOffset).setFloat32(at + 4, 0, true);
      new DataView(bin.buffer, bin.byteOffset).setFloat32(at + 8, 0, true);
      new DataView(bin.buffer, bin.byteOffset).setFloat32(at + 12, 0.5, true);
    });
    expect(() => parseBody(bad)).toThrow(/skin weights of vertex 7 sum to 0\.500000, expected 1 \(1 vertices off\)/);
  });

  it('refuses parents that are not a tree', () => {
    const twoParents = patchGlb(bodyBytes(), (g) => { g.nodes[1 + J('spine1')].children.push(1 + J('left_knee')); });
    expect(() => parseBody(twoParents)).toThrow(/not a tree \(node \d+ has two parents\)/);
    const cycle = patchGlb(bodyBytes(), (g) => { g.nodes[1 + J('head')].children = [1]; g.scenes[0].nodes = [0]; });
    expect(() => parseBody(cycle)).toThrow(/not a tree/);
    expect(() => checkParentsTree([-1, 0, 3, 2])).toThrow(/cycle through joint 2/);
    expect(() => checkParentsTree([-1, 0, -1])).toThrow(/2 roots, expected 1/);
  });

  it('refuses a bind pose that is not the rest pose', () => {
    const bad = patchGlb(bodyBytes(), (g) => { g.nodes[1 + J('left_elbow')].translation[0] += 0.01; });
    expect(() => parseBody(bad)).toThrow(/inverse bind matrices are not translations/);
  });

  it('refuses morph targets without names or joint offsets', () => {
    const bad = patchGlb(bodyBytes(), (g) => { g.meshes[0].extras.jointOffsets.pop(); });
    expect(() => parseBody(bad)).toThrow(/2 morph targets but 2 targetNames and 1 jointOffsets/);
  });
});

import { describe, expect, it } from 'vitest';
import { isPlainFileName, modelFileUrl } from '../../../web/generator/modelUrl';

const BASE = 'https://studio.example/app/models/';

describe('modelFileUrl', () => {
  it('resolves plain names inside the models folder', () => {
    expect(modelFileUrl('decoder.onnx', BASE)).toBe('https://studio.example/app/models/decoder.onnx');
    expect(modelFileUrl('user/body.glb', BASE)).toBe('https://studio.example/app/models/user/body.glb');
    expect(modelFileUrl('film_bank.bin', 'https://studio.example/app/models/manifest.json')).toBe('https://studio.example/app/models/film_bank.bin');
  });

  // names a hostile manifest gave: each would have made the worker download from elsewhere
  for (const name of ['\\\\evil.example:8080\\models\\decoder.onnx', '..\\models\\decoder.onnx', '..%2fsecret.onnx', '../decoder.onnx',
    '//evil.example/decoder.onnx', 'https://evil.example/d.onnx', 'decoder.onnx?x=1', 'decoder.onnx#x', '.hidden', '', 'a//b', 'data:,x']) {
    it(`refuses ${JSON.stringify(name)}`, () => {
      expect(isPlainFileName(name)).toBe(false);
      expect(() => modelFileUrl(name, BASE)).toThrowError(/a model file must be a plain file name in the models folder https:\/\/studio\.example\/app\/models\//);
    });
  }
});

import { afterEach, describe, expect, it, vi } from 'vitest';
import { MIME, downloadBlob, motionFilename } from '../../../web/io/download';

describe('download', () => {
  it('names files after action, style, seed, length and sample', () => {
    expect(motionFilename({ action: 'walk', seed: 42, ext: 'bvh' })).toBe('umcvae_walk_seed42.bvh');
    expect(motionFilename({ action: 'walk', style: 'elderly', seed: 7, ext: 'glb', sample: 2 })).toBe('umcvae_walk_elderly_seed7_s2.glb');
    expect(motionFilename({ action: 'run', style: 'any', seed: 0, ext: 'npy', lengthFrames: 60 })).toBe('umcvae_run_seed0_60f.npy');
  });

  it('keeps names safe whatever the labels contain', () => {
    expect(motionFilename({ action: '../../etc/passwd', seed: 1, ext: 'json' })).toBe('umcvae_etc-passwd_seed1.json');
    expect(motionFilename({ action: 'Wave Both Hands!', seed: 1, ext: 'bvh' })).toBe('umcvae_wave-both-hands_seed1.bvh');
    expect(motionFilename({ action: 'Café 🏃', seed: -5, ext: '.b v/h' })).toBe('umcvae_cafe_seed0.bvh');
    expect(motionFilename({ action: '', seed: 3, ext: '' })).toBe('umcvae_motion_seed3.bin');
    expect(motionFilename({ action: 'x'.repeat(500), seed: 3, ext: 'bvh' }).length).toBeLessThan(70);
  });

  describe('downloadBlob (with a stand-in document)', () => {
    afterEach(() => vi.unstubAllGlobals());
    it('clicks a hidden <a download> holding an object URL and revokes it later', () => {
      vi.useFakeTimers();
      const clicks: { href: string; download: string }[] = [];
      const a = { href: '', download: '', rel: '', style: { display: '' }, click: () => clicks.push({ href: a.href, download: a.download }), remove: vi.fn() };
      const append = vi.fn();
      vi.stubGlobal('document', { createElement: () => a, body: { append } });
      const create = vi.spyOn(URL, 'createObjectURL').mockReturnValue('blob:fake/1');
      const revoke = vi.spyOn(URL, 'revokeObjectURL').mockImplementation(() => undefined);
      downloadBlob('HIERARCHY', 'umcvae_walk_seed42.bvh', MIME.bvh);
      expect(clicks).toEqual([{ href: 'blob:fake/1', download: 'umcvae_walk_seed42.bvh' }]);
      expect((create.mock.calls[0]![0] as Blob).type).toBe('application/octet-stream');
      expect(append).toHaveBeenCalledWith(a);
      expect(a.remove).toHaveBeenCalled();
      expect(revoke).not.toHaveBeenCalled();
      vi.advanceTimersByTime(60_000);
      expect(revoke).toHaveBeenCalledWith('blob:fake/1');
      vi.useRealTimers();
      create.mockRestore();
      revoke.mockRestore();
    });
  });
});

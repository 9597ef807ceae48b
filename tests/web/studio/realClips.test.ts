import { afterEach, describe, expect, it, vi } from 'vitest';
import { readFileSync } from 'node:fs';
import { GenerationError } from '../../../web/generator/errors';
import { decodeFloat16 } from '../../../web/generator/float16';
import type { Manifest } from '../../../web/generator/manifest';
import { motionDocument } from '../../../web/io/rawExport';
import { sampleLabels } from '../../../web/studio/motions';
import { chooseRealClips, loadRealClips, realMotions, validateRealClips, type RealClipSet } from '../../../web/studio/realClips';
import { defaultState, parseState, serializeState } from '../../../web/ui/urlState';

// the committed set and the shipped model it is shown beside
const metaText = readFileSync('public/models/real_clips/clips.json', 'utf8');
const bin = new Uint8Array(readFileSync('public/models/real_clips/clips.bin'));
const manifest = JSON.parse(readFileSync('public/models/manifest.json', 'utf8')) as Manifest;
const ctx = { actions: manifest.actions.map((a) => a.name), styles: manifest.styles.map((s) => s.name), bankCount: manifest.film_bank.count };
const base = defaultState(ctx);
const meta = validateRealClips(JSON.parse(metaText), manifest);
const set: RealClipSet = { ...meta, poses: decodeFloat16(bin, bin.byteLength / 2) };

function invalid(patch: Record<string, unknown>): string {
  try {
    validateRealClips({ ...JSON.parse(metaText), ...patch }, manifest);
  } catch (e) {
    expect(e).toBeInstanceOf(GenerationError);
    return `${(e as GenerationError).code}: ${(e as GenerationError).message}`;
  }
  return 'no error';
}

afterEach(() => vi.unstubAllGlobals());

describe('the real clips set', () => {
  it('fits the shipped model: its layout, its frame rate, a clip of every action, credited', () => {
    expect(meta.channels).toBe(manifest.pose.channels);
    expect(meta.license).toBe('CC BY-NC 4.0');
    expect(meta.credit).toMatch(/Bandai Namco Research/);
    for (const a of manifest.actions) expect(meta.clips.some((c) => c.action === a.name)).toBe(true);
    expect(bin.byteLength).toBe(meta.bin.bytes);
    expect(set.poses.every(Number.isFinite)).toBe(true);
  });

  it('refuses a set that does not fit, naming the field', () => {
    expect(invalid({ channels: 21 })).toMatch(/real-clips-invalid: real_clips\/clips\.json: channels is 21, the model's pose has 147/);
    expect(invalid({ fps: 30 })).toMatch(/fps is 30, the model runs at 20/);
    expect(invalid({ credit: '' })).toMatch(/license and credit must be given/);
    expect(invalid({ schema: 'other/1' })).toMatch(/schema must be "umcvae-real-clips\/1"/);
    const clips = JSON.parse(metaText).clips;
    expect(invalid({ clips: [{ ...clips[0], offset: 1e6 }] })).toMatch(/clips\[0\] ends at frame 1000060, clips\.bin holds \d+/);
  });

  it('downloads clips.bin with its size and sha256 checked', async () => {
    let damaged = false;
    vi.stubGlobal('fetch', async (url: string) => {
      const path = new URL(url).pathname;
      if (path === '/models/real_clips/clips.json') return new Response(metaText, { status: 200 });
      if (path === '/models/real_clips/clips.bin') {
        const b = bin.slice();
        if (damaged) b[100] = (b[100] as number) ^ 0xff;
        return new Response(b, { status: 200, headers: { 'content-type': 'application/octet-stream' } });
      }
      return new Response('not found', { status: 404 });
    });
    const got = await loadRealClips('http://127.0.0.1:9/models/', manifest);
    expect(got.poses).toEqual(set.poses);
    damaged = true;
    await expect(loadRealClips('http://127.0.0.1:9/models/', manifest)).rejects.toMatchObject({ code: 'file-corrupt' });
  });
});

describe('real clips as the view\u2019s source', () => {
  it('is a setting of the link (src=real), off by default', () => {
    expect(base.source).toBe('generated');
    expect(serializeState(base, ctx)).not.toMatch(/src=/);
    const real = { ...base, source: 'real' as const };
    expect(parseState(serializeState(real, ctx), ctx).state.source).toBe('real');
    expect(parseState('src=fake', ctx).notices[0]?.reason).toMatch(/not a source/);
  });

  it('shows clips of the action and style, rotated by the seed, cut to the shortest', () => {
    const s = { ...base, source: 'real' as const, action: 'walk', samples: 3 };
    const clips = chooseRealClips(set, s, manifest);
    expect(clips.map((c) => c.action)).toEqual(['walk', 'walk', 'walk']);
    expect(chooseRealClips(set, { ...s, seed: s.seed + 1 }, manifest)[0]).toEqual(clips[1]);
    const styled = chooseRealClips(set, { ...s, style: 'elderly' }, manifest);
    expect(styled.length).toBeGreaterThan(0);
    expect(styled.every((c) => c.style === 'elderly')).toBe(true);
    const m = realMotions(set, s, manifest);
    const T = Math.min(...clips.map((c) => c.frames));
    expect(m.dims).toEqual([3, T, 147]);
    const c1 = clips[1]!;
    expect(Array.from(m.data.subarray(T * 147, T * 147 + 147))).toEqual(Array.from(set.poses.subarray(c1.offset * 147, c1.offset * 147 + 147)));
    const every = realMotions(set, { ...s, view: 'review_actions' }, manifest);
    expect(every.samples.map((x) => manifest.actions[x.action]?.name)).toEqual(manifest.actions.map((a) => a.name));
  });

  it('says which action has no real clip', () => {
    const other = { ...manifest, actions: [...manifest.actions, { id: 10, name: 'bow' }] } as Manifest;
    expect(() => realMotions(set, { ...base, action: 'bow' }, other)).toThrow(/no real clip of "bow" in real_clips/);
  });

  it('is labelled and exported as the dataset\u2019s, with its name and window', () => {
    const m = realMotions(set, { ...base, source: 'real', action: 'run', samples: 1 }, manifest);
    const [label] = sampleLabels(manifest, m);
    const clip = chooseRealClips(set, { ...base, action: 'run' }, manifest)[0]!;
    expect(label).toMatchObject({ title: 'Real: Run', detail: `${clip.name} · CC BY-NC 4.0` });
    const doc = motionDocument(m, manifest) as { license: string; samples: { real_clip: unknown; film: unknown[] }[] };
    expect(doc.license).toMatch(/^Real clips of the Bandai Namco Research Motion Dataset \(CC BY-NC 4\.0\)/);
    expect(doc.samples[0]?.real_clip).toEqual({ name: clip.name, source_start: clip.source_start, frames: clip.frames, split: 'test' });
    expect(doc.samples[0]?.film).toEqual([]);
  });
});

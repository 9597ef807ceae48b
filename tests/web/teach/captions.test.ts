import { describe, expect, it } from 'vitest';
import { existsSync, readFileSync } from 'node:fs';
import { validateManifest } from '../../../web/generator/manifest';
import { captions, entryName, listWords, teachFacts } from '../../../web/teach/captions';
import { makeManifest, mutable } from '../generator/helpers';

describe('the teaching captions', () => {
  it('take every fact from the manifest', () => {
    const f = teachFacts(makeManifest());
    expect(f).toMatchObject({ actions: ['Walk', 'Run', 'Wave left hand'], latent: 4, gruLayers: 2, gruHidden: 4, bankCount: 5, joints: 3, channels: 21, fps: 20, mapVariance: null });
    const c = captions(f);
    expect(c.intro).toContain('makes 3 actions (walk, run and wave left hand) in 2 styles');
    expect(c.latent).toContain('a list of 4 numbers');
    expect(c.decoder).toContain('2 GRU layers of 4 units');
    expect(c.decoder).toContain('Each frame is 21 numbers: 3 joint rotations');
    expect(c.bank).toContain('the 5 pairs it recorded');
    expect(c.bank).not.toContain('principal components');
  });

  it('change with another model', () => {
    const m = mutable(makeManifest());
    m.actions = m.actions.slice(0, 1);
    m.decoder.latent_dim = 8;
    m.model = { config: { decoder_gru_layers: 3, decoder_hidden: 16 } };
    m.bank_map = { variance: [0.3, 0.12] };
    const c = captions(teachFacts(m as never));
    expect(c.intro).toContain('1 action (walk)');
    expect(c.latent).toContain('a list of 8 numbers');
    expect(c.decoder).toContain('3 GRU layers of 16 units');
    expect(c.bank).toContain('keep 42% of its spread');
  });

  it('name a bank entry by action, style and clip', () => {
    const m = makeManifest();
    expect(entryName(m, 1)).toBe('#1 Walk \u00b7 Elderly \u00b7 walk_b');
    expect(entryName(m, 99)).toBe('#99');
    expect(listWords(['a'])).toBe('a');
    expect(listWords(['a', 'b', 'c'])).toBe('a, b and c');
  });

  it('read the committed model', () => {
    if (!existsSync('public/models/manifest.json')) return;
    const m = validateManifest(JSON.parse(readFileSync('public/models/manifest.json', 'utf8')));
    const f = teachFacts(m);
    expect(f.actions).toHaveLength(m.actions.length);
    expect(f.gruLayers).toBe(m.model?.config && (m.model.config as Record<string, number>).decoder_gru_layers);
    expect(captions(f).bank).toContain(`${m.film_bank.count.toLocaleString('en-US')} pairs`);
  });
});

import { describe, expect, it } from 'vitest';
import { readFileSync } from 'node:fs';
import { displayName, validateManifest } from '../../../web/generator/manifest';
import { explanation, reinforcedLayers } from '../../../web/ui/aboutText';

const manifest = validateManifest(JSON.parse(readFileSync('public/models/manifest.json', 'utf8')));

describe('aboutText', () => {
  it('takes the actions, sizes, layers and bank from the manifest', () => {
    const text = explanation(manifest).join('\n');
    const first = displayName(manifest.actions[0]!).toLowerCase();
    expect(text).toContain(`"${first}"`);
    expect(text).not.toContain('dance');
    expect(text).toContain(`a latent code z of ${manifest.decoder.latent_dim} numbers`);
    const layers = (manifest.model?.config as { decoder_gru_layers: number }).decoder_gru_layers;
    expect(text).toContain(`decoder of ${layers} GRU layers`);
    expect(text).toContain(`to the input of ${reinforcedLayers(layers)}`);
    expect(text).toContain(`a FiLM bank of ${manifest.film_bank.count.toLocaleString('en-US')} entries`);
    const trained = manifest.decoder.train_lengths?.[1] ?? manifest.decoder.train_length;
    expect(text).toContain(`trained on windows of up to ${trained} frames`);
    expect(text).not.toContain('any length');
  });

  it('says how long the clips were measured to hold where that is longer than the windows', () => {
    const trained = manifest.decoder.train_lengths?.[1] ?? manifest.decoder.train_length ?? 64;
    const held = { ...manifest, decoder: { ...manifest.decoder, held_frames: trained * 2 } };
    const text = explanation(held).join(' ');
    expect(text).toContain(`keep their action up to ${trained * 2} frames`);
    expect(text).toContain(`the page offers clips up to ${Math.min(trained * 2, 120)} frames`);
    const short = { ...manifest, decoder: { ...manifest.decoder, held_frames: trained } };
    expect(explanation(short).join(' ')).toContain('the page offers clips up to that length');
  });

  it('names the layers latent reinforcement feeds, and leaves it out where the model has none', () => {
    expect(reinforcedLayers(2)).toBe('GRU layer 2');
    expect(reinforcedLayers(4)).toBe('GRU layers 2-4');
    const off = { ...manifest, model: { ...manifest.model, config: { ...(manifest.model?.config as object), latent_reinforcement: false } } };
    expect(explanation(off).join(' ')).not.toContain('Latent reinforcement');
  });

  it('stays general without a manifest', () => {
    const text = explanation(null).join(' ');
    expect(text).toContain('a latent code z:');
    expect(text).toContain('GRU decoder');
  });
});

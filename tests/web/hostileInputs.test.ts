/**
 * Hostile inputs to the page, as a broken deploy or an edited link produces them: one row per
 * case, with the error code and the message the visitor reads, or the notice the link gives.
 * A new case is one row. (The browser's side of the same cases: tests/e2e/studio.e2e.mjs, "error
 * card" rows, and tests/e2e/share.e2e.mjs, the hostile and edited links.) A decoder graph from another
 * export is one row of GRAPHS.
 */
import { afterEach, describe, expect, it, vi } from 'vitest';
import { createHash } from 'node:crypto';
import { downloadFile, type Expected } from '../../web/generator/download';
import { GenerationError } from '../../web/generator/errors';
import { checkGraph, type GraphInfo } from '../../web/generator/graphCheck';
import { fetchManifest, parseManifestText } from '../../web/generator/manifest';
import { parseLocation, parseState, type UrlStateContext } from '../../web/ui/urlState';
import { formatNotice } from '../../web/ui/urlNotice';
import { makeManifest, mutable } from './generator/helpers';

/** A well-formed manifest's text with one edit. */
const edited = (edit: (m: Record<string, any>) => void): string => {
  const m = mutable(makeManifest());
  edit(m);
  return JSON.stringify(m);
};

const filled = (head: number[], n: number) => Uint8Array.from({ length: n }, (_, i) => (i < head.length ? head[i]! : (i * 31) % 251));
const FILES: Record<string, Uint8Array> = {
  'decoder.onnx': filled([0x08, 0x08, 0x12], 3000),
  'film_bank.bin': filled([], 2048),
  'body.glb': filled([0x67, 0x6c, 0x54, 0x46, 2, 0, 0, 0], 4000),
  'ort-wasm-simd-threaded.wasm': filled([0x00, 0x61, 0x73, 0x6d, 1, 0, 0, 0], 5000),
};
const info = (file: string, source?: string): Expected => ({
  bytes: FILES[file]!.byteLength,
  sha256: createHash('sha256').update(FILES[file]!).digest('hex'),
  ...(source ? { source } : {}),
});
const INDEX_HTML = '<!doctype html>\n<html lang="en"><head><title>UM-CVAE Motion Studio</title></head><body></body></html>\n';
const damaged = (file: string) => FILES[file]!.map((b, i) => (i > 16 && i % 97 === 0 ? b ^ 0x5a : b));

interface Served {
  readonly body: Uint8Array | string;
  readonly status?: number;
  readonly type?: string;
}

// [case, file, what the server sends, expected code, expected message]
const DOWNLOADS: [string, string, Served, string, RegExp][] = [
  ['index.html served for a missing decoder.onnx', 'decoder.onnx', { body: INDEX_HTML, type: 'text/html; charset=utf-8' }, 'file-missing',
    /^decoder\.onnx is missing on the server: it answered with a web page \(text\/html, 102 bytes\) instead of the file/],
  ['index.html with a binary content type', 'film_bank.bin', { body: INDEX_HTML, type: 'application/octet-stream' }, 'file-missing',
    /^film_bank\.bin is missing on the server: it answered with a web page/],
  ['damaged onnxruntime wasm', 'ort-wasm-simd-threaded.wasm', { body: damaged('ort-wasm-simd-threaded.wasm') }, 'file-corrupt',
    /^ort-wasm-simd-threaded\.wasm is corrupt: its sha256 [0-9a-f]{12}\.\.\. differs from this build's [0-9a-f]{12}\.\.\.$/],
  ['wasm that is no wasm', 'ort-wasm-simd-threaded.wasm', { body: 'garbage' }, 'file-corrupt',
    /^ort-wasm-simd-threaded\.wasm is corrupt or not a WebAssembly module: it starts with bytes 67 61 72 62, expected 00 61 73 6d$/],
  ['a glb that is no glb', 'body.glb', { body: new Uint8Array(4000) }, 'file-corrupt', /^body\.glb is corrupt or not a binary glTF file: it starts with bytes 00 00 00 00/],
  ['empty decoder.onnx', 'decoder.onnx', { body: new Uint8Array(0) }, 'file-corrupt', /^decoder\.onnx is corrupt or not an ONNX model: it starts with nothing \(the file is empty\)/],
  ['truncated body.glb', 'body.glb', { body: FILES['body.glb']!.slice(0, 1000) }, 'file-truncated', /^body\.glb is shorter than the manifest's size \(1000 of 4000 bytes\)$/],
  ['damaged decoder.onnx', 'decoder.onnx', { body: damaged('decoder.onnx') }, 'file-corrupt', /^decoder\.onnx is corrupt: its sha256 .* differs from the manifest's/],
  ['404', 'film_bank.bin', { body: 'not found', status: 404 }, 'file-missing', /^could not download film_bank\.bin: the server answered 404/],
];

// [case, manifest.json's text, expected code, expected message]
const MANIFESTS: [string, string, string, RegExp][] = [
  ['not JSON (the parser says where)', '{"schema": "umcvae-manifest/1",\n "fps": 20,,}', 'manifest-invalid', /^manifest\.json is not valid JSON: .*(position 43|line 2 column 12)/],
  ['index.html in its place', INDEX_HTML, 'manifest-missing', /^manifest\.json is missing on the server: it answered with a web page/],
  ['JSON of another shape', '[1, 2]', 'manifest-invalid', /^manifest\.json: \(root\) must be an object$/],
  ['a decoder on another host, by backslashes', edited((m) => (m.decoder.file = '\\\\evil.example:8080\\models\\decoder.onnx')), 'manifest-invalid',
    /^manifest\.json: decoder\.file must be a plain file name in the models folder/],
  ['a bank outside the models folder, by backslashes', edited((m) => (m.film_bank.file = '..\\models\\film_bank.bin')), 'manifest-invalid',
    /^manifest\.json: film_bank\.file must be a plain file name in the models folder/],
  ['a foot lock smoothed over a billion frames', edited((m) => (m.motion_steps = [{ name: 'foot_lock', joints: ['left_hip'], height_m: 0.05, max_speed_ms: null, smooth_frames: 1_000_000_001 }])),
    'manifest-invalid', /^manifest\.json: motion_steps\[0\]\.smooth_frames must be a whole number from 1 to 61, got 1000000001$/],
  ['seams smoothed over 1e300 frames', edited((m) => (m.motion_steps = [{ name: 'seam_smoothing', sigma: 2, half: 1e300 }])), 'manifest-invalid',
    /^manifest\.json: motion_steps\[0\]\.half must be a whole number from 1 to 60, got 1e\+300$/],
  ['a length range the page does not offer', edited((m) => (m.decoder.length_range = [300, 400])), 'manifest-invalid',
    /^manifest\.json: decoder\.length_range \[300, 400\] must overlap the clip lengths the page offers, 40 to 120 frames$/],
  ['an older export: the clock restarts', edited((m) => (m.clock = { restart_every: 48, crossfade: 8, cyclic_actions: ['walk'] })), 'manifest-invalid',
    /^manifest\.json: clock \(the clock restarts\) comes from a model exported by an older version, whose decoder this page no longer runs: re-export it with `python -m umcvae\.export`$/],
  ['an older export: a clock input', edited((m) => (m.decoder.inputs.clock = { dtype: 'float32', shape: ['T', 3] })), 'manifest-invalid',
    /^manifest\.json: decoder\.inputs\.clock \(a decoder input besides z, gamma and beta\) comes from a model exported by an older version/],
];

const graph = (inputs: string[], outputs = ['motion']): GraphInfo => ({ inputNames: inputs, outputNames: outputs });
// [case, the decoder graph's names, expected message] (the manifest: z, gamma, beta -> motion)
const GRAPHS: [string, GraphInfo, RegExp][] = [
  ['a decoder that still takes a clock', graph(['z', 'gamma', 'beta', 'clock']),
    /^decoder\.onnx does not fit manifest\.json: its inputs \[z, gamma, beta, clock\] \(clock besides z, gamma, beta\) comes from a model exported by an older version, whose decoder this page no longer runs: re-export it with `python -m umcvae\.export`$/],
  ['a decoder with the GRU state inputs and output', graph(['z', 'gamma', 'beta', 'clock', 'state', 'state_z', 'pull'], ['motion', 'state_out']),
    /^decoder\.onnx does not fit manifest\.json: its inputs \[.*\] \(clock, state, state_z, pull besides z, gamma, beta\) comes from a model exported by an older version/],
  ['a decoder with a second output', graph(['z', 'gamma', 'beta'], ['motion', 'state_out']),
    /^decoder\.onnx does not fit manifest\.json: it has the outputs \[motion, state_out\], the manifest's \[motion\] only$/],
  ['a decoder with other inputs', graph(['z', 'film']),
    /^decoder\.onnx does not fit manifest\.json: its inputs are \[z, film\], the manifest's \[z, gamma, beta\] \(missing gamma, beta\) \(not in the manifest: film\)$/],
];

const ctx: UrlStateContext = { actions: ['walk', 'run'], styles: ['normal'], bankCount: 4 };
// [case, link (hash), the notices as the page shows them]
const LINKS: [string, string, (notices: string[]) => void][] = [
  ['a right-to-left override cannot reverse the notice', `a=${encodeURIComponent('\u202Eklaw')}&seed=1`,
    (n) => expect(n).toEqual(['Ignored "a=\uFFFDklaw": not an action of this model.'])],
  ['isolates, zero-width characters and line breaks in a key', `${encodeURIComponent('x\u2067\u200B\u2069\ny')}=1`,
    (n) => expect(n).toEqual(['Ignored "x\uFFFDy=1": unknown parameter.'])],
  ['piled-up combining marks', `a=${encodeURIComponent('e' + '\u0301'.repeat(60))}`, (n) => expect(n).toEqual(['Ignored "a=e\uFFFD": not an action of this model.'])],
  ['a long value is cut to 40 characters', `a=${'w'.repeat(150)}`, (n) => expect(n).toEqual([`Ignored "a=${'w'.repeat(40)}…": not an action of this model.`])],
  ['a sequence of empty segments with a transition', 'seq=,,,&tr=99', (n) => expect(n).toEqual([
    'Ignored "seq=,,,": no segments (expected action:frames,action:frames,...); no sequence was made.',
    'Ignored "tr=99": only used with a sequence, and the link made none.'])],
  ['500 parameters give 20 notices and a count', Array.from({ length: 500 }, (_, i) => `k${i}=${i}`).join('&'),
    (n) => expect([n.length, n.at(-1)]).toEqual([21, 'and 480 more parameters were ignored.'])],
];

function serve(s: Served) {
  vi.stubGlobal('fetch', async () => {
    const body = typeof s.body === 'string' ? new TextEncoder().encode(s.body) : s.body;
    return new Response(body as Uint8Array<ArrayBuffer>, { status: s.status ?? 200, headers: s.type ? { 'content-type': s.type } : {} });
  });
}

async function failure(p: Promise<unknown> | (() => unknown)): Promise<GenerationError> {
  try {
    await (typeof p === 'function' ? p() : p);
  } catch (e) {
    expect(e).toBeInstanceOf(GenerationError);
    return e as GenerationError;
  }
  throw new Error('no error');
}

afterEach(() => vi.unstubAllGlobals());

describe('hostile files', () => {
  for (const [name, file, served, code, message] of DOWNLOADS) {
    it(name, async () => {
      serve(served);
      const expected = info(file, file.endsWith('.wasm') ? "this build's" : undefined);
      const err = await failure(downloadFile(`/models/${file}`, file, expected));
      expect([err.code, err.message]).toEqual([code, expect.stringMatching(message)]);
    });
  }

  it('the intact files download', async () => {
    for (const file of Object.keys(FILES)) {
      serve({ body: FILES[file]! });
      expect(await downloadFile(`/models/${file}`, file, info(file))).toEqual(FILES[file]);
    }
  });
});

describe('hostile manifests', () => {
  for (const [name, text, code, message] of MANIFESTS) {
    it(name, async () => {
      const err = await failure(() => parseManifestText(text));
      expect([err.code, err.message]).toEqual([code, expect.stringMatching(message)]);
    });
  }

  it('a missing manifest is manifest-missing, whatever the host answers', async () => {
    serve({ body: 'not found', status: 404 });
    expect((await failure(fetchManifest('/models/manifest.json'))).code).toBe('manifest-missing');
    serve({ body: INDEX_HTML, type: 'text/html' });
    expect((await failure(fetchManifest('/models/manifest.json'))).code).toBe('manifest-missing');
  });
});

describe('hostile decoder graphs', () => {
  for (const [name, info, message] of GRAPHS) {
    it(name, async () => {
      const err = await failure(() => checkGraph(info, makeManifest()));
      expect([err.code, err.message]).toEqual(['model-mismatch', expect.stringMatching(message)]);
    });
  }

  it('the graph the manifest describes passes', () => {
    expect(() => checkGraph(graph(['z', 'gamma', 'beta']), makeManifest())).not.toThrow();
  });
});

describe('hostile links', () => {
  for (const [name, link, check] of LINKS) {
    it(name, () => check(parseState(link, ctx).notices.map(formatNotice)));
  }

  it('a query mixed with the hash is not mixed in: the hash is used and the query named', () => {
    const r = parseLocation({ search: '?seq=run:60&tr=5', hash: '#seq=walk:60' }, ctx);
    expect(r.state.sequence?.segments.map((s) => s.action)).toEqual(['walk']);
    expect(r.state.sequence?.transition).not.toBe(5);
    expect(r.notices.map(formatNotice)).toEqual([
      'Ignored "?seq=run:60": the settings after "#" were used; the "?" part of the link was ignored.',
      'Ignored "?tr=5": the settings after "#" were used; the "?" part of the link was ignored.']);
  });
});

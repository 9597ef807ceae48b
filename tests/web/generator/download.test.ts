import { afterEach, describe, expect, it, vi } from 'vitest';
import { createHash } from 'node:crypto';
import { downloadFile, sha256Hex } from '../../../web/generator/download';
import { GenerationError } from '../../../web/generator/errors';

const payload = new Uint8Array(1000).map((_, i) => i % 251);
const sha = createHash('sha256').update(payload).digest('hex');

function serve(body: Uint8Array | null, status = 200) {
  vi.stubGlobal('fetch', async () => {
    if (body === null) throw new TypeError('Failed to fetch');
    // Two chunks, so progress is reported more than once.
    const stream = new ReadableStream<Uint8Array>({
      start(c) {
        c.enqueue(body.slice(0, 400));
        c.enqueue(body.slice(400));
        c.close();
      },
    });
    return new Response(stream, { status, statusText: status === 200 ? 'OK' : 'Not Found' });
  });
}

async function codeOf(p: Promise<unknown>): Promise<string> {
  try {
    await p;
  } catch (e) {
    expect(e).toBeInstanceOf(GenerationError);
    return (e as GenerationError).code;
  }
  return 'none';
}

afterEach(() => vi.unstubAllGlobals());

describe('downloadFile', () => {
  it('hashes like node:crypto', async () => {
    expect(await sha256Hex(payload)).toBe(sha);
  });

  it('downloads, reports progress against the manifest size and verifies', async () => {
    serve(payload);
    const seen: number[] = [];
    const bytes = await downloadFile('/m/x.bin', 'x.bin', { bytes: 1000, sha256: sha }, (p) => {
      expect(p.total).toBe(1000);
      seen.push(p.loaded);
    });
    expect(bytes).toEqual(payload);
    expect(seen).toEqual([0, 400, 1000]);
  });

  it('gives typed errors for missing, truncated, oversized and corrupt files', async () => {
    serve(null);
    expect(await codeOf(downloadFile('/x', 'x', { bytes: 1000, sha256: sha }))).toBe('file-missing');
    serve(payload, 404);
    expect(await codeOf(downloadFile('/x', 'x', { bytes: 1000, sha256: sha }))).toBe('file-missing');
    serve(payload.slice(0, 999));
    expect(await codeOf(downloadFile('/x', 'x', { bytes: 1000, sha256: sha }))).toBe('file-truncated');
    serve(new Uint8Array(1500));
    expect(await codeOf(downloadFile('/x', 'x', { bytes: 1000, sha256: sha }))).toBe('file-truncated');
    const bad = payload.slice();
    bad[10] = 99;
    serve(bad);
    expect(await codeOf(downloadFile('/x', 'x', { bytes: 1000, sha256: sha }))).toBe('file-corrupt');
  });
});

/**
 * MotionGenerator.prestart: the worker starts before the manifest is in (its runtime download
 * overlaps the manifest's); load() takes that worker over, replays its progress, and reports a
 * failure to start it met before. A fake Worker stands in for the browser's.
 */
import { afterEach, describe, expect, it, vi } from 'vitest';
import { MotionGenerator } from '../../../web/generator/client';
import { makeManifest } from './helpers';

class FakeWorker {
  static made: FakeWorker[] = [];
  onmessage: ((ev: { data: unknown }) => void) | null = null;
  onerror: ((ev: { message: string; preventDefault(): void }) => void) | null = null;
  onmessageerror: (() => void) | null = null;
  posted: unknown[] = [];
  terminated = false;
  constructor() {
    FakeWorker.made.push(this);
  }
  postMessage(msg: unknown): void {
    this.posted.push(msg);
  }
  terminate(): void {
    this.terminated = true;
  }
  emit(data: unknown): void {
    this.onmessage?.({ data });
  }
}

const ready = { type: 'ready', timings: { downloadMs: 1, sessionMs: 1 }, runtime: { backend: 'wasm', threads: 2, isolated: true } };

describe('MotionGenerator.prestart', () => {
  afterEach(() => {
    vi.unstubAllGlobals();
    FakeWorker.made = [];
  });

  it('load() takes over the prestarted worker and replays the progress it sent before', async () => {
    vi.stubGlobal('Worker', FakeWorker);
    MotionGenerator.prestart();
    MotionGenerator.prestart(); // once
    const [w] = FakeWorker.made;
    w!.emit({ type: 'progress', file: 'ort.wasm', loaded: 10, total: 100 });
    w!.emit({ type: 'progress', file: 'ort.wasm', loaded: 60, total: 100 });
    const progress: unknown[] = [];
    const loading = MotionGenerator.load({ manifest: makeManifest(), baseUrl: 'http://x/models/', onProgress: (p) => progress.push(p), threads: 2 });
    expect(FakeWorker.made).toHaveLength(1);
    expect(progress).toEqual([{ type: 'progress', file: 'ort.wasm', loaded: 60, total: 100 }]);
    expect(w!.posted).toEqual([expect.objectContaining({ type: 'init', baseUrl: 'http://x/models/', threads: 2 })]);
    w!.emit(ready);
    expect((await loading).runtime).toEqual(ready.runtime);
    // the next load starts a worker of its own
    void MotionGenerator.load({ manifest: makeManifest(), baseUrl: 'http://x/models/' });
    expect(FakeWorker.made).toHaveLength(2);
  });

  it('a worker that failed to start before load(): the load fails with worker-crashed', async () => {
    vi.stubGlobal('Worker', FakeWorker);
    MotionGenerator.prestart();
    FakeWorker.made[0]!.onerror?.({ message: 'SyntaxError', preventDefault: () => {} });
    await expect(MotionGenerator.load({ manifest: makeManifest(), baseUrl: 'http://x/' })).rejects.toMatchObject({ code: 'worker-crashed' });
    expect(FakeWorker.made[0]!.terminated).toBe(true);
  });
});

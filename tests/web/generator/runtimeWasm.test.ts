import { afterEach, describe, expect, it, vi } from 'vitest';
import { createHash } from 'node:crypto';
import { answerWithCompiled, downloadRuntimeWasm } from '../../../web/generator/runtimeWasm';
import { GenerationError } from '../../../web/generator/errors';

// A whole wasm module exporting ans() = 42.
const WASM = new Uint8Array([
  0x00, 0x61, 0x73, 0x6d, 0x01, 0x00, 0x00, 0x00, // magic, version
  0x01, 0x05, 0x01, 0x60, 0x00, 0x01, 0x7f, // type: () -> i32
  0x03, 0x02, 0x01, 0x00, // function 0 of type 0
  0x07, 0x07, 0x01, 0x03, 0x61, 0x6e, 0x73, 0x00, 0x00, // export "ans"
  0x0a, 0x06, 0x01, 0x04, 0x00, 0x41, 0x2a, 0x0b, // body: i32.const 42
]);
const FILE = 'ort-wasm-simd-threaded.wasm';
const expected = (bytes: Uint8Array) => ({ bytes: bytes.byteLength, sha256: createHash('sha256').update(bytes).digest('hex'), source: "this build's" });

function serve(body: Uint8Array, type = 'application/wasm') {
  vi.stubGlobal('fetch', async () => {
    const stream = new ReadableStream<Uint8Array>({
      start(c) {
        c.enqueue(body.slice(0, 11));
        c.enqueue(body.slice(11));
        c.close();
      },
    });
    return new Response(stream, { status: 200, headers: { 'content-type': type } });
  });
}

afterEach(() => vi.unstubAllGlobals());

describe('downloadRuntimeWasm', () => {
  it('compiles the file as it streams in and returns the checked bytes', async () => {
    serve(WASM);
    const seen: number[] = [];
    const wasm = await downloadRuntimeWasm('http://x/a.wasm', FILE, expected(WASM), (p) => seen.push(p.loaded));
    expect(Array.from(wasm.bytes)).toEqual(Array.from(WASM));
    expect(seen).toEqual([0, 11, WASM.length]);
    expect(wasm.module).toBeInstanceOf(WebAssembly.Module);
    const instance = await WebAssembly.instantiate(wasm.module!);
    expect((instance.exports.ans as () => number)()).toBe(42);
  });

  it('leaves the compile to the runtime where the server does not send application/wasm', async () => {
    serve(WASM, 'application/octet-stream');
    const wasm = await downloadRuntimeWasm('http://x/a.wasm', FILE, expected(WASM));
    expect(wasm.module).toBeNull();
    expect(wasm.bytes.byteLength).toBe(WASM.length);
  });

  it('reports a damaged file by its hash, as every model file', async () => {
    const damaged = WASM.slice();
    damaged[33] = 0x2b; // i32.const 43: still a valid module, so only the hash can tell
    serve(damaged);
    const err = await downloadRuntimeWasm('http://x/a.wasm', FILE, expected(WASM)).catch((e) => e);
    expect(err).toBeInstanceOf(GenerationError);
    expect((err as GenerationError).code).toBe('file-corrupt');
    expect(String((err as Error).message)).toMatch(/ort-wasm-simd-threaded\.wasm is corrupt: its sha256 .* differs from this build's/);
  });
});

describe('answerWithCompiled', () => {
  it('answers an instantiate of a view of the bytes\' buffer with the compiled module, and nothing else', async () => {
    serve(WASM);
    const wasm = await downloadRuntimeWasm('http://x/a.wasm', FILE, expected(WASM));
    const calls: unknown[] = [];
    const target = {
      instantiate: (source: unknown, imports?: WebAssembly.Imports) => {
        calls.push(source);
        return WebAssembly.instantiate(source as WebAssembly.Module, imports);
      },
    };
    const original = target.instantiate;
    const undo = answerWithCompiled(wasm, target);
    // the runtime's emscripten wraps the buffer it is given: new Uint8Array(buffer)
    type Answer = { instance: WebAssembly.Instance; module: WebAssembly.Module };
    const call = (source: unknown) => (target.instantiate as unknown as (s: unknown) => Promise<Answer>)(source);
    const got = await call(new Uint8Array(wasm.bytes.buffer));
    expect(got.module).toBe(wasm.module);
    expect((got.instance.exports.ans as () => number)()).toBe(42);
    expect(calls).toEqual([wasm.module]);
    // a copy of the bytes (another buffer) is compiled from its bytes, as the original does
    const copy = await call(WASM.slice());
    expect(copy.module).not.toBe(wasm.module);
    expect(calls[1]).toBeInstanceOf(Uint8Array);
    undo();
    expect(target.instantiate).toBe(original);
  });

  it('changes nothing where no module was compiled', () => {
    const target = { instantiate: () => Promise.resolve(null) };
    const original = target.instantiate;
    answerWithCompiled({ bytes: WASM, module: null }, target)();
    expect(target.instantiate).toBe(original);
  });
});

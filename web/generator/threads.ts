/**
 * How many threads the decoder runs on. onnxruntime-web can use more than one only where the page
 * is cross-origin isolated (SharedArrayBuffer: COOP/COEP headers, or the page's service worker,
 * web/isolation); elsewhere it keeps one, without error. Where isolated, the page takes the
 * runtime's own default, min(4, ceil(cores / 2)), but at least 2 on a machine with 2 or 3 cores
 * (where the default would be 1: on a 2-core machine two threads nearly halved every decode,
 * issue 36); a test may ask for a count (the parity checks at 1 and 2 threads).
 */

/** The most threads the runtime's default picks (its wasm backend's rule). */
export const MAX_DEFAULT_THREADS = 4;

/** `cores` as a whole number >= 1 (navigator.hardwareConcurrency may be absent). */
const cores1 = (cores: number): number => (Number.isFinite(cores) && cores >= 1 ? Math.floor(cores) : 1);

/** The runtime's default thread count on a machine with `cores` logical cores. */
export function defaultThreads(cores: number): number {
  return Math.min(MAX_DEFAULT_THREADS, Math.ceil(cores1(cores) / 2));
}

/** The page's count on an isolated page with `cores` logical cores: the default, at least 2 where there are 2. */
export function pageThreads(cores: number): number {
  const n = cores1(cores);
  return Math.min(n, Math.max(2, defaultThreads(n)));
}

/**
 * The value for `ort.env.wasm.numThreads`: 1 where the page is not isolated (more would only draw
 * the runtime's warning), else `requested` (a whole number >= 1) or pageThreads.
 */
export function threadsFor(isolated: boolean, cores: number, requested?: number | null): number {
  if (!isolated) return 1;
  if (requested !== undefined && requested !== null && Number.isInteger(requested) && requested >= 1) return requested;
  return pageThreads(cores);
}

/** The footer's words for the backend and the threads the decoder actually got: "wasm, 2 threads". */
export function runtimeLabel(backend: string, threads: number): string {
  return `${backend}, ${threads} thread${threads === 1 ? '' : 's'}`;
}

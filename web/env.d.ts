/** Compile-time constants from vite.config.ts (`define`). */
declare const __USER_BODY__: import('./io/userBody.ts').UserBody | null;
/** onnxruntime-web's ort-wasm-simd-threaded.wasm as this build ships it (name, bytes, sha256). */
declare const __ORT_WASM__: { readonly file: string; readonly bytes: number; readonly sha256: string };
/** three.js's copy of meshoptimizer's simplifier (web/viewer/bodyLod; no types shipped with three). */
declare module 'three/examples/jsm/libs/meshopt_simplifier.module.js' {
  export const MeshoptSimplifier: import('./viewer/bodyLod').Simplifier;
}

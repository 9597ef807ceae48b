/** Public surface of the generation engine. */
export { MotionGenerator, type GeneratedMotions, type LoadOptions } from './client';
export { GenerationError, type GenerationErrorCode } from './errors';
export { validateManifest, displayName, type Manifest, type BankEntry, type Labelled } from './manifest';
export { downloadFile, type Progress } from './download';
export type { GenerateRequest, FilmSpec, FilmSource, LatentSpec, SampleInfo } from './request';
export { MAX_COUNT, resolveAction, resolveStyle } from './request';
export { randomSeed } from './prng';

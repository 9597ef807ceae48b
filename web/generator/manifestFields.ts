/**
 * The manifest validator's field checks (manifest.ts and the motion steps' settings, web/motion/):
 * each returns the value typed or throws GenerationError('manifest-invalid') naming the field.
 */
import { GenerationError } from './errors';

export function fail(field: string, why: string): never {
  throw new GenerationError('manifest-invalid', `manifest.json: ${field} ${why}`);
}

export function isObject(v: unknown): v is Record<string, unknown> {
  return typeof v === 'object' && v !== null && !Array.isArray(v);
}

export function int(v: unknown, field: string, min = 0): number {
  if (typeof v !== 'number' || !Number.isInteger(v) || v < min) fail(field, `must be an integer >= ${min}`);
  return v;
}

export function str(v: unknown, field: string): string {
  if (typeof v !== 'string' || v.length === 0) fail(field, 'must be a non-empty string');
  return v;
}

export function arr(v: unknown, field: string): unknown[] {
  if (!Array.isArray(v)) fail(field, 'must be a list');
  return v;
}

export function obj(v: unknown, field: string): Record<string, unknown> {
  if (!isObject(v)) fail(field, 'must be an object');
  return v;
}

/** A number in [min, max] (a whole one with `whole`); the card names the field, the range and the value. */
export function bounded(v: unknown, field: string, min: number, max: number, whole = false): number {
  if (typeof v !== 'number' || !Number.isFinite(v) || v < min || v > max || (whole && !Number.isInteger(v))) {
    fail(field, `must be ${whole ? 'a whole number' : 'a number'} from ${min} to ${max}, got ${JSON.stringify(v) ?? String(v)}`);
  }
  return v;
}

/**
 * The field checks of the files the page validates: the manifest (manifest.ts and the motion
 * steps' settings, web/motion/) and the model index (modelIndex.ts). Each check returns the value
 * typed or throws GenerationError(code) naming the file and the field.
 */
import { GenerationError, type GenerationErrorCode } from './errors';

export function isObject(v: unknown): v is Record<string, unknown> {
  return typeof v === 'object' && v !== null && !Array.isArray(v);
}

export interface FieldChecks {
  fail(field: string, why: string): never;
  int(v: unknown, field: string, min?: number): number;
  str(v: unknown, field: string): string;
  arr(v: unknown, field: string): unknown[];
  obj(v: unknown, field: string): Record<string, unknown>;
  /** A number in [min, max] (a whole one with `whole`); the error names the field, the range and the value. */
  bounded(v: unknown, field: string, min: number, max: number, whole?: boolean): number;
}

/** The checks of one file: errors read "<file>: <field> <why>" with the given code. */
export function fieldChecks(code: GenerationErrorCode, file: string): FieldChecks {
  const fail = (field: string, why: string): never => {
    throw new GenerationError(code, `${file}: ${field} ${why}`);
  };
  return {
    fail,
    int(v, field, min = 0) {
      if (typeof v !== 'number' || !Number.isInteger(v) || v < min) fail(field, `must be an integer >= ${min}`);
      return v as number;
    },
    str(v, field) {
      if (typeof v !== 'string' || v.length === 0) fail(field, 'must be a non-empty string');
      return v as string;
    },
    arr(v, field) {
      if (!Array.isArray(v)) fail(field, 'must be a list');
      return v as unknown[];
    },
    obj(v, field) {
      if (!isObject(v)) fail(field, 'must be an object');
      return v as Record<string, unknown>;
    },
    bounded(v, field, min, max, whole = false) {
      if (typeof v !== 'number' || !Number.isFinite(v) || v < min || v > max || (whole && !Number.isInteger(v))) {
        fail(field, `must be ${whole ? 'a whole number' : 'a number'} from ${min} to ${max}, got ${JSON.stringify(v) ?? String(v)}`);
      }
      return v as number;
    },
  };
}

// manifest.json's checks ('manifest-invalid'); typed one by one, as narrowing on `never` needs
const manifest = fieldChecks('manifest-invalid', 'manifest.json');
export const fail: FieldChecks['fail'] = manifest.fail;
export const int: FieldChecks['int'] = manifest.int;
export const str: FieldChecks['str'] = manifest.str;
export const arr: FieldChecks['arr'] = manifest.arr;
export const obj: FieldChecks['obj'] = manifest.obj;
export const bounded: FieldChecks['bounded'] = manifest.bounded;

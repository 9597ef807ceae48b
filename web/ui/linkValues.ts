/**
 * Reading one value of a link (urlState.ts): a whole number or a number within a range, or one
 * of a list; each gives the value or the reason it was ignored.
 */

export type Read<T> = { readonly ok: T } | { readonly error: string };
export const ok = <T>(v: T): Read<T> => ({ ok: v });
export const fail = <T>(error: string): Read<T> => ({ error });

export function oneOf<T extends string>(v: string, list: readonly T[], reason: string): Read<T> {
  // The list's own string goes into the state, never the input.
  const i = list.indexOf(v as T);
  return i >= 0 ? ok(list[i] as T) : fail(reason);
}

export const INT_RE = /^\d{1,16}$/;
const NUM_RE = /^[+-]?(\d+(\.\d*)?|\.\d+)([eE][+-]?\d{1,3})?$/;

export function readInt(v: string, min: number, max: number): Read<number> {
  if (!INT_RE.test(v)) return fail('not a whole number');
  const x = Number(v);
  if (!Number.isSafeInteger(x) || x < min || x > max) return fail(`out of range ${min}-${max}`);
  return ok(x);
}

export function readNum(v: string, min: number, max: number): Read<number> {
  if (v.length > 40 || !NUM_RE.test(v)) return fail('not a number');
  const x = Number(v);
  if (!Number.isFinite(x)) return fail('not a finite number');
  if (x < min || x > max) return fail(`out of range ${min}-${max}`);
  return ok(x === 0 ? 0 : x); // no -0 in the state
}

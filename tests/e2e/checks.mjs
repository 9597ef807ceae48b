// The small check runner of the browser checks that serve dist/ themselves (sequence.e2e.mjs,
// teach.e2e.mjs, motion.e2e.mjs): one line per check, `ok` or `FAIL` with the reason; E2E_ONLY=regex runs the
// first check (it opens the page) and the checks whose names match.

export const results = [];
const ONLY = process.env.E2E_ONLY ? new RegExp(process.env.E2E_ONLY, 'i') : null;

export async function check(name, fn) {
  if (ONLY && results.length > 0 && !ONLY.test(name)) return;
  const t0 = Date.now();
  try {
    await fn();
    results.push(true);
    console.log(`  ok   ${name} (${Date.now() - t0} ms)`);
  } catch (err) {
    results.push(false);
    console.log(`  FAIL ${name}: ${err?.message ?? err}`);
  }
}

export function assert(cond, message) {
  if (!cond) throw new Error(message);
}

/** Prints "<suite>: n passed, m failed" and exits with the verdict. */
export function finish(suite) {
  const failed = results.filter((ok) => !ok).length;
  console.log(`${suite}: ${results.length - failed} passed, ${failed} failed`);
  process.exit(failed === 0 ? 0 : 1);
}

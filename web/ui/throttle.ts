/**
 * Leading + trailing throttle: the first call runs at once, later calls within `intervalMs`
 * collapse into one trailing run with the latest arguments. Used for live regeneration while a
 * slider is dragged.
 */
export function throttle<A extends unknown[]>(fn: (...args: A) => void, intervalMs: number, now: () => number = () => performance.now()) {
  let last = -Infinity;
  let timer: ReturnType<typeof setTimeout> | null = null;
  let pending: A | null = null;
  const run = (args: A) => {
    last = now();
    fn(...args);
  };
  const throttled = (...args: A) => {
    const wait = last + intervalMs - now();
    if (wait <= 0 && timer === null) {
      run(args);
      return;
    }
    pending = args;
    if (timer === null) {
      timer = setTimeout(() => {
        timer = null;
        const p = pending;
        pending = null;
        if (p) run(p);
      }, Math.max(0, wait));
    }
  };
  /** True while a trailing run is scheduled. */
  throttled.pending = () => timer !== null;
  throttled.cancel = () => {
    if (timer !== null) clearTimeout(timer);
    timer = null;
    pending = null;
  };
  return throttled;
}

/**
 * What the page says about a link parameter it ignored (urlState.ts, sequenceLink.ts, padLink.ts
 * find them): the parameter and value as echoed from the link, and why.
 */

export interface UrlNotice {
  /** the parameter as found in the URL (see `echo`: at most 40 characters, no control characters) */
  readonly key: string;
  /** the value as found (see `echo`) */
  readonly value: string;
  /** why it was ignored, in plain words */
  readonly reason: string;
}

/** A notice as [text before, the part echoed from the link, text after]: the page shows the middle
 * part direction-isolated (<bdi>), so right-to-left text from the link stays inside its quotes. */
export function noticeParts(n: UrlNotice): [string, string, string] {
  return n.key ? ['Ignored ', `"${n.key}=${n.value}"`, `: ${n.reason}.`] : ['', '', `${n.reason}.`];
}

/** One line per notice, for the small banner. */
export function formatNotice(n: UrlNotice): string {
  return noticeParts(n).join('');
}

// Control and format characters (bidirectional overrides and isolates such as U+202E, zero-width
// characters, line breaks) and runs of 3+ combining marks: each run shows as one U+FFFD.
const UNSAFE_ECHO = /[\p{Cc}\p{Cf}\p{Zl}\p{Zp}]+|\p{M}{3,}/gu;
const ECHO_CHARS = 40;

/** Text from the link as the notices may show it: no character that could reorder or hide the
 * rest of the notice, and at most ECHO_CHARS code points (then an ellipsis). */
export function echo(s: string): string {
  const chars = Array.from(s.replace(UNSAFE_ECHO, '\uFFFD'));
  return chars.length > ECHO_CHARS ? `${chars.slice(0, ECHO_CHARS).join('')}…` : chars.join('');
}

// Types of trace.mjs (for the TypeScript unit test that imports it).
export interface TraceEvent {
  name?: string;
  cat?: string;
  ph?: string;
  ts: number;
  dur?: number;
  pid?: number;
  tid?: number;
  id?: string;
  id2?: { local?: string; global?: string };
  args?: Record<string, unknown> & { name?: string };
}
export interface Span {
  name: string;
  start: number;
  end: number;
  pid?: number;
  tid?: number;
}
export interface GenerationRow {
  start: number;
  plan: number;
  workerPlan: number;
  decode: number;
  transit: number;
  clips: number;
  setup: number;
  wait: number;
  render: number;
  total: number;
  present: number;
  screen: number;
}
export function userSpans(events: readonly TraceEvent[]): Span[];
export function threadEvents(events: readonly TraceEvent[], name: string, thread: string, pid: number): { start: number; end: number }[];
export function generationRows(events: readonly TraceEvent[]): GenerationRow[];
export function unionMs(intervals: readonly { start: number; end: number }[]): number;
export function percentile(values: readonly number[], p: number): number;
export function summarize<K extends string>(rows: readonly Record<K, number>[], keys: readonly K[]): Record<K, { median: number; p95: number; n: number }>;

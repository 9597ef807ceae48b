/**
 * Does the decoder graph fit the manifest and the FiLM bank? Checked when the session opens, so a
 * decoder from another export (another latent size, a missing output, other input names) gets a
 * card naming the mismatch instead of failing at the first decode. The graph takes z [B, D] and
 * gamma, beta [B, T, D] (the manifest's DECODER_INPUTS, nothing else) and has the manifest's one
 * output [B, T, channels]; a graph from an older export (a clock or a GRU state input, a state
 * output) is named as such.
 */
import { GenerationError } from './errors';
import { DECODER_INPUTS, OLD_DECODER_INPUTS, OLDER_EXPORT, type Manifest } from './manifest';

export interface GraphInfo {
  readonly inputNames: readonly string[];
  readonly outputNames: readonly string[];
  readonly inputMetadata?: readonly { readonly name: string; readonly isTensor: boolean; readonly shape?: readonly (number | string)[] }[];
  readonly outputMetadata?: readonly { readonly name: string; readonly isTensor: boolean; readonly shape?: readonly (number | string)[] }[];
}

type Shape = readonly (number | string)[];

const show = (shape: Shape) => `[${shape.map((d) => (typeof d === 'number' ? String(d) : d)).join(', ')}]`;

/** The first dimension where `graph` has a number that differs from the manifest's number, or the rank. */
function differs(graph: Shape, manifest: Shape): boolean {
  if (graph.length === 0) return false; // the graph does not say
  if (graph.length !== manifest.length) return true;
  return graph.some((d, i) => typeof d === 'number' && d > 0 && typeof manifest[i] === 'number' && d !== manifest[i]);
}

/** Throws GenerationError 'model-mismatch' naming what differs between the graph and the manifest. */
export function checkGraph(graph: GraphInfo, manifest: Manifest): void {
  const file = manifest.decoder.file;
  const mismatch = (what: string): never => {
    throw new GenerationError('model-mismatch', `${file} does not fit manifest.json: ${what}`);
  };
  const inputs = Object.keys(manifest.decoder.inputs);
  const older = graph.inputNames.filter((n) => !(DECODER_INPUTS as readonly string[]).includes(n));
  if (older.length > 0 && older.every((n) => OLD_DECODER_INPUTS.includes(n))) {
    mismatch(`its inputs [${graph.inputNames.join(', ')}] (${older.join(', ')} besides ${DECODER_INPUTS.join(', ')}) ${OLDER_EXPORT}`);
  }
  const missing = inputs.filter((n) => !graph.inputNames.includes(n));
  const extra = graph.inputNames.filter((n) => !inputs.includes(n));
  if (missing.length > 0 || extra.length > 0) {
    mismatch(`its inputs are [${graph.inputNames.join(', ')}], the manifest's [${inputs.join(', ')}]` +
      `${missing.length ? ` (missing ${missing.join(', ')})` : ''}${extra.length ? ` (not in the manifest: ${extra.join(', ')})` : ''}`);
  }
  const output = manifest.decoder.output;
  if (!graph.outputNames.includes(output.name)) mismatch(`it has no output "${output.name}" (its outputs are [${graph.outputNames.join(', ')}])`);
  if (graph.outputNames.length !== 1) mismatch(`it has the outputs [${graph.outputNames.join(', ')}], the manifest's [${output.name}] only`);
  const shapes = new Map<string, Shape>();
  for (const m of [...(graph.inputMetadata ?? []), ...(graph.outputMetadata ?? [])]) if (m.isTensor && m.shape) shapes.set(m.name, m.shape);
  const latent = shapes.get('z')?.at(-1);
  if (typeof latent === 'number' && latent > 0 && latent !== manifest.decoder.latent_dim) {
    mismatch(`it takes z of ${latent} channels, the manifest's latent_dim and the FiLM bank (dim ${manifest.film_bank.dim} = 2 x ${manifest.film_bank.dim / 2}) give ${manifest.decoder.latent_dim}`);
  }
  const channels = shapes.get(manifest.decoder.output.name)?.at(-1);
  if (typeof channels === 'number' && channels > 0 && channels !== manifest.pose.channels) {
    mismatch(`its output ${manifest.decoder.output.name} has ${channels} channels, the manifest's pose ${manifest.pose.channels}`);
  }
  for (const [name, spec] of [...Object.entries(manifest.decoder.inputs), [output.name, output] as const]) {
    const shape = shapes.get(name);
    if (shape && differs(shape, spec.shape)) mismatch(`${name} has shape ${show(shape)} in the graph, ${show(spec.shape)} in the manifest`);
  }
}

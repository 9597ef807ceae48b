/**
 * The motion unit: from the decoder's output to the motion the page draws and downloads (mirror of
 * export/umcvae/motion/run.py). `run(decoded, request, steps, body)` applies the steps in the order
 * the manifest's `motion_steps` lists them, each with its settings; every step is one module of
 * this folder (web/motion/step.ts says what a step is) with a twin of the same name in
 * export/umcvae/motion/. The page calls it in one place, on the main thread, on each answer of the
 * worker (web/studio/generation.ts); the evaluation, the samples and the figures call the Python
 * `run`, and the end-to-end golden (tests/fixtures/parity/motion_run.json) holds the two to the
 * same numbers.
 */
import type { MotionTensor } from '../generator/decoder';
import { arr, fail, obj, str } from '../generator/manifestFields';
import { footLock, type FootLockSettings } from './footLock';
import { seamSmoothing, type SeamSmoothingSettings } from './seamSmoothing';
import type { MotionBody, MotionRequest, MotionStepModule } from './step';

export type MotionStep = SeamSmoothingSettings | FootLockSettings;
export type MotionStepName = MotionStep['name'];

/** Every step this page runs, by the name the manifest gives it. */
const STEPS: { readonly [N in MotionStepName]: MotionStepModule<Extract<MotionStep, { name: N }>> } = {
  seam_smoothing: seamSmoothing,
  foot_lock: footLock,
};

function isStepName(name: string): name is MotionStepName {
  return Object.prototype.hasOwnProperty.call(STEPS, name);
}

/** The manifest's motion_steps, checked: each a step this page runs, listed once, with valid settings. */
export function validateMotionSteps(v: unknown, skeletonJoints: readonly unknown[]): MotionStep[] {
  const seen = new Set<string>();
  return arr(v, 'motion_steps').map((item, i) => {
    const field = `motion_steps[${i}]`;
    const s = obj(item, field);
    const name = str(s.name, `${field}.name`);
    if (!isStepName(name)) fail(`${field}.name`, `"${name}" is not a motion step this page runs (${Object.keys(STEPS).join(', ')})`);
    if (seen.has(name)) fail(`${field}.name`, `"${name}" is listed twice`);
    seen.add(name);
    return STEPS[name].settings(s, field, skeletonJoints);
  });
}

/** The settings of the step called `name`, or undefined where the manifest has none. */
export function stepSettings<N extends MotionStepName>(steps: readonly MotionStep[], name: N): Extract<MotionStep, { name: N }> | undefined {
  return steps.find((s) => s.name === name) as Extract<MotionStep, { name: N }> | undefined;
}

/** Applies the steps to motion [B, T, C] in place, in their order; returns the steps that acted. */
export function run(decoded: MotionTensor, request: MotionRequest, steps: readonly MotionStep[], body: MotionBody): MotionStep[] {
  return steps.filter((step) => (STEPS[step.name] as MotionStepModule<MotionStep>).apply(decoded, request, step, body));
}

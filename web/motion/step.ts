/**
 * What every motion step is (web/motion/run.ts applies them): a name as the manifest's
 * motion_steps writes it, a check of its settings there, and what it does to the motion.
 */
import type { MotionTensor } from '../generator/decoder';

/** What the steps need of the request: a sequence's segment lengths (null: a clip) and the page's foot-lock toggle. */
export interface MotionRequest {
  readonly segments: readonly number[] | null;
  readonly footLock: boolean;
}

/** What the steps need of the model: its skeleton and frame rate. */
export interface MotionBody {
  readonly skeleton: {
    readonly joints: readonly string[];
    readonly parents: readonly number[];
    /** [J*3] rest joint positions, metres */
    readonly restJoints: ArrayLike<number>;
    readonly rot6d: 'columns' | 'rows';
  };
  readonly fps: number;
}

export interface MotionStepModule<S extends { readonly name: string }> {
  readonly name: S['name'];
  /** the manifest's settings of the step (`field` names it in the card), checked against the skeleton's joints */
  settings(s: Record<string, unknown>, field: string, skeletonJoints: readonly unknown[]): S;
  /** changes motion [B, T, C] in place; false: the step does not act on this request */
  apply(motion: MotionTensor, request: MotionRequest, settings: S, body: MotionBody): boolean;
}

// Messages between the hull page and its worker. The worker holds every history and build; the
// page holds only what it draws. A view asks for one version at a time and gets the patch from the
// version it shows (the library's HullView), so a jump costs what differs between the two, never a
// walk over the steps between; while a request is out the page only remembers the newest wish.
import type { Edit, HullFormatName, StepInfo, StepSummary } from '../js/index.js';

/** What a step did, for its overlays and caption: the library's `StepInfo` of a step after
 * version 0 (its light and summary present), posted as the library gives it. */
export type StepView = StepInfo & { readonly light: number; readonly summary: StepSummary };

/** Which half of a step is shown: before it (its lit faces) or after it (its tent). */
export type Phase = 'lit' | 'tent';

export interface Patch {
  faceCount: number;
  full: boolean;
  faces: Uint32Array;
  slots: Uint32Array;
  pointsFull: boolean;
  indices: Uint32Array;
  /** State per point listed (or per point when `pointsFull`): 0 pending, 1 on the hull, 2 discarded, 3 removed. */
  states: Uint8Array;
  /** RGB per point listed (or per point when `pointsFull`). */
  colors: Uint8Array;
  /** Another point set than before: `positions` are the shown version's points. */
  newPoints: boolean;
  /** The point set shown before with points added or moved (a fork's edit): the buffers stay and
   * grow, `positions` are the new ones, the rest is a patch (the new points' states in `indices`). */
  edited: boolean;
  positions: Float32Array | null;
}

export type Request =
  | { type: 'build'; dist: string; n: number; seed: number; points?: Float64Array; text?: string; name?: string }
  | { type: 'fork'; local: number; step: number; edit: Edit }
  | { type: 'show'; view: number; local: number; step: number; phase: Phase; seq: number }
  | { type: 'export'; local: number; step: number; format: HullFormatName }
  | { type: 'forget'; view: number }
  /** Every future as one history file. */
  | { type: 'save'; compact?: boolean }
  /** A history file's futures in place of the ones held (a refused file leaves them). */
  | { type: 'open'; bytes: ArrayBuffer; name: string };

export type Reply =
  | { type: 'ready' }
  | {
      type: 'started';
      local: number;
      parent: number | null;
      forkStep: number;
      summary: string;
      positions: Float32Array;
      /** A first build's input as given (a file's points, for a link that carries a small set). */
      input: Float64Array | null;
    }
  | { type: 'progress'; local: number; length: number; pending: number; total: number }
  | {
      type: 'done';
      local: number;
      id: number;
      length: number;
      faces: number;
      stats: Record<string, number>;
      memoryBytes: number;
      buildMs: number;
      /** The threads it was built on: 2 (its store written on a pool thread) or 1. */
      threads: number;
      /** Why one thread, where it was. */
      oneThreadWhy: string;
      planeSideTests: Float64Array;
      dictOps: Float64Array;
      /** Why the build stopped before the end (its memory budget): the steps that fit are kept. */
      warning?: string;
    }
  | { type: 'degenerate'; message: string; name?: string }
  | {
      type: 'shown';
      view: number;
      seq: number;
      local: number;
      step: number;
      phase: Phase;
      patch: Patch;
      info: StepView | null;
      /** Pending points at the version shown. */
      pending: number;
    }
  | { type: 'file'; name: string; text: string }
  | { type: 'saved'; name: string; bytes: Uint8Array<ArrayBuffer>; futures: number; compact: boolean; left: number }
  | { type: 'opened'; name: string; futures: number; versions: number; ms: number; seed: number; compact: boolean }
  | { type: 'error'; message: string; during: 'build' | 'fork' | 'show' | 'export' | 'save' | 'open'; view?: number; seq?: number };

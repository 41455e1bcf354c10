// Messages between the page and the construction worker. A fork's edit is the package's own
// `Edit` (typed arrays and numbers, so it is sent as is); what a future knows (its points, its
// edit's summary, its parent and fork step) is read from the library's Construction and History.
import type { Edit } from '../js/index.js';

export interface WireStep {
  light: number;
  removed: Uint32Array;
  added: Uint32Array;
}

export type Request =
  | { type: 'build'; dist: string; n: number; seed: number; points?: Float64Array }
  | { type: 'fork'; local: number; step: number; edit: Edit }
  | { type: 'states'; local: number; step: number }
  | { type: 'counters'; local: number };

export type Reply =
  | { type: 'started'; local: number; points: Float64Array; parent: number | null; forkStep: number; summary: string; base: Uint32Array }
  | { type: 'steps'; local: number; first: number; steps: WireStep[]; pending: number; total: number }
  | {
      type: 'done';
      local: number;
      id: number;
      parent: number | null;
      forkStep: number;
      summary: string;
      length: number;
      faces: number;
      stats: Record<string, number>;
      memoryBytes: number;
      version0: Uint32Array;
      /** Why the build stopped before the end (its memory budget): the steps that fit are kept. */
      warning?: string;
    }
  | { type: 'states'; local: number; step: number; states: Uint8Array; pendingFaces: Uint32Array; faceCount: number }
  | { type: 'counters'; local: number; planeSideTests: Float64Array; keyComparisons: Float64Array }
  | { type: 'error'; message: string };

// The explorer page's state: its futures, the fork specs a link carries, the views and what each is asked to show.
import type { Picker } from './picker';
import type { Phase, StepView } from './protocol';

export interface Future {
  local: number;
  id: number | null;
  parent: number | null;
  forkStep: number;
  summary: string;
  positions: Float32Array;
  /** A first build's input (for a link that carries a small file). */
  input: Float64Array | null;
  length: number;
  done: boolean;
  pending: number;
  total: number;
  faces: number | null;
  memoryBytes: number;
  buildMs: number;
  /** The threads it was built on (2: its store written on a pool thread), and why one. */
  threads?: number;
  oneThreadWhy?: string;
  warning?: string;
  tests: Float64Array | null;
  dict: Float64Array | null;
  /** How it was forked, for the URL (null for the root or an edit too large to share). */
  spec: ForkSpec | null;
}

/** A fork's edit, small enough for a link: regenerated points, removed and moved pending points. */
export interface ForkSpec {
  step: number;
  n: number;
  dist: string;
  scale: number;
  gen: number;
  reseed?: number;
  rm?: number[];
  mv?: [number, number, number, number][];
}

export interface Wish {
  local: number;
  step: number;
  phase: Phase;
}

export interface ViewState {
  index: number;
  canvas: HTMLCanvasElement;
  /** The points and camera of the view, for picking (the drawing may be in a worker). */
  picker: Picker;
  observer: ResizeObserver;
  /** Faces drawn, and (for the tests) a copy of what the view draws. */
  faces: number;
  mirror: { faces: Uint32Array; colours: Uint8Array } | null;
  frameTimes: number[];
  /** The newest request whose patch the drawing has shown on screen. */
  drawn: number;
  label: HTMLElement;
  shown: Wish | null;
  wanted: Wish | null;
  inFlight: boolean;
  seq: number;
  /** The shown version's point states (0 pending, 1 on the hull, 2 inside, 3 removed). */
  states: Uint8Array;
  info: StepView | null;
  pending: number;
}

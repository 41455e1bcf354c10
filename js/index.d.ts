// Types of the `ptri` package (hand-written facade over the generated wasm-bindgen types).

/** Loads the WebAssembly module once; later calls return the same promise. */
export function init(source?: BufferSource | URL | string | Response | WebAssembly.Module): Promise<void>;

export type DistributionName = 'on-sphere' | 'eq-heavy' | 'pol-heavy' | 'in-ball' | 'bord-heavy';
/** The five distributions of the paper's experiments. */
export const DISTRIBUTIONS: readonly DistributionName[];

/** Values of `Snapshot.states`. */
export const PointState: Readonly<{ PENDING: 0; ON_HULL: 1; DISCARDED: 2; REMOVED: 3 }>;

/** `n` points of a distribution, xyz interleaved; bit-for-bit the points `ptri points` prints. */
export function points(dist: DistributionName, n: number, seed?: number): Float64Array;

export interface StepRecord {
  /** The light source of the step (an input index), null for version 0. */
  readonly light: number | null;
  /** Faces removed (three indices each). */
  readonly removed: Uint32Array;
  /** Tent faces added (three indices each; the third is the light source). */
  readonly added: Uint32Array;
  /** The horizon as a cycle of edges (two indices each). */
  readonly horizon: Uint32Array;
}

/** An immutable version of a hull. */
export class Snapshot {
  private constructor();
  /** Its step number. */
  readonly stepNumber: number;
  /** What the step that made it did. */
  readonly step: StepRecord;
  /** Triangles (input point indices, counter-clockwise from outside), three per face. */
  readonly indices: Uint32Array;
  readonly faceCount: number;
  readonly vertexCount: number;
  /** 3 for a polytope; 2, 1, 0 or -1 for a lower-dimensional result. */
  readonly dimension: number;
  /** Per input point: PointState.PENDING, ON_HULL, DISCARDED or REMOVED. */
  readonly states: Uint8Array;
  /** The faces the pending points wait on, in index order (three indices each). */
  readonly pendingFaces: Uint32Array;
}

export interface Edit {
  /** New points, xyz interleaved; they get the next indices. */
  addPoints?: Float64Array | number[];
  /** Pending points to drop. */
  removePoints?: Uint32Array | number[];
  /** Pending points to move. */
  movePoints?: { indices: Uint32Array | number[]; positions: Float64Array | number[] };
  /** A new seed for the future's random choices. */
  reseed?: number;
}

export interface HullStats {
  readonly steps: number;
  readonly planeSideTests: number;
  readonly flops: number;
  readonly dictOps: number;
  readonly keyComparisons: number;
  readonly facesVisited: number;
  readonly pointsDiscarded: number;
  readonly pointMoves: number;
  readonly facesCreated: number;
  readonly buildMs: number;
}

export interface Diff {
  readonly added: Uint32Array;
  readonly removed: Uint32Array;
}

/** A hull's versions. Free it with `free()` (or `using`); a FinalizationRegistry is the safety net. */
export class History {
  private constructor();
  /** Number of versions (steps + 1). */
  readonly length: number;
  readonly dimension: number;
  /** Stable id of this future. */
  readonly id: number;
  readonly parent: { id: number; step: number } | null;
  readonly editSummary: string;
  readonly points: Float64Array;
  readonly degenerateVertices: Uint32Array;
  readonly stats: HullStats;
  /** Bytes of WebAssembly memory this history's build holds (shared versions counted with the parent). */
  readonly memoryBytes: number;
  snapshot(step: number): Snapshot;
  /** Checks version `step` exactly; true, or throws an Error naming the violation. */
  verify(step: number): true;
  diff(a: number, b: number): Diff;
  fork(step: number, edit?: Edit): History;
  union(step: number, other: History, otherStep?: number): History;
  /** Like fork, but returns the future's Construction before its first step. */
  forkStart(step: number, edit?: Edit): Construction;
  /** Steps `from..=to` as records. */
  records(from: number, to: number): Records;
  /** What step `step` did (version 0: light null, no faces, summary null). */
  stepInfo(step: number): StepInfo;
  /** Cumulative counters after each of this future's own steps. */
  readonly stepCounters: { planeSideTests: Float64Array; keyComparisons: Float64Array; dictOps: Float64Array };
  free(): void;
  [Symbol.dispose](): void;
}

export interface BuildOptions {
  seed?: number;
  /** 'full' (every version), 'none' (records only) or 'every:K'. */
  history?: 'full' | 'none' | `every:${number}`;
  /**
   * The light source of each step: 'random' (a random point of a random face: the paper's rule,
   * the default) or 'furthest' (that face's point furthest above it: qhull's rule, fewer tests).
   */
  light?: 'random' | 'furthest';
  /**
   * The most bytes the build may hold (default: no limit beyond what is left of WebAssembly's
   * 4 GiB). Past it the build stops with a `BudgetError`, a RangeError carrying the history of the
   * steps that fit.
   */
  maxBytes?: number;
}

/** Thrown by `buildHull` at the memory budget: the steps that fit are in `history`. */
export interface BudgetError extends RangeError {
  /** Always true: how a budget stop is told from other RangeErrors. */
  readonly budget: true;
  history: History;
}

/**
 * The convex hull of `points` (xyz interleaved) with its full history.
 * @throws {BudgetError} at the memory budget (`maxBytes`, or WebAssembly's 4 GiB).
 */
export function buildHull(points: Float64Array | number[], options?: BuildOptions): History;

/** The hull of the union of two versions' point sets. */
export function union(a: History, stepA: number, b: History, stepB: number): History;

/** Bytes of WebAssembly linear memory in use (it grows, never shrinks). */
export function wasmMemoryBytes(): number;

/** Bytes the module's allocator holds for live objects (falls back when they are freed). */
export function wasmLiveBytes(): number;

export interface StepChange {
  readonly light: number;
  readonly removed: Uint32Array;
  readonly added: Uint32Array;
}

/** Records of consecutive steps, the first numbered `first`. */
export interface Records {
  readonly first: number;
  readonly steps: StepChange[];
}

/** A build in progress. */
export class Construction {
  private constructor();
  advance(steps: number): number;
  readonly done: boolean;
  readonly length: number;
  readonly pendingCount: number;
  /** Faces of the version it started from (three indices each). */
  readonly baseFaces: Uint32Array;
  /** The future it forks from and the step, or null for a first build (as its History will say). */
  readonly parent: { id: number; step: number } | null;
  /** What the fork changed ("root" for a first build). */
  readonly editSummary: string;
  /** The input points of the future it builds (a fork's: its parent's, edited), xyz interleaved. */
  readonly points: Float64Array;
  takeRecords(): Records;
  /** What step `step` of the build so far did (`step < length`). */
  stepInfo(step: number): StepInfo;
  finish(): History;
  /** The history of the steps taken so far, without taking more (after a budget RangeError). */
  finishHere(): History;
  free(): void;
  [Symbol.dispose](): void;
}

/** What one step did, in numbers. */
export interface StepSummary {
  /** Lit faces (removed). */
  readonly lit: number;
  /** Horizon edges. */
  readonly horizon: number;
  /** Tent faces (added). */
  readonly tent: number;
  /** Points of the lit faces moved to a tent face. */
  readonly reassigned: number;
  /** Points of the lit faces found inside the new hull. */
  readonly discarded: number;
  /** Vertices inside the lit region, no longer on the hull. */
  readonly buried: number;
}

/** What the step that made a version did. */
export interface StepInfo {
  /** The version's face count. */
  readonly faceCount: number;
  /** The light source (null for version 0). */
  readonly light: number | null;
  /** The lit faces it removed, three indices each. */
  readonly removed: Uint32Array;
  /** The tent faces it added. */
  readonly added: Uint32Array;
  /** The horizon, two indices per edge. */
  readonly horizon: Uint32Array;
  readonly summary: StepSummary | null;
}

/** What to write to a viewer's buffers to show the next version (`HullView.show`). */
export interface HullPatch {
  readonly step: number;
  /** Faces in use: slots `0..faceCount`. */
  readonly faceCount: number;
  /** `faces` is every slot's face; else the new faces of `slots`. */
  readonly full: boolean;
  /** Three indices per face. */
  readonly faces: Uint32Array;
  readonly slots: Uint32Array;
  /** `states` and `keys` cover every point; else the points in `indices`. */
  readonly pointsFull: boolean;
  readonly indices: Uint32Array;
  /** 0 pending, 1 on the hull, 2 discarded, 3 removed. */
  readonly states: Uint8Array;
  /** A key of the face a pending point waits on (0 when not pending). */
  readonly keys: Uint32Array;
  /** Another point set than the version shown before. */
  readonly newPoints: boolean;
  /** The point set shown before with points added or moved (a fork's edit): the buffers stay, `points` are the new positions. */
  readonly edited: boolean;
  /** With `edited`: the indices of the points added or moved, ascending (their states are in `indices`). */
  readonly moved: Uint32Array;
  /** With `newPoints` or `edited`: the shown version's points, xyz (a fork's versions before its own steps are its parent's). */
  readonly points: Float64Array | null;
}

/**
 * A viewer's copy of one shown hull version, moved from version to version by what changed
 * (read off the persistent record: O(change × log n), never a walk over the steps between).
 */
export class HullView {
  constructor();
  show(source: History | Construction, step: number): HullPatch;
  /** Forgets the shown version: the next `show` lays every face out. */
  reset(): void;
  free(): void;
  [Symbol.dispose](): void;
}

/** Sets up a hull build without taking a step. */
export function startHull(points: Float64Array | number[], options?: BuildOptions): Construction;

export interface TerrainMesh {
  readonly version: number;
  /** xyz interleaved (x east, y north, z up). */
  readonly positions: Float64Array;
  /** Three per triangle, counter-clockwise from above. */
  readonly indices: Uint32Array;
  readonly maxError: number;
  readonly rmse: number;
  readonly points: number;
  readonly triangles: number;
}

export interface TerrainLevel {
  readonly points: number;
  readonly triangles: number;
  readonly maxError: number;
  readonly rmse: number;
}

/** Every resolution of a greedy-insertion TIN. */
export class TerrainHistory {
  private constructor();
  readonly length: number;
  /** The Delaunay step: split and flips, or the paper's hull step on the lifted samples. */
  readonly method: TerrainMethod;
  /** What each step inserted: the worst sample, or the circumcenter of its triangle (footnote 6). */
  readonly insert: TerrainInsert;
  /** Steps that inserted a circumcenter. */
  readonly circumcenters: number;
  /** Checks version `k` exactly; throws an Error naming what is wrong. */
  verify(k: number): void;
  readonly levels: TerrainLevel[];
  meshAt(points: number): TerrainMesh;
  meshAtError(e: number): TerrainMesh;
  version(k: number): TerrainMesh;
  /** Version `k` as a file. */
  export(k: number, format: 'obj' | 'stl' | 'ply' | 'glb', options?: { exaggerate?: number; skirt?: boolean; base?: boolean }): Uint8Array;
  free(): void;
  [Symbol.dispose](): void;
}

export type TerrainMethod = 'flip' | 'lift';
export type TerrainInsert = 'sample' | 'circumcenter';

export interface TerrainOptions {
  /** The Delaunay step (default: 'flip', or 'lift' for circumcenters). */
  method?: TerrainMethod;
  /** The point each step inserts (default 'sample'); 'circumcenter' takes method 'lift'. */
  insert?: TerrainInsert;
  maxError?: number;
  maxPoints?: number;
  maxTriangles?: number;
  /** Memory budget in bytes (default: what is left of WebAssembly's 4 GiB). */
  maxBytes?: number;
}

/** The RangeError of a terrain build stopped by its memory budget: the versions that fit. */
export interface TerrainBudgetError extends RangeError {
  /** Always true: how a budget stop is told from other RangeErrors. */
  readonly budget: true;
  terrain: TerrainHistory;
}

/**
 * Greedy insertion on a grid of heights (row-major, NaN for NODATA). Past `maxBytes` (or what is
 * left of WebAssembly's 4 GiB) it throws a {@link TerrainBudgetError} carrying the versions that fit.
 */
export function buildTerrain(heights: Float64Array | number[], width: number, height: number, options?: TerrainOptions): TerrainHistory;

/** Decodes a DEM (ESRI ASCII grid or PNG heightmap / elevation tile). */
export function decodeDem(bytes: Uint8Array | ArrayBuffer, options?: { encoding?: 'gray' | 'terrain-rgb' | 'terrarium' }): {
  width: number;
  height: number;
  cellSize: number;
  heights: Float64Array;
};

/** A terrain build in progress. */
export class TerrainBuild {
  private constructor();
  /** Up to `steps` more insertions; false once complete. Throws a RangeError at the memory budget (then `finish()` gives the versions made). */
  advance(steps: number): boolean;
  readonly level: TerrainLevel;
  finish(): TerrainHistory;
  free(): void;
  [Symbol.dispose](): void;
}

/** Like buildTerrain, but returns the build before its first insertion. */
export function startTerrain(heights: Float64Array | number[], width: number, height: number, options?: TerrainOptions): TerrainBuild;

/** An immutable version of a Delaunay triangulation. */
export class DelaunaySnapshot {
  private constructor();
  readonly stepNumber: number;
  /** Triangles, counter-clockwise, three point indices each. */
  readonly triangles: Uint32Array;
  /** The convex hull, counter-clockwise (collinear hull points included). */
  readonly hull: Uint32Array;
  readonly vertexCount: number;
  readonly triangleCount: number;
  /** The point this version inserted (version 0: the first triangle's third point). */
  readonly inserted: number;
}

export interface DelaunayStats {
  orientTests: number;
  incircleTests: number;
  walkSteps: number;
  facesRemoved: number;
  facesAdded: number;
  duplicates: number;
  buildMs: number;
}

/** A Delaunay triangulation's versions: one per inserted point, with forks. */
export class DelaunayHistory {
  private constructor();
  readonly length: number;
  /** 2 when there is a triangle; 1 all on a line, 0 one distinct point, -1 no point. */
  readonly dimension: number;
  readonly degenerateVertices: Uint32Array;
  /** The input points of this future, xy interleaved. */
  readonly points: Float64Array;
  readonly parent: { step: number } | null;
  readonly memoryBytes: number;
  readonly stats: Readonly<DelaunayStats>;
  /** [point, inserted point] pairs, flat. */
  readonly duplicates: Uint32Array;
  snapshot(step: number): DelaunaySnapshot;
  pending(step: number): Uint32Array;
  /** Exact check of version `step`: true, or throws an Error saying what is wrong. */
  verify(step: number): true;
  /** The budget forks take by default (the build's `maxBytes`). */
  maxBytes: number;
  /** @throws {DelaunayBudgetError} past `maxBytes` (the fork's versions that fit in `history`). */
  fork(
    step: number,
    edit?: { addPoints?: Float64Array | number[]; removePoints?: Uint32Array | number[] },
    options?: { maxBytes?: number },
  ): DelaunayHistory;
  free(): void;
  [Symbol.dispose](): void;
}

/** Thrown by `buildDelaunay` and `DelaunayHistory.fork` at the memory budget: the versions that fit are in `history`. */
export interface DelaunayBudgetError extends RangeError {
  /** Always true: how a budget stop is told from other RangeErrors. */
  readonly budget: true;
  history: DelaunayHistory;
}

/**
 * The Delaunay triangulation of 2D points (xy interleaved), every insertion a version.
 * @throws {DelaunayBudgetError} at the memory budget (`maxBytes`, or WebAssembly's 4 GiB).
 */
export function buildDelaunay(
  points: Float64Array | number[],
  options?: {
    history?: 'full' | 'none' | `every:${number}`;
    onProgress?: (inserted: number, total: number) => void;
    /** The most bytes the build may hold (default: what is left of WebAssembly's 4 GiB). */
    maxBytes?: number;
  },
): DelaunayHistory;

export const POINT_FAMILIES: readonly ['uniform', 'gaussian', 'grid', 'degenerate'];
/** `n` 2D points of a family, xy interleaved; the same bits as `ptri delaunay --dist F -n N`. */
export function delaunayPoints(family: 'uniform' | 'gaussian' | 'grid' | 'degenerate', n: number, seed?: number): Float64Array;

/** Points from the text of a qhull/rbox or `x y z` file (the CLI's reader), xyz interleaved. Errors name the line. */
export function parsePoints(text: string): Float64Array;

/** 2D points from the text of an `x y` file (`ptri delaunay`'s reader), xy interleaved; errors name the line. */
export function parsePoints2(text: string): Float64Array;
export type HullFormatName = 'qhull-i' | 'off' | 'obj' | 'ply' | 'stl';
export const HULL_FORMATS: readonly HullFormatName[];
/** A hull's faces over its points as a file (the CLI's writers). */
export function exportHull(points: Float64Array | number[], faces: Uint32Array | number[], format: HullFormatName): string;

// The hull: the bulldozer's histories, their snapshots and futures, builds in progress, and a
// viewer's copy of a shown version.
import type { WasmBuildOptions, WasmConstruction, WasmEdit, WasmHistory, WasmRecords, WasmSnapshot, WasmStepChange, WasmStepInfo, WasmView } from '../dist/wasm/ptri_wasm.js';
import { type BudgetStop, type DistributionName, type HullFormatName, type JobOptions, Handle, budgetError, checkBytes, checkCount, checkStep, fieldsOf, checkWord, floats, indexArray, jobOptions, jobs, kind, live, named, needInit, nextTask, notAborted, onlyKeys, parallelThreads, settle, take, wasm, withBudget } from './core.js';

/** Point states in `Snapshot.states`. */
export const PointState = Object.freeze({ PENDING: 0, ON_HULL: 1, DISCARDED: 2, REMOVED: 3 } as const);

/** `n` points of a distribution, xyz interleaved; bit-for-bit the points `ptri points` prints. */
export function points(dist: DistributionName, n: number, seed = 1): Float64Array {
  needInit();
  checkWord(dist, 'dist', 'a distribution');
  checkCount(n, 'n');
  if (n > 0xffffffff) throw new RangeError(`n must be at most 2^32 - 1, got ${n}`);
  return wasm.points(dist, n, seed);
}

/** What the step that made a version did. */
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
  /** Its step number. */
  readonly stepNumber: number;
  readonly faceCount: number;
  readonly vertexCount: number;
  /** 3 for a polytope; 2, 1, 0 or -1 for a lower-dimensional result. */
  readonly dimension: number;
  /** Triangles (input point indices, counter-clockwise from outside), three per face. */
  readonly indices: Uint32Array;
  /** Per input point: PointState.PENDING, ON_HULL, DISCARDED or REMOVED. */
  readonly states: Uint8Array;
  /** The faces the pending points wait on, in index order (three indices each). */
  readonly pendingFaces: Uint32Array;
  /** What the step that made it did. */
  readonly step: StepRecord;
  /** @internal made by `History.snapshot` */
  constructor(inner: WasmSnapshot) {
    this.stepNumber = inner.step;
    this.faceCount = inner.faceCount;
    this.vertexCount = inner.vertexCount;
    this.dimension = inner.dimension;
    this.indices = inner.indices();
    this.states = inner.states();
    this.pendingFaces = inner.pendingFaces();
    this.step = stepRecord(inner.change());
    inner.free();
    Object.freeze(this);
  }
}

/** A fork's edit of the pending points. */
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

/** An edit as the core takes it (checked there: lengths, coordinates, the seed); free it after use. */
function wasmEdit(edit: unknown): WasmEdit {
  onlyKeys(edit, ['addPoints', 'removePoints', 'movePoints', 'reseed'], 'fork edit');
  const e = edit as Edit;
  const add = e.addPoints === undefined ? new Float64Array(0) : floats(e.addPoints, 'addPoints');
  const remove = indexArray(e.removePoints, 'removePoints');
  const mi = indexArray(e.movePoints?.indices, 'movePoints.indices');
  const mp = e.movePoints?.positions === undefined ? new Float64Array(0) : floats(e.movePoints.positions, 'movePoints.positions');
  return new wasm.WasmEdit(add, remove, mi, mp, e.reseed);
}

/** `use` with the wasm edit of `edit`, freed after. */
function withEdit<T>(edit: unknown, use: (e: WasmEdit) => T): T {
  const e = wasmEdit(edit);
  try {
    return use(e);
  } finally {
    e.free();
  }
}

/** The counters of a hull build. */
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

const HULL_STATS = [
  'steps', 'planeSideTests', 'flops', 'dictOps', 'keyComparisons', 'facesVisited', 'pointsDiscarded', 'pointMoves', 'facesCreated', 'buildMs',
] as const satisfies readonly (keyof HullStats)[];

/** Faces added and removed between two versions. */
export interface Diff {
  readonly added: Uint32Array;
  readonly removed: Uint32Array;
}

/** One step's change: its light source and the faces it removed and added. */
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
export interface StepInfo extends StepRecord {
  /** The version's face count. */
  readonly faceCount: number;
  /** Lit faces, horizon edges, tent faces, points reassigned, discarded, vertices buried (null for version 0). */
  readonly summary: StepSummary | null;
}

/** A wasm step change as a StepRecord (the change freed). */
function stepRecord(c: WasmStepChange): StepRecord {
  return named(c, (c) => ({ light: c.light ?? null, removed: c.removed(), added: c.added(), horizon: c.horizon() }));
}

/** The core's records as step changes, by their named columns. */
function records(r: WasmRecords): Records {
  const [lights, re, removed, ae, added] = [r.lights(), r.removedEnds(), r.removed(), r.addedEnds(), r.added()];
  const steps: StepChange[] = [];
  for (let i = 0; i < lights.length; i++) {
    const [r0, a0] = i === 0 ? [0, 0] : [re[i - 1], ae[i - 1]];
    steps.push({ light: lights[i], removed: removed.slice(3 * r0, 3 * re[i]), added: added.slice(3 * a0, 3 * ae[i]) });
  }
  const first = r.first;
  r.free();
  return { first, steps };
}

/** A wasm step info as { faceCount, light, removed, added, horizon, summary }. */
function stepInfo(w: WasmStepInfo): StepInfo {
  const m = w.summary();
  const summary = m
    ? named(m, (m) => ({ lit: m.lit, horizon: m.horizon, tent: m.tent, reassigned: m.reassigned, discarded: m.discarded, buried: m.buried }))
    : null;
  const r = Object.freeze({ faceCount: w.faceCount, ...stepRecord(w.change()), summary });
  w.free();
  return r;
}

/** Where a future was forked from (null for a first build). */
function parentOf(inner: WasmHistory | WasmConstruction): { id: number; step: number } | null {
  const [id, step] = [inner.parentId, inner.parentStep];
  return id === undefined || step === undefined ? null : { id, step };
}

/**
 * What a hull future and its construction both know from the core: where it was forked from,
 * what the fork changed, and its input points.
 */
class Future extends Handle {
  /** { id, step } of the future this was forked from, or null. */
  get parent(): { id: number; step: number } | null {
    return parentOf(live<WasmHistory | WasmConstruction>(this));
  }
  /** A one-line description of the fork's edit ("root" for a first build). */
  get editSummary(): string {
    return live<WasmHistory | WasmConstruction>(this).editSummary();
  }
  /** The input points of this future, xyz interleaved. */
  get points(): Float64Array {
    return live<WasmHistory | WasmConstruction>(this).pointCoords();
  }
}

/** A hull's versions: time travel, futures, unions. Free it with `free()` (or `using`). */
export class History extends Future {
  #length: number;
  /** @internal made by `buildHull`, `fork`, `union` and `Construction.finish` */
  constructor(inner: WasmHistory) {
    super(inner, 'this History has been freed');
    this.#length = inner.length;
  }
  /** Number of versions (steps + 1). */
  get length(): number {
    live(this);
    return this.#length;
  }
  /** 3 for a polytope; 2 polygon, 1 segment, 0 point, -1 empty input. */
  get dimension(): number {
    return live<WasmHistory>(this).dimension;
  }
  /** Stable id of this future. */
  get id(): number {
    return live<WasmHistory>(this).id;
  }
  /** The seed of this future's random choices (a fork's is derived from its parent's, or its reseed). */
  get seed(): number {
    return live<WasmHistory>(this).seed;
  }
  /** The lower-dimensional hull's vertex indices (empty for a polytope). */
  get degenerateVertices(): Uint32Array {
    return live<WasmHistory>(this).degenerateVertices();
  }
  /** Bytes of WebAssembly memory this history's build holds (shared versions counted once, with the parent). */
  get memoryBytes(): number {
    return live<WasmHistory>(this).memoryBytes;
  }
  /** Counters of the build. */
  get stats(): HullStats {
    return fieldsOf(live<WasmHistory>(this).stats(), HULL_STATS);
  }
  /** Version `step`. */
  snapshot(step: number): Snapshot {
    const inner = live<WasmHistory>(this);
    checkStep(step, this.#length);
    return new Snapshot(inner.snapshot(step));
  }
  /**
   * Checks version `step` exactly (Rust's verifier: closed oriented manifold, convex, every point
   * inside or pending above its face, vertices extreme). True, or throws an Error saying what is wrong.
   */
  verify(step: number): true {
    const inner = live<WasmHistory>(this);
    checkStep(step, this.#length);
    inner.verify(step);
    return true;
  }
  /** Faces added and removed going from version `a` to version `b`. */
  diff(a: number, b: number): Diff {
    const inner = live<WasmHistory>(this);
    checkStep(a, this.#length, 'a');
    checkStep(b, this.#length, 'b');
    return named(inner.diff(a, b), (d) => ({ added: d.added(), removed: d.removed() }));
  }
  /**
   * A new future from version `step`, with an edit of the pending points:
   * { addPoints, removePoints, movePoints: { indices, positions }, reseed }. This history is unchanged.
   * @throws {BudgetError} at the memory budget (the fork's steps that fit in `history`).
   */
  fork(step: number, edit: Edit = {}, options: ForkOptions = {}): History {
    const inner = live<WasmHistory>(this);
    checkStep(step, this.#length);
    const threads = forkThreads(options, 1);
    return withEdit(edit, (e) => hullWithBudget(inner.fork(step, e, threads)));
  }
  /**
   * Like `fork`, but asynchronous: on the threaded build (after `initThreads`) the future is built
   * on a pool thread, its store on another (`threads` defaults to 2 there), and this thread goes
   * on until the promise settles; the future is the one `fork` gives. `signal` stops it and
   * `onProgress(considered, points)` follows it (`JobOptions`). On the single-threaded build it
   * is built on this thread before the call returns (a signal aborted by then rejects it). This
   * history may be freed meanwhile.
   */
  async forkParallel(step: number, edit: Edit = {}, options: ForkOptions & JobOptions = {}): Promise<History> {
    const inner = live<WasmHistory>(this);
    checkStep(step, this.#length);
    const j = jobs();
    const { rest, signal, onProgress } = jobOptions(options);
    const threads = forkThreads(rest, j ? parallelThreads() : 1);
    notAborted(signal);
    // here at once (this history may be freed once this returns)
    if (!j) return withEdit(edit, (e) => hullWithBudget(inner.fork(step, e, threads)));
    const job = withEdit(edit, (e) => j.wasmHullForkJob(inner, step, e, threads));
    return settle(job, (k) => hullWithBudget(k.takeHull() as WasmHistory), onProgress, signal);
  }
  /**
   * Every version of this history (and of the futures it was forked from) as a history file:
   * `loadHistory(bytes)` gives it back in another page, another process or natively (`ptri open`),
   * running no step. The file holds the input points exactly (doubles) and the store's arenas.
   * @throws {Error} for a lower-dimensional result (no history to save).
   */
  save(): Uint8Array {
    return live<WasmHistory>(this).save();
  }
  /**
   * This history as a compact history file: the input points exactly, the build's options and one
   * bit per plane-side test (~50 bytes a version, where `save()` takes ~1.4 KB). `loadHistory(bytes)`
   * reads it by replaying the build's dictionary work on those bits — the same history, version for
   * version, with no predicate evaluated, in about the time of the build's store work rather than
   * the time of reading. Saving runs the build's tests once more.
   * @throws {Error} for a lower-dimensional result, a future (forked from another history: save it
   * with `save()`), or a build whose light source is the furthest point.
   */
  saveCompact(): Uint8Array {
    return live<WasmHistory>(this).saveCompact();
  }
  /** The hull of the union of version `step` of this history and version `otherStep` of `other`. */
  union(step: number, other: History, otherStep: number = other.length - 1): History {
    const inner = live<WasmHistory>(this);
    if (!(other instanceof History)) throw new TypeError('union: other must be a History');
    const theirs = live<WasmHistory>(other);
    checkStep(step, this.#length);
    checkStep(otherStep, other.length, 'otherStep');
    return hullWithBudget(inner.union(step, theirs, otherStep));
  }
  /** Like fork, but returns the future's Construction before its first step. */
  forkStart(step: number, edit: Edit = {}, options: ForkOptions = {}): Construction {
    const inner = live<WasmHistory>(this);
    checkStep(step, this.#length);
    const threads = forkThreads(options, 1);
    return withEdit(edit, (e) => new Construction(inner.forkStart(step, e, threads)));
  }
  /** What step `step` did (version 0: light null, no faces, summary null). */
  stepInfo(step: number): StepInfo {
    const inner = live<WasmHistory>(this);
    checkStep(step, this.#length);
    return stepInfo(inner.stepInfo(step));
  }
  /** Steps `from..=to` as records (see `Construction.takeRecords`). */
  records(from: number, to: number): Records {
    const inner = live<WasmHistory>(this);
    checkStep(from, this.#length, 'from');
    checkStep(to, this.#length, 'to');
    return records(inner.records(from, to));
  }
  /** Cumulative { planeSideTests, keyComparisons, dictOps } after each of this future's own steps. */
  get stepCounters(): { planeSideTests: Float64Array; keyComparisons: Float64Array; dictOps: Float64Array } {
    const c = live<WasmHistory>(this).stepCounters();
    const out = { planeSideTests: c.planeSideTests(), keyComparisons: c.keyComparisons(), dictOps: c.dictOps() };
    c.free();
    return out;
  }
}

/** A build in progress: advance it a few steps at a time, take the new steps' records, finish it. */
export class Construction extends Future {
  /** @internal made by `startHull` and `History.forkStart` */
  constructor(inner: WasmConstruction) {
    super(inner, 'this Construction has been finished or freed');
  }
  /**
   * Takes up to `steps` more steps; returns how many it took. At the memory budget (`maxBytes`, or
   * what is left of WebAssembly's 4 GiB) it throws a RangeError and takes no more steps: the
   * construction stays as it was, and `finishHere()` gives the history of the steps taken.
   */
  advance(steps: number): number {
    checkCount(steps, 'steps');
    const inner = live<WasmConstruction>(this);
    try {
      return inner.advance(steps);
    } catch (e) {
      throw budgetError(e);
    }
  }
  /** The History of the steps taken so far, without taking more (e.g. after a budget error). */
  finishHere(): History {
    return this.#end((inner) => inner.finishHere());
  }
  get done(): boolean {
    return live<WasmConstruction>(this).done;
  }
  /** Versions made so far. */
  get length(): number {
    return live<WasmConstruction>(this).length;
  }
  get pendingCount(): number {
    return live<WasmConstruction>(this).pendingCount;
  }
  /** Faces of the version it started from (the first tetrahedron, or the fork step's version). */
  get baseFaces(): Uint32Array {
    return live<WasmConstruction>(this).baseFaces();
  }
  /** The steps made since the last call: { first, steps: [{ light, removed, added }] }. */
  takeRecords(): Records {
    return records(live<WasmConstruction>(this).takeRecords());
  }
  /** What step `step` of the build so far did (`step < length`). */
  stepInfo(step: number): StepInfo {
    const inner = live<WasmConstruction>(this);
    checkStep(step, inner.length);
    return stepInfo(inner.stepInfo(step));
  }
  /** Runs to the end and returns the History. */
  finish(): History {
    return this.#end((inner) => inner.finish());
  }
  /** The History `end` makes of the wasm construction, which is then freed. */
  #end(end: (inner: WasmConstruction) => WasmHistory): History {
    const inner = take<WasmConstruction>(this);
    const h = new History(end(inner));
    inner.free();
    return h;
  }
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
 * A viewer's copy of one shown hull version: `show(source, step)` (a History or a Construction)
 * returns the patch that turns the buffers of the version shown before into this one's, from what
 * changed between the two (read off the persistent record: O(change × log n), never a walk over
 * the steps between).
 */
export class HullView extends Handle {
  constructor() {
    needInit();
    super(new wasm.WasmView(), 'this HullView has been freed');
  }
  show(source: History | Construction, step: number): HullPatch {
    const inner = live<WasmView>(this);
    if (!(source instanceof History || source instanceof Construction)) throw new TypeError('show: source must be a History or a Construction');
    if (!Number.isInteger(step) || step < 0) throw new TypeError(`step must be a non-negative integer, got ${step}`);
    checkStep(step, source.length);
    const p = source instanceof History ? inner.showHistory(live<WasmHistory>(source), step) : inner.showConstruction(live<WasmConstruction>(source), step);
    return named(p, (p) => ({
      step: p.step,
      faceCount: p.faceCount,
      full: p.full,
      faces: p.faces(),
      slots: p.slots(),
      pointsFull: p.pointsFull,
      indices: p.indices(),
      states: p.states(),
      keys: p.keys(),
      newPoints: p.newPoints,
      edited: p.edited,
      moved: p.moved(),
      points: p.newPoints || p.edited ? p.positions() : null,
    }));
  }
  /** Forgets the shown version: the next `show` lays every face out. */
  reset(): void {
    live<WasmView>(this).reset();
  }
}

/** How to build a hull. */
export interface BuildOptions {
  seed?: number;
  /** 'full' (every version), 'none' (records only) or 'every:K'. */
  history?: 'full' | 'none' | `every:${number}`;
  /**
   * The light source of each step: 'random' (a random point of a random face: the paper's rule,
   * the default), 'furthest' (that face's point furthest above it: qhull's rule, fewer tests) or
   * 'priority' (the pending point of lowest priority, a hash of the seed and its index: an order
   * that does not depend on the state).
   */
  light?: 'random' | 'furthest' | 'priority';
  /**
   * The most bytes the build may hold (default: no limit beyond what is left of WebAssembly's
   * 4 GiB). Past it the build stops with a `BudgetError`, a RangeError carrying the history of the
   * steps that fit.
   */
  maxBytes?: number;
  /**
   * Threads of the build (an integer from 1 to 64; default 1). 2 or more: each step is planned on
   * this thread and made on the persistent store by a thread of the pool `initThreads` set up
   * (the threaded build); the versions are the one-thread build's, word for word. On the
   * single-threaded build, or with no pool, the build runs on one thread (`threadCount()` says
   * which).
   */
  threads?: number;
}

/** How to build a fork. */
export interface ForkOptions {
  /** Threads of the fork's build (an integer from 1 to 64), as `BuildOptions.threads`. */
  threads?: number;
}

function forkThreads(options: unknown, byDefault: number): number {
  onlyKeys(options, ['threads'], 'fork options');
  const { threads = byDefault } = options as ForkOptions;
  if (typeof threads !== 'number') throw new TypeError(`threads must be a number, got ${typeof threads}`);
  return threads;
}

/** Thrown by `buildHull` (and forks, unions) at the memory budget: the steps that fit are in `history`. */
export type BudgetError = BudgetStop<'history', History>;

function hullWithBudget(inner: WasmHistory): History {
  return withBudget(inner, (i) => new History(i), 'history');
}

/**
 * A hull build's input, checked (the JavaScript types here, the words and numbers once, in the
 * core: its TypeError or RangeError comes back), handed to `build` with the options freed after.
 */
function withHullInput<T>(pts: unknown, options: unknown, defaultThreads: number, build: (xyz: Float64Array, o: WasmBuildOptions) => T): T {
  needInit();
  const xyz = floats(pts, 'points');
  onlyKeys(options, ['seed', 'history', 'light', 'maxBytes', 'threads'], 'hull options');
  const { seed = 1, history = 'full', light = 'random', maxBytes = Infinity, threads = defaultThreads } = options as BuildOptions;
  checkWord(history, 'history', "'full', 'none' or 'every:K'");
  checkWord(light, 'light', "'random', 'furthest' or 'priority'");
  checkBytes(maxBytes);
  if (typeof threads !== 'number') throw new TypeError(`threads must be a number, got ${typeof threads}`);
  const o = new wasm.WasmBuildOptions(seed, history, light, maxBytes, threads);
  try {
    return build(xyz, o);
  } finally {
    o.free();
  }
}

/**
 * Builds the convex hull of `pts` (Float64Array, xyz interleaved) with the bulldozer algorithm.
 * Options: { seed = 1, history = 'full' | 'none' | 'every:K', light = 'random' | 'furthest' | 'priority',
 * maxBytes = Infinity, threads = 1 }. A build that would hold more than `maxBytes` (or than what is left of
 * WebAssembly's 4 GiB) stops with a RangeError saying how far it got; its `history` property is
 * the History of the steps that fit. The module and every other history stay usable.
 * @throws {BudgetError} at the memory budget.
 */
export function buildHull(pts: Float64Array | number[], options: BuildOptions = {}): History {
  return hullWithBudget(withHullInput(pts, options, 1, wasm.wasmBuildHull));
}

/**
 * Like `buildHull`, but asynchronous: on the threaded build (after `initThreads`) the build runs
 * on a thread of the pool, its store on another (`threads` defaults to 2 there), and this thread
 * stays free until the promise settles: a page's worker answers its messages, a server its
 * requests. The history is the one `buildHull` gives, version for version. `signal` stops the
 * build (the promise rejects with its reason, what was built is freed) and `onProgress(considered,
 * points)` follows it, every 256 steps (`JobOptions`). On the single-threaded build it
 * runs on this thread, after the current task (a signal aborted by then rejects it; once started
 * it runs to its end). Bad arguments reject at once, with buildHull's errors; at the budget it
 * rejects with the `BudgetError`.
 */
export async function buildHullParallel(pts: Float64Array | number[], options: BuildOptions & JobOptions = {}): Promise<History> {
  const j = jobs();
  const { rest, signal, onProgress } = jobOptions(options);
  if (!j) {
    // the checks at once, the build (of the points as they are now) after the current task
    const xyz = withHullInput(pts, rest, 1, (xyz) => xyz.slice());
    await nextTask(signal);
    const h = buildHull(xyz, rest);
    onProgress?.(xyz.length / 3, xyz.length / 3);
    return h;
  }
  const job = withHullInput(pts, rest, parallelThreads(), (xyz, o) => {
    notAborted(signal); // the arguments' errors first, then the signal's
    return j.wasmHullJob(xyz, o);
  });
  return settle(job, (k) => hullWithBudget(k.takeHull() as WasmHistory), onProgress, signal);
}

/**
 * Reads a history file (`History.save()`, `ptri hull --save F`): every version as it was saved,
 * O(1) to reach, its forks and unions as on the built one. Nothing is recomputed. A compact file
 * (`History.saveCompact()`, `ptri hull --save F --compact`) is replayed: the build's store work on
 * its recorded signs, no predicate.
 * @throws {TypeError} if `bytes` is not a Uint8Array or ArrayBuffer.
 * @throws {Error} naming what is wrong with the file (truncated, not a history file, another
 * format version or kind, damaged bytes); no history is changed.
 */
export function loadHistory(bytes: Uint8Array | ArrayBuffer): History {
  needInit();
  const b = bytes instanceof ArrayBuffer ? new Uint8Array(bytes) : bytes;
  if (!(b instanceof Uint8Array)) throw new TypeError(`loadHistory: bytes must be a Uint8Array or ArrayBuffer, not ${kind(bytes)}`);
  return new History(wasm.wasmLoadHistory(b));
}

/**
 * Several histories of one family (a root and the futures forked from it) as one history file:
 * what they share is written once. `loadHistories(bytes)` gives them back in this order.
 * @throws {TypeError} unless `histories` is an array of History objects.
 */
export function saveHistories(histories: readonly History[]): Uint8Array {
  needInit();
  if (!Array.isArray(histories) || !histories.every((h) => h instanceof History)) {
    throw new TypeError('saveHistories: histories must be an array of History objects');
  }
  const set = new wasm.WasmSaveSet();
  try {
    for (const h of histories) set.add(live<WasmHistory>(h));
    return set.save();
  } finally {
    set.free();
  }
}

/**
 * Every history of a file written by `saveHistories` (or `History.save`), in its order; each one's
 * `parent` names the loaded future it was forked from by id.
 * @throws As `loadHistory`.
 */
export function loadHistories(bytes: Uint8Array | ArrayBuffer): History[] {
  needInit();
  const b = bytes instanceof ArrayBuffer ? new Uint8Array(bytes) : bytes;
  if (!(b instanceof Uint8Array)) throw new TypeError(`loadHistories: bytes must be a Uint8Array or ArrayBuffer, not ${kind(bytes)}`);
  const all = wasm.wasmLoadHistories(b);
  try {
    const out: History[] = [];
    for (let i = 0; i < all.count; i++) out.push(new History(all.take(i)));
    return out;
  } finally {
    all.free();
  }
}

/** Sets up a hull build without taking a step: advance it yourself (e.g. in a worker, streaming steps). */
export function startHull(pts: Float64Array | number[], options: BuildOptions = {}): Construction {
  return new Construction(withHullInput(pts, options, 1, wasm.wasmStartHull));
}

/** The hull of the union of two versions' point sets, as a new history built from `a`'s version `stepA`. */
export function union(a: History, stepA: number, b: History, stepB: number): History {
  return a.union(stepA, b, stepB);
}

/** Points from the text of a qhull/rbox or `x y z` file (the CLI's reader), xyz interleaved. Errors name the line. */
export function parsePoints(text: string): Float64Array {
  needInit();
  if (typeof text !== 'string') throw new TypeError('parsePoints: text must be a string');
  return wasm.parsePoints(text);
}

/** A hull's faces over its points as a `qhull-i`, `off`, `obj`, `ply` or `stl` file (the CLI's writers). */
export function exportHull(pts: Float64Array | number[], faces: Uint32Array | number[], format: HullFormatName): string {
  needInit();
  checkWord(format, 'format', 'a hull format');
  return wasm.exportHull(floats(pts, 'points'), indexArray(faces, 'faces'), format);
}

// The persistent Delaunay triangulation: every insertion a version, forks, the exact check.
import type { WasmDelaunay, WasmDelaunaySnapshot } from '../dist/wasm/ptri_wasm.js';
import { type BudgetStop, type PointFamily, Handle, checkBytes, checkCount, checkStep, checkWord, fieldsOf, floats, indexArray, jobOptions, jobs, kind, live, needInit, nextTask, notAborted, onlyKeys, parallelThreads, settle, wasm, withBudget } from './core.js';

/** An immutable version of a Delaunay triangulation. */
export class DelaunaySnapshot {
  readonly stepNumber: number;
  /** Triangles, counter-clockwise, three point indices each. */
  readonly triangles: Uint32Array;
  /** The convex hull, counter-clockwise (collinear hull points included). */
  readonly hull: Uint32Array;
  readonly vertexCount: number;
  readonly triangleCount: number;
  /** The point this version inserted (version 0: the first triangle's third point). */
  readonly inserted: number;
  /** @internal made by `DelaunayHistory.snapshot` */
  constructor(inner: WasmDelaunaySnapshot) {
    this.stepNumber = inner.step;
    this.triangles = inner.triangles();
    this.hull = inner.hull();
    this.vertexCount = inner.vertexCount;
    this.triangleCount = this.triangles.length / 3;
    this.inserted = inner.inserted;
    inner.free();
    Object.freeze(this);
  }
}

/** The counters of a Delaunay build. */
export interface DelaunayStats {
  readonly orientTests: number;
  readonly incircleTests: number;
  readonly walkSteps: number;
  readonly facesRemoved: number;
  readonly facesAdded: number;
  readonly duplicates: number;
  readonly buildMs: number;
}

const DELAUNAY_STATS = [
  'orientTests', 'incircleTests', 'walkSteps', 'facesRemoved', 'facesAdded', 'duplicates', 'buildMs',
] as const satisfies readonly (keyof DelaunayStats)[];

/** A Delaunay fork's edit: points added (xy interleaved) and pending points removed. */
export interface DelaunayEdit {
  addPoints?: Float64Array | number[];
  removePoints?: Uint32Array | number[];
}

/** Thrown by `buildDelaunay` and `DelaunayHistory.fork` at the memory budget: the versions that fit are in `history`. */
export type DelaunayBudgetError = BudgetStop<'history', DelaunayHistory>;

/** A Delaunay triangulation's versions: one per inserted point, with forks. Free it with `free()` (or `using`). */
export class DelaunayHistory extends Handle {
  #length: number;
  /** The budget forks take by default (the build's `maxBytes`). */
  maxBytes = Infinity;
  /** @internal made by `buildDelaunay` and `fork` */
  constructor(inner: WasmDelaunay) {
    super(inner, 'this DelaunayHistory has been freed');
    this.#length = inner.length;
  }
  /** Number of versions (the first triangle, then one per inserted point). */
  get length(): number {
    live(this);
    return this.#length;
  }
  /** 2 when there is a triangle; 1 all on a line, 0 one distinct point, -1 no point. */
  get dimension(): number {
    return live<WasmDelaunay>(this).dimension;
  }
  /** A degenerate set's distinct points in order along their line (empty when planar). */
  get degenerateVertices(): Uint32Array {
    return live<WasmDelaunay>(this).degenerateVertices();
  }
  /** The input points of this future, xy interleaved. */
  get points(): Float64Array {
    return live<WasmDelaunay>(this).pointCoords();
  }
  /** { step } this future was forked from, or null. */
  get parent(): { step: number } | null {
    const step = live<WasmDelaunay>(this).parentStep;
    return step === undefined ? null : { step };
  }
  /** Bytes of WebAssembly memory this history's build holds (shared versions counted with the parent). */
  get memoryBytes(): number {
    return live<WasmDelaunay>(this).memoryBytes;
  }
  /** Counters of the build. */
  get stats(): DelaunayStats {
    return fieldsOf(live<WasmDelaunay>(this).stats(), DELAUNAY_STATS);
  }
  /** Points skipped as equal to an inserted point: [point, inserted point] pairs, flat. */
  get duplicates(): Uint32Array {
    return live<WasmDelaunay>(this).duplicates();
  }
  #planar(): WasmDelaunay {
    const inner = live<WasmDelaunay>(this);
    if (inner.dimension !== 2) throw new Error('ptri: this point set has no triangle (all on a line, or fewer than three)');
    return inner;
  }
  /** Version `step`. */
  snapshot(step: number): DelaunaySnapshot {
    const inner = this.#planar();
    checkStep(step, this.#length);
    return new DelaunaySnapshot(inner.snapshot(step));
  }
  /** The points not yet inserted in version `step`, in insertion order. */
  pending(step: number): Uint32Array {
    const inner = this.#planar();
    checkStep(step, this.#length);
    return inner.pending(step);
  }
  /**
   * Checks version `step` exactly (counter-clockwise triangles, one convex boundary, every point
   * inserted by then a vertex, every edge locally Delaunay). True, or throws an Error saying what is wrong.
   */
  verify(step: number): true {
    const inner = this.#planar();
    checkStep(step, this.#length);
    inner.verify(step);
    return true;
  }
  /**
   * Every version (with the futures it was forked from) as a history file: `loadDelaunay(bytes)`
   * gives it back here, in another process or natively (`ptri open`).
   * @throws {Error} for a set with no triangle.
   */
  save(): Uint8Array {
    return live<WasmDelaunay>(this).save();
  }
  /**
   * A new future from version `step`: { addPoints (xy interleaved), removePoints (pending indices) }.
   * The added points go in after the pending ones. This history is unchanged. Options:
   * { maxBytes } for the fork's own versions (default: the budget this history was built with);
   * past it, a RangeError whose `history` is the fork's versions that fit.
   * @throws {DelaunayBudgetError} past `maxBytes`.
   */
  fork(step: number, edit: DelaunayEdit = {}, options: { maxBytes?: number } = {}): DelaunayHistory {
    const { inner, add, remove, maxBytes } = this.#forkArgs(step, edit, options);
    return delaunayWithBudget(inner.fork(step, add, remove, maxBytes), maxBytes);
  }
  /**
   * Like `fork`, but asynchronous: on the threaded build (after `initThreads`) the future is built
   * on a pool thread while this thread goes on; the future is the one `fork` gives. `signal`
   * rejects the promise at once with its reason (the future's build runs to its end on the pool
   * and is then freed: a Delaunay fork has no looks between its insertions). On the
   * single-threaded build it is built on this thread before the call returns. This history may be
   * freed meanwhile.
   */
  async forkParallel(step: number, edit: DelaunayEdit = {}, options: { maxBytes?: number; signal?: AbortSignal } = {}): Promise<DelaunayHistory> {
    const { rest, signal } = jobOptions(options);
    if ((options as { onProgress?: unknown } | null)?.onProgress !== undefined) throw new TypeError('Delaunay fork options: onProgress is not one of its options (maxBytes, signal)');
    const { inner, add, remove, maxBytes } = this.#forkArgs(step, edit, rest);
    notAborted(signal);
    const j = jobs();
    // here at once (this history may be freed once this returns)
    if (!j) return delaunayWithBudget(inner.fork(step, add, remove, maxBytes), maxBytes);
    return settle(j.wasmDelaunayForkJob(inner, step, add, remove, maxBytes), (k) => delaunayWithBudget(k.takeDelaunay() as WasmDelaunay, maxBytes), undefined, signal);
  }
  #forkArgs(step: number, edit: DelaunayEdit, options: { maxBytes?: number }) {
    const inner = this.#planar();
    checkStep(step, this.#length);
    onlyKeys(edit, ['addPoints', 'removePoints'], 'Delaunay fork edit');
    onlyKeys(options, ['maxBytes'], 'Delaunay fork options');
    const { maxBytes = this.maxBytes } = options;
    checkBytes(maxBytes);
    const add = edit.addPoints === undefined ? new Float64Array(0) : floats(edit.addPoints, 'addPoints');
    if (add.length % 2 !== 0) throw new RangeError(`addPoints has ${add.length} numbers; xy pairs need an even count`);
    return { inner, add, remove: indexArray(edit.removePoints, 'removePoints'), maxBytes };
  }
}

/** How to build a Delaunay history. */
export interface DelaunayOptions {
  history?: 'full' | 'none' | `every:${number}`;
  /** Called every few thousand insertions while it builds (for a worker that reports how far it got). */
  onProgress?: (inserted: number, total: number) => void;
  /** The most bytes the build may hold (default: what is left of WebAssembly's 4 GiB). */
  maxBytes?: number;
  /**
   * Threads of the build (an integer from 1 to 64; default 1). 2 or more: each insertion is
   * planned on this thread and made on the persistent store by a thread of the pool `initThreads`
   * set up (the threaded build); the versions are the one-thread build's, word for word. On the
   * single-threaded build, or with no pool, it runs on one thread (`threadCount()` says which).
   */
  threads?: number;
}

/**
 * The Delaunay triangulation of 2D points (Float64Array, xy interleaved), every insertion a
 * version: the lower hull of the points lifted to a paraboloid, exact for every double.
 * Options: { history = 'full' | 'none' | 'every:K', onProgress(inserted, total), maxBytes =
 * Infinity, threads = 1 }. A build that would hold more than `maxBytes` (or than what is left of WebAssembly's
 * 4 GiB) stops with a RangeError whose `history` is the versions that fit (the points not yet
 * inserted are pending in its last version); the module and every other history stay usable.
 * @throws {DelaunayBudgetError} at the memory budget.
 */
export function buildDelaunay(pts: Float64Array | number[], options: DelaunayOptions = {}): DelaunayHistory {
  const { xy, history, onProgress, maxBytes, threads } = delaunayArgs(pts, options, 1);
  return delaunayWithBudget(wasm.wasmBuildDelaunay(xy, history, onProgress, maxBytes, threads), maxBytes);
}

/** A Delaunay build's arguments, checked (`threads` by default `threads`). */
function delaunayArgs(pts: unknown, options: unknown, defaultThreads: number) {
  needInit();
  const xy = floats(pts, 'points');
  if (xy.length % 2 !== 0) throw new RangeError(`points has ${xy.length} numbers; xy pairs need an even count`);
  onlyKeys(options, ['history', 'onProgress', 'maxBytes', 'threads'], 'Delaunay options');
  const { history = 'full', onProgress, maxBytes = Infinity, threads = defaultThreads } = options as DelaunayOptions;
  checkWord(history, 'history', "'full', 'none' or 'every:K'");
  if (onProgress !== undefined && typeof onProgress !== 'function') throw new TypeError(`onProgress must be a function (inserted, total), got ${typeof onProgress}`);
  checkBytes(maxBytes);
  if (typeof threads !== 'number') throw new TypeError(`threads must be a number, got ${typeof threads}`);
  return { xy, history, onProgress, maxBytes, threads };
}

/**
 * Like `buildDelaunay`, but asynchronous: on the threaded build (after `initThreads`) the
 * insertions are planned on a thread of the pool and made on the store by another (`threads`
 * defaults to 2 there), and this thread stays free until the promise settles; `onProgress` is
 * called here as the build moves. The history is the one `buildDelaunay` gives, version for
 * version. On the single-threaded build it runs on this thread, after the current task. Bad
 * arguments reject at once, with buildDelaunay's errors; at the budget it rejects with the
 * `DelaunayBudgetError`.
 */
export async function buildDelaunayParallel(pts: Float64Array | number[], options: DelaunayOptions & { signal?: AbortSignal } = {}): Promise<DelaunayHistory> {
  const j = jobs();
  const { rest, signal, onProgress: progress } = jobOptions(options);
  const args = progress === undefined ? rest : { ...rest, onProgress: progress };
  const { xy, history, onProgress, maxBytes, threads } = delaunayArgs(pts, args, j ? parallelThreads() : 1);
  notAborted(signal);
  if (!j) {
    const now = xy.slice(); // the points as they are now
    await nextTask(signal);
    return delaunayWithBudget(wasm.wasmBuildDelaunay(now, history, onProgress, maxBytes, threads), maxBytes);
  }
  return settle(j.wasmDelaunayJob(xy, history, maxBytes, threads), (job) => delaunayWithBudget(job.takeDelaunay() as WasmDelaunay, maxBytes), onProgress, signal);
}

/**
 * Reads a Delaunay history file (`DelaunayHistory.save()`, `ptri delaunay --save F`): every
 * version as it was saved, nothing rebuilt.
 * @throws {TypeError} if `bytes` is not a Uint8Array or ArrayBuffer.
 * @throws {Error} naming what is wrong with the file.
 */
export function loadDelaunay(bytes: Uint8Array | ArrayBuffer): DelaunayHistory {
  needInit();
  const b = bytes instanceof ArrayBuffer ? new Uint8Array(bytes) : bytes;
  if (!(b instanceof Uint8Array)) throw new TypeError(`loadDelaunay: bytes must be a Uint8Array or ArrayBuffer, not ${kind(b)}`);
  return new DelaunayHistory(wasm.wasmLoadDelaunay(b));
}

/** A Delaunay history that remembers its budget (for its forks), or the RangeError of a stopped build. */
function delaunayWithBudget(inner: WasmDelaunay, maxBytes: number): DelaunayHistory {
  return withBudget(
    inner,
    (i) => {
      const d = new DelaunayHistory(i);
      d.maxBytes = maxBytes;
      return d;
    },
    'history',
  );
}

/** `n` 2D points of a family, xy interleaved; the same bits as `ptri delaunay --dist F -n N`. */
export function delaunayPoints(family: PointFamily, n: number, seed = 1): Float64Array {
  needInit();
  checkWord(family, 'family', 'a point family');
  checkCount(n, 'n');
  if (n > 0xffffffff) throw new RangeError(`n must be at most 2^32 - 1, got ${n}`);
  return wasm.delaunayPoints(family, n, seed);
}

/** 2D points from the text of an `x y` file (`ptri delaunay`'s reader), xy interleaved. Errors name the line. */
export function parsePoints2(text: string): Float64Array {
  needInit();
  if (typeof text !== 'string') throw new TypeError('parsePoints2: text must be a string');
  return wasm.parsePoints2(text);
}

// The terrain: every resolution of a greedy-insertion TIN, builds in progress, DEM decoding.
import type { WasmLevel, WasmTerrain, WasmTerrainBuild, WasmTerrainOptions } from '../dist/wasm/ptri_wasm.js';
import { type BudgetStop, type MeshFormatName, type JobOptions, Handle, budgetError, checkBytes, checkCount, checkStep, checkWord, floats, jobOptions, jobs, kind, live, named, needInit, nextTask, notAborted, onlyKeys, settle, take, wasm, withBudget } from './core.js';

/** One resolution's mesh. */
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

/** One resolution's figures. */
export interface TerrainLevel {
  readonly points: number;
  readonly triangles: number;
  readonly maxError: number;
  readonly rmse: number;
}

/** The Delaunay step: split and flips, or the paper's hull step on the lifted samples. */
export type TerrainMethod = 'flip' | 'lift';
/** What each step inserts: the worst sample, or the circumcenter of its triangle (footnote 6). */
export type TerrainInsert = 'sample' | 'circumcenter';

/** How to build a terrain. */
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
export type TerrainBudgetError = BudgetStop<'terrain', TerrainHistory>;

function level(l: WasmLevel): TerrainLevel {
  return named(l, (l) => ({ points: l.points, triangles: l.triangles, maxError: l.maxError, rmse: l.rmse }));
}

/** A terrain's resolutions: every version of a greedy-insertion TIN. */
export class TerrainHistory extends Handle {
  /** @internal made by `buildTerrain` and `TerrainBuild.finish` */
  constructor(inner: WasmTerrain) {
    super(inner, 'this TerrainHistory has been freed');
  }
  /** Number of versions (the corners, then one more point each). */
  get length(): number {
    return live<WasmTerrain>(this).length;
  }
  /** The Delaunay step of the build: 'flip' (split, then Lawson flips) or 'lift' (the paper's hull step on the lifted samples). */
  get method(): TerrainMethod {
    return live<WasmTerrain>(this).method as TerrainMethod;
  }
  /** What each step inserted: 'sample' (the worst one) or 'circumcenter' (the paper's footnote 6). */
  get insert(): TerrainInsert {
    return live<WasmTerrain>(this).insert as TerrainInsert;
  }
  /** Steps that inserted a circumcenter (the others, off the grid or by NODATA, the worst sample). */
  get circumcenters(): number {
    return live<WasmTerrain>(this).circumcenters;
  }
  /** Checks version `k` exactly (a triangulation of the grid, Delaunay by exact incircle, every sample within its max error); throws an Error naming what is wrong. */
  verify(k: number): void {
    checkStep(k, this.length, 'version');
    live<WasmTerrain>(this).verify(k);
  }
  /** Points, triangles, maxError and rmse of every version. */
  get levels(): TerrainLevel[] {
    const c = live<WasmTerrain>(this).levels();
    const [points, triangles, maxError, rmse] = [c.points(), c.triangles(), c.maxError(), c.rmse()];
    c.free();
    return Array.from(points, (p, i) => ({ points: p, triangles: triangles[i], maxError: maxError[i], rmse: rmse[i] }));
  }
  #mesh(k: number): TerrainMesh {
    return named(live<WasmTerrain>(this).mesh(k), (m) => ({
      version: m.version,
      positions: m.positions(),
      indices: m.indices(),
      maxError: m.maxError,
      rmse: m.rmse,
      points: m.points,
      triangles: m.triangles,
    }));
  }
  /** The mesh with `points` points (the finest if there are fewer). */
  meshAt(points: number): TerrainMesh {
    const inner = live<WasmTerrain>(this);
    checkCount(points, 'points');
    return this.#mesh(inner.atPoints(Math.min(points, 0xffffffff)));
  }
  /** The coarsest mesh whose max error is at most `e` (the finest if none is). */
  meshAtError(e: number): TerrainMesh {
    const inner = live<WasmTerrain>(this);
    if (typeof e !== 'number') throw new TypeError(`the error must be a number, got ${e === null ? 'null' : typeof e}`);
    if (!(e >= 0)) throw new RangeError(`the error must be a non-negative number, got ${e}`);
    return this.#mesh(inner.atError(e));
  }
  /** Version `k` as an OBJ, STL, PLY or GLB file ({ exaggerate = 1, skirt = false, base = false }). */
  export(k: number, format: MeshFormatName, options: { exaggerate?: number; skirt?: boolean; base?: boolean } = {}): Uint8Array {
    checkStep(k, this.length, 'version');
    const { exaggerate = 1, skirt = false, base = false } = options;
    return live<WasmTerrain>(this).export(k, format, exaggerate, !!skirt, !!base);
  }
  /** The mesh of version `k`. */
  version(k: number): TerrainMesh {
    checkStep(k, this.length, 'version');
    return this.#mesh(k);
  }
  /** Samples per row of the grid it was built from (a loaded history's too). */
  get width(): number {
    return live<WasmTerrain>(this).width;
  }
  /** Rows of the grid it was built from. */
  get height(): number {
    return live<WasmTerrain>(this).height;
  }
  /** The lowest and highest sample of the grid, NODATA left out. */
  heightRange(): [number, number] {
    const r = live<WasmTerrain>(this).heightRange();
    return [r[0], r[1]];
  }
  /**
   * Every version as a history file: the grid exactly, the record's arenas and each version's
   * root. `loadTerrain(bytes)` gives it back (here, in another page, or natively: `ptri open`).
   */
  save(): Uint8Array {
    return live<WasmTerrain>(this).save();
  }
}

/**
 * Reads a terrain history file (`TerrainHistory.save()`, `ptri terrain --save F`): every version
 * as it was saved, nothing rebuilt.
 * @throws {TypeError} if `bytes` is not a Uint8Array or ArrayBuffer.
 * @throws {Error} naming what is wrong with the file.
 */
export function loadTerrain(bytes: Uint8Array | ArrayBuffer): TerrainHistory {
  needInit();
  const b = bytes instanceof ArrayBuffer ? new Uint8Array(bytes) : bytes;
  if (!(b instanceof Uint8Array)) throw new TypeError(`loadTerrain: bytes must be a Uint8Array or ArrayBuffer, not ${kind(b)}`);
  return new TerrainHistory(wasm.wasmLoadTerrain(b));
}

/** A terrain build's input, checked (the grid's shape here, the options in the core), handed to `build` with the options freed after. */
function withTerrainInput<T>(
  heights: unknown,
  width: number,
  height: number,
  options: unknown,
  build: (h: Float64Array, width: number, height: number, o: WasmTerrainOptions) => T,
): T {
  needInit();
  const h = floats(heights, 'heights');
  checkCount(width, 'width', 1);
  checkCount(height, 'height', 1);
  if (h.length !== width * height) throw new RangeError(`heights has ${h.length} values; a ${width} x ${height} grid needs ${width * height}`);
  onlyKeys(options, ['maxError', 'maxPoints', 'maxTriangles', 'maxBytes', 'method', 'insert'], 'terrain options');
  const o = options as TerrainOptions;
  const { maxError = 0, maxPoints = Infinity, maxTriangles = Infinity, maxBytes = Infinity } = o;
  const method: unknown = o.method ?? '';
  const insert: unknown = o.insert ?? '';
  checkBytes(maxBytes);
  checkWord(method, 'method', "'flip' or 'lift'");
  checkWord(insert, 'insert', "'sample' or 'circumcenter'");
  const w = new wasm.WasmTerrainOptions(maxError, maxPoints, maxTriangles, maxBytes, method, insert);
  try {
    return build(h, width, height, w);
  } finally {
    w.free();
  }
}

/**
 * Greedy insertion (Garland-Heckbert) on a width x height grid of heights (row-major, NaN for
 * NODATA). Options: { maxError = 0, maxPoints = Infinity, maxTriangles = Infinity, maxBytes =
 * Infinity, method = 'flip' | 'lift', insert = 'sample' | 'circumcenter' } (circumcenters take the
 * lifted step; with 'flip' they are refused). A build that would hold more than `maxBytes` (or
 * than what is left of WebAssembly's 4 GiB) stops with a RangeError saying how far it got; its
 * `terrain` property is the TerrainHistory of the versions that fit. The module and every other
 * history stay usable.
 * @throws {TerrainBudgetError} at the memory budget.
 */
export function buildTerrain(heights: Float64Array | number[], width: number, height: number, options: TerrainOptions = {}): TerrainHistory {
  const inner = withTerrainInput(heights, width, height, options, wasm.wasmBuildTerrain);
  return withBudget(inner, (i) => new TerrainHistory(i), 'terrain');
}

/**
 * Like `buildTerrain`, but asynchronous: on the threaded build (after `initThreads`) the
 * insertions run on a thread of the pool and its record on another, and this thread stays free
 * until the promise settles. The terrain is the one `buildTerrain` gives, version for version. On
 * the single-threaded build it runs on this thread, after the current task. `signal` stops it
 * and `onProgress(points, most)` follows it every 2,048 insertions (`most`: its point limit, or
 * the grid's samples; it may end before). Bad arguments reject at once, with buildTerrain's
 * errors; at the budget it rejects with the `TerrainBudgetError`.
 */
export async function buildTerrainParallel(heights: Float64Array | number[], width: number, height: number, options: TerrainOptions & JobOptions = {}): Promise<TerrainHistory> {
  const j = jobs();
  const wrap = (inner: WasmTerrain) => withBudget(inner, (i) => new TerrainHistory(i), 'terrain');
  const { rest, signal, onProgress } = jobOptions(options);
  if (!j) {
    // the checks at once, the build (of the heights as they are now) after the current task
    withTerrainInput(heights, width, height, rest, () => null);
    const h = floats(heights, 'heights').slice();
    await nextTask(signal);
    const t = buildTerrain(h, width, height, rest);
    if (onProgress) {
      const lv = t.levels;
      const points = lv[lv.length - 1].points;
      onProgress(points, points);
    }
    return t;
  }
  const job = withTerrainInput(heights, width, height, rest, (...a) => {
    notAborted(signal); // the arguments' errors first, then the signal's
    return j.wasmTerrainJob(...a);
  });
  return settle(job, (k) => wrap(k.takeTerrain() as WasmTerrain), onProgress, signal);
}

/** A terrain build in progress: advance it some insertions at a time, then finish it. */
export class TerrainBuild extends Handle {
  /** @internal made by `startTerrain` */
  constructor(inner: WasmTerrainBuild) {
    super(inner, 'this TerrainBuild has been finished or freed');
  }
  /**
   * Up to `steps` more insertions; false once the build is complete. At the memory budget
   * (`maxBytes`, or what is left of WebAssembly's 4 GiB) it throws a RangeError and inserts no
   * more: `finish()` still gives every version made.
   */
  advance(steps: number): boolean {
    checkCount(steps, 'steps');
    try {
      return live<WasmTerrainBuild>(this).advance(Math.min(steps, 0xffffffff));
    } catch (e) {
      throw budgetError(e);
    }
  }
  /** The current { points, triangles, maxError, rmse }. */
  get level(): TerrainLevel {
    const l = live<WasmTerrainBuild>(this).level();
    if (!l) throw new Error('ptri: this TerrainBuild has been finished');
    return level(l);
  }
  /** The TerrainHistory of every version made. */
  finish(): TerrainHistory {
    const inner = take<WasmTerrainBuild>(this);
    const t = new TerrainHistory(inner.finish());
    inner.free();
    return t;
  }
}

/** Like buildTerrain, but returns the build before its first insertion, to advance yourself. */
export function startTerrain(heights: Float64Array | number[], width: number, height: number, options: TerrainOptions = {}): TerrainBuild {
  return new TerrainBuild(withTerrainInput(heights, width, height, options, wasm.wasmStartTerrain));
}

/** A decoded DEM. */
export interface Dem {
  width: number;
  height: number;
  cellSize: number;
  heights: Float64Array;
}

/** Decodes a DEM from bytes: ESRI ASCII grid or PNG ({ encoding: 'gray' | 'terrain-rgb' | 'terrarium' }). */
export function decodeDem(bytes: Uint8Array | ArrayBuffer, options: { encoding?: 'gray' | 'terrain-rgb' | 'terrarium' } = {}): Dem {
  needInit();
  const b = bytes instanceof Uint8Array ? bytes : bytes instanceof ArrayBuffer ? new Uint8Array(bytes) : null;
  if (!b) throw new TypeError('decodeDem: bytes must be a Uint8Array or ArrayBuffer');
  const g = wasm.decodeDem(b, options.encoding ?? '');
  const r = { width: g.width, height: g.height, cellSize: g.cellSize, heights: g.heights() };
  g.free();
  return r;
}

// ptri: persistent triangulations in WebAssembly. A thin facade over the wasm-bindgen classes:
// typed arrays in and out, JavaScript errors with messages, explicit free() and Symbol.dispose.
import initWasm, * as wasm from '../dist/wasm/ptri_wasm.js';

let ready = null;
let exports = null;

const isNode = typeof process !== 'undefined' && !!process.versions?.node && typeof window === 'undefined';

/**
 * Loads the WebAssembly module (once; later calls return the same promise). In Node it is read from
 * the package; in browsers and workers it is fetched next to this file, or from `source`.
 */
export function init(source) {
  if (ready) return ready;
  ready = (async () => {
    let input = source;
    if (input === undefined && isNode) {
      const fs = 'node:fs/promises';
      const { readFile } = await import(/* @vite-ignore */ fs);
      input = await readFile(new URL('../dist/wasm/ptri_wasm_bg.wasm', import.meta.url));
    }
    exports = await initWasm(input === undefined ? undefined : { module_or_path: input });
  })();
  return ready;
}

/** Bytes of WebAssembly linear memory in use by the module (it grows, never shrinks). */
export function wasmMemoryBytes() {
  needInit();
  return exports ? exports.memory.buffer.byteLength : 0;
}

/** Bytes the module's allocator holds for live objects (falls back when they are freed). */
export function wasmLiveBytes() {
  needInit();
  return wasm.wasmLiveBytes();
}

/** The five distributions of the paper's experiments. */
export const DISTRIBUTIONS = Object.freeze(['on-sphere', 'eq-heavy', 'pol-heavy', 'in-ball', 'bord-heavy']);

/** Point states in `Snapshot.states`. */
export const PointState = Object.freeze({ PENDING: 0, ON_HULL: 1, DISCARDED: 2, REMOVED: 3 });

function needInit() {
  if (!ready) throw new Error('ptri: call `await init()` before using the library');
}

function floats(x, what) {
  if (x instanceof Float64Array) return x;
  if (Array.isArray(x) || x instanceof Float32Array) return Float64Array.from(x);
  throw new TypeError(`${what} must be a Float64Array (xyz interleaved), got ${x === null ? 'null' : typeof x}`);
}

function indexArray(x, what) {
  if (x === undefined) return new Uint32Array(0);
  if (x instanceof Uint32Array) return x;
  if (Array.isArray(x)) {
    for (const v of x) {
      if (!Number.isInteger(v) || v < 0 || v > 0xffffffff) throw new TypeError(`${what}: ${v} is not a point index`);
    }
    return Uint32Array.from(x);
  }
  throw new TypeError(`${what} must be a Uint32Array or an array of indices`);
}

/** The wasm arguments of an edit: add, remove, move indices, move positions, reseed, has reseed. */
function editArgs(edit) {
  onlyKeys(edit, ['addPoints', 'removePoints', 'movePoints', 'reseed'], 'fork edit');
  const add = edit.addPoints === undefined ? new Float64Array(0) : floats(edit.addPoints, 'addPoints');
  const remove = indexArray(edit.removePoints, 'removePoints');
  const mi = indexArray(edit.movePoints?.indices, 'movePoints.indices');
  const mp = edit.movePoints?.positions === undefined ? new Float64Array(0) : floats(edit.movePoints.positions, 'movePoints.positions');
  const hasSeed = edit.reseed !== undefined;
  return [add, remove, mi, mp, hasSeed ? edit.reseed : 0, hasSeed];
}

/**
 * Options or an edit with a key nobody reads is refused, not ignored: a TypeError naming it and
 * what `what` takes (a misspelt `maxbytes`, a `seed` for a build that has no random choices).
 */
function onlyKeys(obj, allowed, what) {
  if (obj === null || typeof obj !== 'object') throw new TypeError(`${what} must be an object, got ${obj === null ? 'null' : typeof obj}`);
  for (const k of Object.keys(obj)) {
    if (!allowed.includes(k)) throw new TypeError(`${what}: unknown option '${k}' (it takes ${allowed.join(', ')})`);
  }
}

/** A count argument: a TypeError if not an integer (a string, NaN, 1.5), a RangeError below `min`. */
function checkCount(v, what, min = 0) {
  if (!Number.isInteger(v)) throw new TypeError(`${what} must be ${min > 0 ? 'a positive' : 'a non-negative'} integer, got ${typeof v === 'number' ? v : typeof v === 'string' ? `the string '${v}'` : v === null ? 'null' : typeof v}`);
  if (v < min) throw new RangeError(`${what} must be ${min > 0 ? 'a positive' : 'a non-negative'} integer, got ${v}`);
}

function checkStep(step, length, what = 'step') {
  if (!Number.isInteger(step)) throw new TypeError(`${what} must be an integer, got ${typeof step === 'string' ? `the string '${step}'` : typeof step === 'object' && step !== null ? 'an object' : step}`);
  if (step < 0 || step >= length) {
    throw new RangeError(`${what} ${step} is out of range: this history has steps 0 to ${length - 1}`);
  }
}

/** `n` points of a distribution, xyz interleaved; the same bits as `ptri points`. */
export function points(dist, n, seed = 1) {
  needInit();
  if (typeof dist !== 'string') throw new TypeError(`dist must be a string, got ${typeof dist}`);
  checkCount(n, 'n');
  if (n > 0xffffffff) throw new RangeError(`n must be at most 2^32 - 1, got ${n}`);
  return wasm.points(dist, n, seed);
}

const registry = typeof FinalizationRegistry === 'function' ? new FinalizationRegistry((inner) => inner.free()) : null;

// Every handle's WebAssembly object, and what to say once it is gone: kept here, not on the
// handle, so that no caller can reach it.
const handles = new WeakMap();

/** What the package's handle classes share: their WebAssembly object, `free`, and disposal. */
class Handle {
  constructor(inner, gone) {
    handles.set(this, { inner, gone });
    registry?.register(this, inner, this);
  }
  /** Releases the WebAssembly memory now (also done by the garbage collector eventually). */
  free() {
    const h = handles.get(this);
    if (!h?.inner) return;
    registry?.unregister(this);
    h.inner.free();
    h.inner = null;
  }
  [Symbol.dispose]() {
    this.free();
  }
}

/** A handle's WebAssembly object, or an Error saying it is gone. */
function live(handle) {
  const h = handles.get(handle);
  if (!h?.inner) throw new Error(`ptri: ${h?.gone ?? 'this object has been freed'}`);
  return h.inner;
}

/** Takes a handle's WebAssembly object away from it (a finished build): the handle is gone. */
function take(handle) {
  const inner = live(handle);
  registry?.unregister(handle);
  handles.get(handle).inner = null;
  return inner;
}

const STAT_NAMES = ['steps', 'planeSideTests', 'flops', 'dictOps', 'keyComparisons', 'facesVisited', 'pointsDiscarded', 'pointMoves', 'facesCreated', 'buildMs'];

/** An immutable version of a hull. */
export class Snapshot {
  constructor(inner) {
    this.stepNumber = inner.step;
    this.faceCount = inner.faceCount;
    this.vertexCount = inner.vertexCount;
    this.dimension = inner.dimension;
    this.indices = inner.indices();
    this.states = inner.states();
    this.pendingFaces = inner.pendingFaces();
    const light = inner.light;
    /** What the step that made this version did (light is null for version 0). */
    this.step = Object.freeze({
      light: light < 0 ? null : light,
      removed: inner.removed(),
      added: inner.added(),
      horizon: inner.horizon(),
    });
    inner.free();
    Object.freeze(this);
  }
}

/**
 * What a hull future and its construction both know from the core: where it was forked from,
 * what the fork changed, and its input points.
 */
class Future extends Handle {
  /** { id, step } of the future this was forked from, or null. */
  get parent() {
    const p = live(this).parentInfo();
    return p.length ? { id: p[0], step: p[1] } : null;
  }
  /** A one-line description of the fork's edit ("root" for a first build). */
  get editSummary() {
    return live(this).editSummary();
  }
  /** The input points of this future, xyz interleaved. */
  get points() {
    return live(this).pointCoords();
  }
}

/** A hull's versions: time travel, futures, unions. */
export class History extends Future {
  #length;
  constructor(inner) {
    super(inner, 'this History has been freed');
    this.#length = inner.length;
  }
  /** Number of versions (steps + 1). */
  get length() {
    live(this);
    return this.#length;
  }
  /** 3 for a polytope; 2 polygon, 1 segment, 0 point, -1 empty input. */
  get dimension() {
    return live(this).dimension;
  }
  /** Stable id of this future. */
  get id() {
    return live(this).id;
  }
  /** The lower-dimensional hull's vertex indices (empty for a polytope). */
  get degenerateVertices() {
    return live(this).degenerateVertices();
  }
  /** Bytes of WebAssembly memory this history's build holds (shared versions counted once, with the parent). */
  get memoryBytes() {
    return live(this).memoryBytes;
  }
  /** Counters of the build. */
  get stats() {
    const a = live(this).statsArray();
    return Object.freeze(Object.fromEntries(STAT_NAMES.map((k, i) => [k, a[i]])));
  }
  /** Version `step`. */
  snapshot(step) {
    const inner = live(this);
    checkStep(step, this.#length);
    return new Snapshot(inner.snapshot(step));
  }
  /**
   * Checks version `step` exactly (Rust's verifier: closed oriented manifold, convex, every point
   * inside or pending above its face, vertices extreme). True, or throws an Error saying what is wrong.
   */
  verify(step) {
    const inner = live(this);
    checkStep(step, this.#length);
    inner.verify(step);
    return true;
  }
  /** Faces added and removed going from version `a` to version `b`. */
  diff(a, b) {
    const inner = live(this);
    checkStep(a, this.#length, 'a');
    checkStep(b, this.#length, 'b');
    const flat = inner.diffFlat(a, b);
    const na = flat[0];
    return { added: flat.slice(1, 1 + 3 * na), removed: flat.slice(1 + 3 * na) };
  }
  /**
   * A new future from version `step`, with an edit of the pending points:
   * { addPoints, removePoints, movePoints: { indices, positions }, reseed }. This history is unchanged.
   */
  fork(step, edit = {}) {
    const inner = live(this);
    checkStep(step, this.#length);
    return withBudget(inner.fork(step, ...editArgs(edit)));
  }
  /** The hull of the union of version `step` of this history and version `otherStep` of `other`. */
  union(step, other, otherStep = other.length - 1) {
    const inner = live(this);
    if (!(other instanceof History)) throw new TypeError('union: other must be a History');
    const theirs = live(other);
    checkStep(step, this.#length);
    checkStep(otherStep, other.length, 'otherStep');
    return withBudget(inner.union(step, theirs, otherStep));
  }
  /** Like fork, but returns the future's Construction before its first step. */
  forkStart(step, edit = {}) {
    const inner = live(this);
    checkStep(step, this.#length);
    return new Construction(inner.forkStart(step, ...editArgs(edit)), step + 1);
  }
  /** What step `step` did: see `StepInfo` (version 0: light null, no faces). */
  stepInfo(step) {
    const inner = live(this);
    checkStep(step, this.#length);
    return stepInfo(inner.stepInfo(step));
  }
  /** Steps `from..=to` as records (see `Construction.takeRecords`). */
  records(from, to) {
    const inner = live(this);
    checkStep(from, this.#length, 'from');
    checkStep(to, this.#length, 'to');
    return decodeRecords(inner.records(from, to), Math.max(from, 1));
  }
  /** Cumulative { planeSideTests, keyComparisons, dictOps } after each of this future's own steps. */
  get stepCounters() {
    const a = live(this).stepCounters();
    const n = a.length / 3;
    const pick = (o) => Float64Array.from({ length: n }, (_, i) => a[3 * i + o]);
    return { planeSideTests: pick(0), keyComparisons: pick(1), dictOps: pick(2) };
  }
}

function decodeRecords(flat, first) {
  const steps = [];
  let i = 0;
  while (i < flat.length) {
    const light = flat[i++];
    const nr = flat[i++];
    const removed = flat.slice(i, i + 3 * nr);
    i += 3 * nr;
    const na = flat[i++];
    const added = flat.slice(i, i + 3 * na);
    i += 3 * na;
    steps.push({ light, removed, added });
  }
  return { first, steps };
}

/** A build in progress: advance it a few steps at a time, take the new steps' records, finish it. */
export class Construction extends Future {
  #next;
  constructor(inner, next = 1) {
    super(inner, 'this Construction has been finished or freed');
    this.#next = next;
  }
  /**
   * Takes up to `steps` more steps; returns how many it took. At the memory budget (`maxBytes`, or
   * what is left of WebAssembly's 4 GiB) it throws a RangeError and takes no more steps: the
   * construction stays as it was, and `finishHere()` gives the history of the steps taken.
   */
  advance(steps) {
    checkCount(steps, 'steps');
    const inner = live(this);
    try {
      return inner.advance(steps);
    } catch (e) {
      throw budgetError(e);
    }
  }
  /** The History of the steps taken so far, without taking more (e.g. after a budget error). */
  finishHere() {
    return this.#end((inner) => inner.finishHere());
  }
  get done() {
    return live(this).done;
  }
  /** Versions made so far. */
  get length() {
    return live(this).length;
  }
  get pendingCount() {
    return live(this).pendingCount;
  }
  /** Faces of the version it started from (the first tetrahedron, or the fork step's version). */
  get baseFaces() {
    return live(this).baseFaces();
  }
  /** The steps made since the last call: { first, steps: [{ light, removed, added }] }. */
  takeRecords() {
    const first = this.#next;
    const r = decodeRecords(live(this).takeRecords(), first);
    this.#next = first + r.steps.length;
    return r;
  }
  /** What step `step` of the build so far did (`step < length`). */
  stepInfo(step) {
    const inner = live(this);
    checkStep(step, inner.length);
    return stepInfo(inner.stepInfo(step));
  }
  /** Runs to the end and returns the History. */
  finish() {
    return this.#end((inner) => inner.finish());
  }
  /** The History `end` makes of the wasm construction, which is then freed. */
  #end(end) {
    const inner = take(this);
    const h = new History(end(inner));
    inner.free();
    return h;
  }
}

const SUMMARY_NAMES = ['lit', 'horizon', 'tent', 'reassigned', 'discarded', 'buried'];

/** A wasm step info as { light, removed, added, horizon, summary, faceCount }. */
function stepInfo(w) {
  const light = w.light;
  const a = w.summary();
  const r = Object.freeze({
    faceCount: w.faceCount,
    light: light < 0 ? null : light,
    removed: w.removed(),
    added: w.added(),
    horizon: w.horizon(),
    summary: a.length ? Object.freeze(Object.fromEntries(SUMMARY_NAMES.map((k, i) => [k, a[i]]))) : null,
  });
  w.free();
  return r;
}

/**
 * A viewer's copy of one shown hull version: `show(source, step)` (a History or a Construction)
 * returns the patch that turns the buffers of the version shown before into this one's, from what
 * changed between the two (read off the persistent record, not by walking the steps between):
 * `{ step, faceCount, full, faces, slots, pointsFull, indices, states, keys, newPoints }`. `full`:
 * `faces` is every slot's face (three indices each), else the new faces of `slots`; `pointsFull`:
 * `states` (0 pending, 1 on the hull, 2 discarded, 3 removed) and `keys` (of the face a pending
 * point waits on) cover every point, else the points in `indices`; `newPoints`: another point set,
 * `points` (xyz): the shown version's (a fork's versions before its own steps are its parent's);
 * `edited`: the point set shown before with points added or moved (a fork's), `moved` their
 * indices, `points` the new positions, the rest a patch as usual (new points' states in `indices`).
 */
export class HullView extends Handle {
  constructor() {
    needInit();
    super(new wasm.WasmView(), 'this HullView has been freed');
  }
  show(source, step) {
    const inner = live(this);
    if (!(source instanceof History || source instanceof Construction)) throw new TypeError('show: source must be a History or a Construction');
    if (!Number.isInteger(step) || step < 0) throw new TypeError(`step must be a non-negative integer, got ${step}`);
    const length = source.length;
    checkStep(step, length);
    const p = source instanceof History ? inner.showHistory(live(source), step) : inner.showConstruction(live(source), step);
    const out = Object.freeze({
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
    });
    p.free();
    return out;
  }
  /** Forgets the shown version: the next `show` lays every face out. */
  reset() {
    live(this).reset();
  }
}

/** Sets up a hull build without taking a step: advance it yourself (e.g. in a worker, streaming steps). */
export function startHull(pts, options = {}) {
  return new Construction(wasm.wasmStartHull(...hullArgs(pts, options)));
}

/**
 * A built history (or terrain), or the RangeError of a build stopped by its memory budget: its
 * `history` (or `terrain`) is what fit.
 */
function withBudget(inner, Wrap = History, key = 'history') {
  const msg = inner.budgetError;
  const h = new Wrap(inner);
  if (msg) {
    const e = new RangeError(`ptri: ${msg}`);
    e.budget = true;
    e[key] = h;
    throw e;
  }
  return h;
}

/** A wasm error of a build's memory budget (a RangeError marked `budget: true` by the core's
 * error class, not recognised by its message) as the package's RangeError; the others unchanged. */
function budgetError(e) {
  if (!(e instanceof RangeError && e.budget === true)) return e;
  const r = new RangeError(`ptri: ${e.message}`);
  r.budget = true;
  return r;
}

/** The wasm arguments of a hull build, checked: points, seed, history. */
function hullArgs(pts, options) {
  needInit();
  const xyz = floats(pts, 'points');
  onlyKeys(options, ['seed', 'history', 'light', 'maxBytes'], 'hull options');
  const { seed = 1, history = 'full', light = 'random', maxBytes = Infinity } = options;
  // the words and numbers are checked once, in the core (its TypeError or RangeError comes back)
  if (typeof history !== 'string') throw new TypeError(`history must be a string ('full', 'none' or 'every:K'), got ${typeof history}`);
  if (typeof light !== 'string') throw new TypeError(`light must be a string ('random' or 'furthest'), got ${typeof light}`);
  if (typeof maxBytes !== 'number') throw new TypeError(`maxBytes must be a number of bytes, got ${typeof maxBytes}`);
  return [xyz, seed, history, light, maxBytes];
}

/** The wasm arguments of a terrain build, checked: heights, width, height and the three limits. */
function terrainArgs(heights, width, height, options) {
  needInit();
  const h = floats(heights, 'heights');
  for (const [n, v] of [['width', width], ['height', height]]) {
    checkCount(v, n, 1);
  }
  if (h.length !== width * height) throw new RangeError(`heights has ${h.length} values; a ${width} x ${height} grid needs ${width * height}`);
  onlyKeys(options, ['maxError', 'maxPoints', 'maxTriangles', 'maxBytes', 'method', 'insert'], 'terrain options');
  const { maxError = 0, maxPoints = Infinity, maxTriangles = Infinity, maxBytes = Infinity, method = '', insert = '' } = options;
  if (typeof maxBytes !== 'number') throw new TypeError(`maxBytes must be a number of bytes, got ${typeof maxBytes}`);
  if (typeof method !== 'string') throw new TypeError(`method must be a string ('flip' or 'lift'), got ${typeof method}`);
  if (typeof insert !== 'string') throw new TypeError(`insert must be a string ('sample' or 'circumcenter'), got ${typeof insert}`);
  return [h, width, height, maxError, maxPoints, maxTriangles, maxBytes, method, insert];
}

/**
 * Builds the convex hull of `pts` (Float64Array, xyz interleaved) with the bulldozer algorithm.
 * Options: { seed = 1, history = 'full' | 'none' | 'every:K', light = 'random' | 'furthest',
 * maxBytes = Infinity }. A build that would hold more than `maxBytes` (or than what is left of
 * WebAssembly's 4 GiB) stops with a RangeError saying how far it got; its `history` property is
 * the History of the steps that fit. The module and every other history stay usable.
 */
export function buildHull(pts, options = {}) {
  return withBudget(wasm.wasmBuildHull(...hullArgs(pts, options)));
}

/** The union of two snapshots' point sets, as a new history built from `a`'s version `stepA`. */
export function union(a, stepA, b, stepB) {
  return a.union(stepA, b, stepB);
}

/** A terrain's resolutions: every version of a greedy-insertion TIN. */
export class TerrainHistory extends Handle {
  constructor(inner) {
    super(inner, 'this TerrainHistory has been freed');
  }
  /** Number of versions (the corners, then one more point each). */
  get length() {
    return live(this).length;
  }
  /** The Delaunay step of the build: 'flip' (split, then Lawson flips) or 'lift' (the paper's hull step on the lifted samples). */
  get method() {
    return live(this).method;
  }
  /** What each step inserted: 'sample' (the worst one) or 'circumcenter' (the paper's footnote 6). */
  get insert() {
    return live(this).insert;
  }
  /** Steps that inserted a circumcenter (the others, off the grid or by NODATA, the worst sample). */
  get circumcenters() {
    return live(this).circumcenters;
  }
  /** Checks version `k` exactly (a triangulation of the grid, Delaunay by exact incircle, every sample within its max error); throws an Error naming what is wrong. */
  verify(k) {
    checkStep(k, this.length, 'version');
    live(this).verify(k);
  }
  /** Points, triangles, maxError and rmse of every version. */
  get levels() {
    const a = live(this).levels();
    const out = [];
    for (let i = 0; i < a.length; i += 4) out.push({ points: a[i], triangles: a[i + 1], maxError: a[i + 2], rmse: a[i + 3] });
    return out;
  }
  #mesh(k) {
    const m = live(this).mesh(k);
    const r = Object.freeze({ version: m.version, positions: m.positions(), indices: m.indices(), maxError: m.maxError, rmse: m.rmse, points: m.points, triangles: m.triangles });
    m.free();
    return r;
  }
  /** The mesh with `points` points (the finest if there are fewer). */
  meshAt(points) {
    const inner = live(this);
    checkCount(points, 'points');
    return this.#mesh(inner.atPoints(Math.min(points, 0xffffffff)));
  }
  /** The coarsest mesh whose max error is at most `e` (the finest if none is). */
  meshAtError(e) {
    const inner = live(this);
    if (typeof e !== 'number') throw new TypeError(`the error must be a number, got ${e === null ? 'null' : typeof e}`);
    if (!(e >= 0)) throw new RangeError(`the error must be a non-negative number, got ${e}`);
    return this.#mesh(inner.atError(e));
  }
  /** Version `k` as an OBJ, STL, PLY or GLB file ({ exaggerate = 1, skirt = false, base = false }). */
  export(k, format, options = {}) {
    checkStep(k, this.length, 'version');
    const { exaggerate = 1, skirt = false, base = false } = options;
    return live(this).export(k, format, exaggerate, !!skirt, !!base);
  }
  /** The mesh of version `k`. */
  version(k) {
    checkStep(k, this.length, 'version');
    return this.#mesh(k);
  }
}

/**
 * Greedy insertion (Garland-Heckbert) on a width x height grid of heights (row-major, NaN for
 * NODATA). Options: { maxError = 0, maxPoints = Infinity, maxTriangles = Infinity, maxBytes =
 * Infinity, method = 'flip' | 'lift', insert = 'sample' | 'circumcenter' } (circumcenters take the
 * lifted step; with 'flip' they are refused). A build that would hold more than `maxBytes` (or than what is left of WebAssembly's
 * 4 GiB) stops with a RangeError saying how far it got; its `terrain` property is the
 * TerrainHistory of the versions that fit. The module and every other history stay usable.
 */
export function buildTerrain(heights, width, height, options = {}) {
  return withBudget(wasm.wasmBuildTerrain(...terrainArgs(heights, width, height, options)), TerrainHistory, 'terrain');
}

/** A terrain build in progress: advance it some insertions at a time, then finish it. */
export class TerrainBuild extends Handle {
  constructor(inner) {
    super(inner, 'this TerrainBuild has been finished or freed');
  }
  /**
   * Up to `steps` more insertions; false once the build is complete. At the memory budget
   * (`maxBytes`, or what is left of WebAssembly's 4 GiB) it throws a RangeError and inserts no
   * more: `finish()` still gives every version made.
   */
  advance(steps) {
    checkCount(steps, 'steps');
    try {
      return live(this).advance(Math.min(steps, 0xffffffff));
    } catch (e) {
      throw budgetError(e);
    }
  }
  /** The current { points, triangles, maxError, rmse }. */
  get level() {
    const a = live(this).level();
    return { points: a[0], triangles: a[1], maxError: a[2], rmse: a[3] };
  }
  /** The TerrainHistory of every version made. */
  finish() {
    const inner = take(this);
    const t = new TerrainHistory(inner.finish());
    inner.free();
    return t;
  }
}

/** Like buildTerrain, but returns the build before its first insertion, to advance yourself. */
export function startTerrain(heights, width, height, options = {}) {
  return new TerrainBuild(wasm.wasmStartTerrain(...terrainArgs(heights, width, height, options)));
}

/** Decodes a DEM from bytes: ESRI ASCII grid or PNG ({ encoding: 'gray' | 'terrain-rgb' | 'terrarium' }). */
export function decodeDem(bytes, options = {}) {
  needInit();
  const b = bytes instanceof Uint8Array ? bytes : bytes instanceof ArrayBuffer ? new Uint8Array(bytes) : null;
  if (!b) throw new TypeError('decodeDem: bytes must be a Uint8Array or ArrayBuffer');
  const g = wasm.decodeDem(b, options.encoding ?? '');
  const r = { width: g.width, height: g.height, cellSize: g.cellSize, heights: g.heights() };
  g.free();
  return r;
}

const DELAUNAY_STAT_NAMES = ['orientTests', 'incircleTests', 'walkSteps', 'facesRemoved', 'facesAdded', 'duplicates', 'buildMs'];

/** An immutable version of a Delaunay triangulation. */
export class DelaunaySnapshot {
  constructor(inner) {
    this.stepNumber = inner.step;
    /** Triangles, counter-clockwise, three point indices each. */
    this.triangles = inner.triangles();
    /** The convex hull, counter-clockwise (collinear hull points included). */
    this.hull = inner.hull();
    this.vertexCount = inner.vertexCount;
    this.triangleCount = this.triangles.length / 3;
    /** The point this version inserted (version 0: the first triangle's third point). */
    this.inserted = inner.inserted;
    inner.free();
    Object.freeze(this);
  }
}

/** A Delaunay triangulation's versions: one per inserted point, with forks. */
export class DelaunayHistory extends Handle {
  #length;
  /** The budget forks take by default (the build's `maxBytes`). */
  maxBytes = Infinity;
  constructor(inner) {
    super(inner, 'this DelaunayHistory has been freed');
    this.#length = inner.length;
  }
  /** Number of versions (the first triangle, then one per inserted point). */
  get length() {
    live(this);
    return this.#length;
  }
  /** 2 when there is a triangle; 1 all on a line, 0 one distinct point, -1 no point. */
  get dimension() {
    return live(this).dimension;
  }
  /** A degenerate set's distinct points in order along their line (empty when planar). */
  get degenerateVertices() {
    return live(this).degenerateVertices();
  }
  /** The input points of this future, xy interleaved. */
  get points() {
    return live(this).pointCoords();
  }
  /** { step } this future was forked from, or null. */
  get parent() {
    const p = live(this).parentStep();
    return p.length ? { step: p[0] } : null;
  }
  /** Bytes of WebAssembly memory this history's build holds (shared versions counted with the parent). */
  get memoryBytes() {
    return live(this).memoryBytes;
  }
  /** Counters of the build. */
  get stats() {
    const a = live(this).statsArray();
    return Object.freeze(Object.fromEntries(DELAUNAY_STAT_NAMES.map((k, i) => [k, a[i]])));
  }
  /** Points skipped as equal to an inserted point: [point, inserted point] pairs, flat. */
  get duplicates() {
    return live(this).duplicates();
  }
  #planar() {
    const inner = live(this);
    if (inner.dimension !== 2) throw new Error('ptri: this point set has no triangle (all on a line, or fewer than three)');
    return inner;
  }
  /** Version `step`. */
  snapshot(step) {
    const inner = this.#planar();
    checkStep(step, this.#length);
    return new DelaunaySnapshot(inner.snapshot(step));
  }
  /** The points not yet inserted in version `step`, in insertion order. */
  pending(step) {
    const inner = this.#planar();
    checkStep(step, this.#length);
    return inner.pending(step);
  }
  /**
   * Checks version `step` exactly (counter-clockwise triangles, one convex boundary, every point
   * inserted by then a vertex, every edge locally Delaunay). True, or throws an Error saying what is wrong.
   */
  verify(step) {
    const inner = this.#planar();
    checkStep(step, this.#length);
    inner.verify(step);
    return true;
  }
  /**
   * A new future from version `step`: { addPoints (xy interleaved), removePoints (pending indices) }.
   * The added points go in after the pending ones. This history is unchanged. Options:
   * { maxBytes } for the fork's own versions (default: the budget this history was built with);
   * past it, a RangeError whose `history` is the fork's versions that fit.
   */
  fork(step, edit = {}, options = {}) {
    const inner = this.#planar();
    checkStep(step, this.#length);
    onlyKeys(edit, ['addPoints', 'removePoints'], 'Delaunay fork edit');
    onlyKeys(options, ['maxBytes'], 'Delaunay fork options');
    const { maxBytes = this.maxBytes } = options;
    if (typeof maxBytes !== 'number') throw new TypeError(`maxBytes must be a number of bytes, got ${typeof maxBytes}`);
    const add = edit.addPoints === undefined ? new Float64Array(0) : floats(edit.addPoints, 'addPoints');
    if (add.length % 2 !== 0) throw new RangeError(`addPoints has ${add.length} numbers; xy pairs need an even count`);
    return delaunayWithBudget(inner.fork(step, add, indexArray(edit.removePoints, 'removePoints'), maxBytes), maxBytes);
  }
}

/**
 * The Delaunay triangulation of 2D points (Float64Array, xy interleaved), every insertion a
 * version: the lower hull of the points lifted to a paraboloid, exact for every double.
 * Options: { history = 'full' | 'none' | 'every:K', onProgress(inserted, total) (called every
 * few thousand insertions while it builds: for a worker that reports how far it got), maxBytes =
 * Infinity }. A build that would hold more than `maxBytes` (or than what is left of WebAssembly's
 * 4 GiB) stops with a RangeError whose `history` is the versions that fit (the points not yet
 * inserted are pending in its last version); the module and every other history stay usable.
 */
export function buildDelaunay(pts, options = {}) {
  needInit();
  const xy = floats(pts, 'points');
  if (xy.length % 2 !== 0) throw new RangeError(`points has ${xy.length} numbers; xy pairs need an even count`);
  onlyKeys(options, ['history', 'onProgress', 'maxBytes'], 'Delaunay options');
  const { history = 'full', onProgress, maxBytes = Infinity } = options;
  if (typeof history !== 'string') throw new TypeError(`history must be a string ('full', 'none' or 'every:K'), got ${typeof history}`);
  if (onProgress !== undefined && typeof onProgress !== 'function') throw new TypeError(`onProgress must be a function (inserted, total), got ${typeof onProgress}`);
  if (typeof maxBytes !== 'number') throw new TypeError(`maxBytes must be a number of bytes, got ${typeof maxBytes}`);
  return delaunayWithBudget(wasm.wasmBuildDelaunay(xy, history, onProgress, maxBytes), maxBytes);
}

/** A Delaunay history that remembers its budget (for its forks), or the RangeError of a stopped build. */
function delaunayWithBudget(inner, maxBytes) {
  const msg = inner.budgetError;
  const d = new DelaunayHistory(inner);
  d.maxBytes = maxBytes;
  if (msg) {
    const e = new RangeError(`ptri: ${msg}`);
    e.budget = true;
    e.history = d;
    throw e;
  }
  return d;
}

export const POINT_FAMILIES = Object.freeze(['uniform', 'gaussian', 'grid', 'degenerate']);

/** `n` 2D points of a family, xy interleaved; the same bits as `ptri delaunay --dist F -n N`. */
export function delaunayPoints(family, n, seed = 1) {
  needInit();
  if (typeof family !== 'string') throw new TypeError(`family must be a string, got ${typeof family}`);
  checkCount(n, 'n');
  if (n > 0xffffffff) throw new RangeError(`n must be at most 2^32 - 1, got ${n}`);
  return wasm.delaunayPoints(family, n, seed);
}

/** Points from the text of a qhull/rbox or `x y z` file (the CLI's reader), xyz interleaved. Errors name the line. */
export function parsePoints(text) {
  needInit();
  if (typeof text !== 'string') throw new TypeError('parsePoints: text must be a string');
  return wasm.parsePoints(text);
}

/** 2D points from the text of an `x y` file (`ptri delaunay`'s reader), xy interleaved. Errors name the line. */
export function parsePoints2(text) {
  needInit();
  if (typeof text !== 'string') throw new TypeError('parsePoints2: text must be a string');
  return wasm.parsePoints2(text);
}

/** The hull file formats (`ptri_hull::export::HullFormat::ALL`; the module says which it takes). */
export const HULL_FORMATS = Object.freeze(['qhull-i', 'off', 'obj', 'ply', 'stl']);

/** A hull's faces over its points as a `qhull-i`, `off`, `obj`, `ply` or `stl` file (the CLI's writers). */
export function exportHull(pts, faces, format) {
  needInit();
  if (typeof format !== 'string') throw new TypeError(`format must be a string, got ${typeof format}`);
  return wasm.exportHull(floats(pts, 'points'), indexArray(faces, 'faces'), format);
}

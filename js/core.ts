// What the package's modules share: loading the module, the argument checks (every bad argument a
// TypeError or RangeError naming it), the handles that own a WebAssembly object, and the budget stop.
import initWasm, * as single from '../dist/wasm/ptri_wasm.js';

/** The module's bindings: the single-threaded build's, or the threaded one's after `initThreads`. */
export type WasmModule = typeof single;
// a live binding: every facade module reads it at each call, so `useModule` switches them all
export let wasm: WasmModule = single;

let ready: Promise<void> | null = null;
let exports: { memory: WebAssembly.Memory } | null = null;

/** @internal Which build is loaded (the threads' set-up claims it before anything is built). */
export function loaded(): 'none' | 'single' | 'threaded' {
  return ready === null ? 'none' : wasm === single ? 'single' : 'threaded';
}

/** @internal Makes `m` (initialised over `memory`) the module every call goes to; checks its names. */
export function useModule(m: WasmModule, memory: WebAssembly.Memory, done: Promise<void>): void {
  wasm = m;
  exports = { memory };
  ready = done;
  checkNames();
}

function checkNames(): void {
  sameNames(DISTRIBUTIONS, wasm.distributionNames(), 'distributions');
  sameNames(POINT_FAMILIES, wasm.pointFamilyNames(), 'point families');
  sameNames(HULL_FORMATS, wasm.hullFormatNames(), 'hull formats');
  sameNames(MESH_FORMATS, wasm.meshFormatNames(), 'mesh formats');
}

// read through globalThis: the facade compiles without Node's types (a browser-only user has none)
const nodeProcess = (globalThis as { process?: { versions?: { node?: string } } }).process;
export const isNode = !!nodeProcess?.versions?.node && typeof window === 'undefined';

export type DistributionName = 'on-sphere' | 'eq-heavy' | 'pol-heavy' | 'in-ball' | 'bord-heavy';
/** The five distributions of the paper's experiments (the core's `Distribution::ALL`). */
export const DISTRIBUTIONS: readonly DistributionName[] = Object.freeze(['on-sphere', 'eq-heavy', 'pol-heavy', 'in-ball', 'bord-heavy']);

export type PointFamily = 'uniform' | 'gaussian' | 'grid' | 'degenerate';
/** The Delaunay point families (the core's `Family::ALL`). */
export const POINT_FAMILIES: readonly PointFamily[] = Object.freeze(['uniform', 'gaussian', 'grid', 'degenerate']);

export type HullFormatName = 'qhull-i' | 'off' | 'obj' | 'ply' | 'stl';
/** The hull file formats (the core's `HullFormat::ALL`). */
export const HULL_FORMATS: readonly HullFormatName[] = Object.freeze(['qhull-i', 'off', 'obj', 'ply', 'stl']);

export type MeshFormatName = 'obj' | 'stl' | 'ply' | 'glb';
/** The terrain mesh formats (the core's `MeshFormat::ALL`). */
export const MESH_FORMATS: readonly MeshFormatName[] = Object.freeze(['obj', 'stl', 'ply', 'glb']);

/** What `init` loads the module from (the wasm-bindgen loader's input). */
export type InitSource = BufferSource | URL | string | Response | WebAssembly.Module;

/**
 * Loads the WebAssembly module (once; later calls return the same promise). In Node it is read from
 * the package; in browsers and workers it is fetched next to this file, or from `source`.
 */
export function init(source?: InitSource): Promise<void> {
  if (ready) return ready;
  ready = (async () => {
    let input: InitSource | undefined = source;
    if (input === undefined && isNode) {
      const fs = 'node:fs/promises';
      const { readFile } = (await import(/* @vite-ignore */ fs)) as { readFile(path: URL): Promise<Uint8Array<ArrayBuffer>> };
      input = await readFile(new URL('../dist/wasm/ptri_wasm_bg.wasm', import.meta.url));
    }
    exports = await initWasm(input === undefined ? undefined : { module_or_path: input });
    checkNames();
  })();
  return ready;
}

/** Bytes of WebAssembly linear memory in use by the module (it grows, never shrinks). */
export function wasmMemoryBytes(): number {
  needInit();
  return exports ? exports.memory.buffer.byteLength : 0;
}

/** Bytes the module's allocator holds for live objects (falls back when they are freed). */
export function wasmLiveBytes(): number {
  needInit();
  return wasm.wasmLiveBytes();
}

export function needInit(): void {
  if (!ready) throw new Error('ptri: call `await init()` before using the library');
}

/** What a caller passed, described for an error message. */
export function kind(x: unknown): string {
  return x === null ? 'null' : typeof x;
}

export function floats(x: unknown, what: string): Float64Array {
  if (x instanceof Float64Array) return x;
  if (Array.isArray(x) || x instanceof Float32Array) return Float64Array.from(x as ArrayLike<number>);
  throw new TypeError(`${what} must be a Float64Array (xyz interleaved), got ${kind(x)}`);
}

export function indexArray(x: unknown, what: string): Uint32Array {
  if (x === undefined) return new Uint32Array(0);
  if (x instanceof Uint32Array) return x;
  if (Array.isArray(x)) {
    for (const v of x) {
      if (!Number.isInteger(v) || v < 0 || v > 0xffffffff) throw new TypeError(`${what}: ${v} is not a point index`);
    }
    return Uint32Array.from(x as number[]);
  }
  throw new TypeError(`${what} must be a Uint32Array or an array of indices`);
}

/**
 * Options or an edit with a key nobody reads is refused, not ignored: a TypeError naming it and
 * what `what` takes (a misspelt `maxbytes`, a `seed` for a build that has no random choices).
 */
export function onlyKeys(obj: unknown, allowed: readonly string[], what: string): asserts obj is Record<string, unknown> {
  if (obj === null || typeof obj !== 'object') throw new TypeError(`${what} must be an object, got ${kind(obj)}`);
  for (const k of Object.keys(obj)) {
    if (!allowed.includes(k)) throw new TypeError(`${what}: unknown option '${k}' (it takes ${allowed.join(', ')})`);
  }
}

/** A count argument: a TypeError if not an integer (a string, NaN, 1.5), a RangeError below `min`. */
export function checkCount(v: unknown, what: string, min = 0): asserts v is number {
  if (!Number.isInteger(v)) {
    const got = typeof v === 'number' ? v : typeof v === 'string' ? `the string '${v}'` : kind(v);
    throw new TypeError(`${what} must be ${min > 0 ? 'a positive' : 'a non-negative'} integer, got ${got}`);
  }
  if ((v as number) < min) throw new RangeError(`${what} must be ${min > 0 ? 'a positive' : 'a non-negative'} integer, got ${v}`);
}

export function checkStep(step: unknown, length: number, what = 'step'): asserts step is number {
  if (!Number.isInteger(step)) {
    const got = typeof step === 'string' ? `the string '${step}'` : typeof step === 'object' && step !== null ? 'an object' : String(step);
    throw new TypeError(`${what} must be an integer, got ${got}`);
  }
  if ((step as number) < 0 || (step as number) >= length) {
    throw new RangeError(`${what} ${step} is out of range: this history has steps 0 to ${length - 1}`);
  }
}

/** A string option, checked for its type here (its words are checked once, in the core). */
export function checkWord(v: unknown, what: string, takes: string): asserts v is string {
  if (typeof v !== 'string') throw new TypeError(`${what} must be a string (${takes}), got ${typeof v}`);
}

export function checkBytes(v: unknown): asserts v is number {
  if (typeof v !== 'number') throw new TypeError(`maxBytes must be a number of bytes, got ${typeof v}`);
}

/** A WebAssembly object a handle owns. */
export interface Owned {
  free(): void;
}

const registry = typeof FinalizationRegistry === 'function' ? new FinalizationRegistry<Owned>((inner) => inner.free()) : null;

// Every handle's WebAssembly object, and what to say once it is gone: kept here, not on the
// handle, so that no caller can reach it.
const handles = new WeakMap<object, { inner: Owned | null; gone: string }>();

/** What the package's handle classes share: their WebAssembly object, `free`, and disposal. */
export class Handle {
  constructor(inner: Owned, gone: string) {
    handles.set(this, { inner, gone });
    registry?.register(this, inner, this);
  }
  /** Releases the WebAssembly memory now (also done by the garbage collector eventually). */
  free(): void {
    const h = handles.get(this);
    if (!h?.inner) return;
    registry?.unregister(this);
    h.inner.free();
    h.inner = null;
  }
  [Symbol.dispose](): void {
    this.free();
  }
}

/** A handle's WebAssembly object (of type `T`), or an Error saying it is gone. */
export function live<T extends Owned>(handle: object): T {
  const h = handles.get(handle);
  if (!h?.inner) throw new Error(`ptri: ${h?.gone ?? 'this object has been freed'}`);
  return h.inner as T;
}

/** Takes a handle's WebAssembly object away from it (a finished build): the handle is gone. */
export function take<T extends Owned>(handle: object): T {
  const inner = live<T>(handle);
  registry?.unregister(handle);
  handles.get(handle)!.inner = null;
  return inner;
}

/** The RangeError of a build stopped by its memory budget, carrying what fit under `key`. */
export type BudgetStop<K extends string, H> = RangeError & { readonly budget: true } & Record<K, H>;

/**
 * A built history (or terrain) from `inner`, or the RangeError of a build stopped by its memory
 * budget (the core says so in `budgetError`): its `key` property is what fit.
 */
export function withBudget<W extends Owned & { readonly budgetError: string }, H, K extends string>(inner: W, wrap: (inner: W) => H, key: K): H {
  const msg = inner.budgetError;
  const h = wrap(inner);
  if (msg) {
    const e = new RangeError(`ptri: ${msg}`) as RangeError & { budget: true } & Record<string, unknown>;
    e.budget = true;
    e[key] = h;
    throw e;
  }
  return h;
}

/** A wasm error of a build's memory budget (a RangeError marked `budget: true` by the core's
 * error class, not recognised by its message) as the package's RangeError; the others unchanged. */
export function budgetError(e: unknown): unknown {
  if (!(e instanceof RangeError && (e as RangeError & { budget?: boolean }).budget === true)) return e;
  const r = new RangeError(`ptri: ${e.message}`) as RangeError & { budget: true };
  r.budget = true;
  return r;
}

/** Reads a wasm struct's fields into a frozen object, then frees it. */
export function named<S extends Owned, T>(s: S, read: (s: S) => T): Readonly<T> {
  const out = Object.freeze(read(s));
  s.free();
  return out;
}

/** The fields `keys` of a wasm struct, copied into a frozen plain object; the struct is freed. */
export function fieldsOf<S extends Owned, K extends keyof S>(s: S, keys: readonly K[]): Readonly<Pick<S, K>> {
  return named(s, (s) => Object.fromEntries(keys.map((k) => [k, s[k]])) as Pick<S, K>);
}

/**
 * A list of names the package states as a type, checked against the core's own list once the
 * module is loaded (a name the core adds or drops fails every test at `init`).
 */
export function sameNames(ours: readonly string[], core: string[], what: string): void {
  if (ours.length !== core.length || ours.some((n, i) => n !== core[i])) {
    throw new Error(`ptri: the package's ${what} (${ours.join(', ')}) are not the core's (${core.join(', ')})`);
  }
}

/** @internal The threaded build's job bindings (`jobs.rs`). */
interface JobBindings {
  threadsCount(): number;
  wasmHullJob(xyz: Float64Array, options: single.WasmBuildOptions): RawJob;
  wasmDelaunayJob(xy: Float64Array, history: string, maxBytes: number, threads: number): RawJob;
  wasmTerrainJob(...a: Parameters<WasmModule['wasmBuildTerrain']>): RawJob;
  wasmHullForkJob(history: single.WasmHistory, step: number, edit: single.WasmEdit, threads: number): RawJob;
  wasmDelaunayForkJob(d: single.WasmDelaunay, step: number, add: Float64Array, remove: Uint32Array, maxBytes: number): RawJob;
}
/** @internal A build running on a pool thread (the threaded build's `WasmJob`). */
export type RawJob = Owned & { readonly done: boolean; readonly inserted: number; readonly total: number; cancel(): void; takeHull(): unknown; takeDelaunay(): unknown; takeTerrain(): unknown };

/**
 * What an asynchronous build or fork also takes: `signal` stops it (the promise rejects with the
 * signal's reason, an `AbortError` by default, and what it had built is freed), `onProgress(done,
 * total)` is called on this thread as it moves (the points it has considered, of `total`).
 */
export interface JobOptions {
  signal?: AbortSignal;
  onProgress?: (done: number, total: number) => void;
}

/** @internal `options` without the job's own keys (checked), and those keys. */
export function jobOptions<T extends object>(options: T & JobOptions): { rest: T; signal?: AbortSignal; onProgress?: JobOptions['onProgress'] } {
  if (options === null || typeof options !== 'object') return { rest: options };
  const { signal, onProgress, ...rest } = options;
  if (signal !== undefined && !(typeof AbortSignal !== 'undefined' && signal instanceof AbortSignal)) {
    throw new TypeError(`signal must be an AbortSignal, got ${signal === null ? 'null' : typeof signal}`);
  }
  if (onProgress !== undefined && typeof onProgress !== 'function') throw new TypeError(`onProgress must be a function (done, total), got ${typeof onProgress}`);
  return { rest: rest as T, signal, onProgress };
}

/** @internal Rejects at once (with its reason) if `signal` is aborted already. */
export function notAborted(signal?: AbortSignal): void {
  if (signal?.aborted) throw signal.reason;
}

/** @internal The job bindings while the threaded build's pool runs; null on the single-threaded build. */
export function jobs(): JobBindings | null {
  const m = wasm as unknown as Partial<JobBindings>;
  return m.wasmHullJob && m.threadsCount && m.threadsCount() > 0 ? (m as JobBindings) : null;
}

/** @internal The threads a parallel build asks for by default: 2 with a pool of two or more (its plan and its store), else 1. */
export function parallelThreads(): number {
  const j = jobs();
  return j && j.threadsCount() >= 2 ? 2 : 1;
}

/**
 * @internal Waits, without blocking this thread, for `job` to end, calling `progress(inserted,
 * total)` when it moved (and once at the end); then takes what it built (its error is thrown)
 * and frees the job. Polled: the first look after 1 ms, then every 8 ms at most. `signal`
 * cancels the job and rejects with its reason at once.
 */
export async function settle<T>(job: RawJob, take: (j: RawJob) => T, progress?: (done: number, total: number) => void, signal?: AbortSignal): Promise<T> {
  let wake: (() => void) | null = null;
  const stop = () => {
    job.cancel();
    wake?.();
  };
  signal?.addEventListener('abort', stop, { once: true });
  try {
    let wait = 1;
    let seen = -1;
    while (!job.done) {
      // aborted: its reason at once; the pool thread stops at its next look and drops what it
      // built (freeing this handle leaves the result to the job, which frees it as it ends)
      if (signal?.aborted) throw signal.reason;
      await new Promise<void>((r) => {
        wake = r;
        setTimeout(r, wait);
      });
      wake = null;
      wait = Math.min(8, wait * 2);
      if (progress && !signal?.aborted && job.total > 0 && job.inserted !== seen) {
        seen = job.inserted;
        progress(seen, job.total);
      }
    }
    if (signal?.aborted) throw signal.reason;
    const out = take(job);
    if (progress && job.total > 0 && seen !== job.total) progress(job.total, job.total);
    return out;
  } finally {
    signal?.removeEventListener('abort', stop);
    job.cancel();
    job.free();
  }
}

/**
 * @internal Resolves after the current task (where a parallel build runs on this thread instead);
 * rejects with `signal`'s reason if it is aborted before that task ends or by then.
 */
export async function nextTask(signal?: AbortSignal): Promise<void> {
  notAborted(signal);
  await new Promise((r) => setTimeout(r, 0));
  notAborted(signal);
}

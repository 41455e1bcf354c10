// The threaded build (dist/wasm-mt), chosen at run time as peers ship theirs (ffmpeg.wasm's core-mt,
// tfjs-backend-wasm, onnxruntime-web): Node starts a worker_threads pool; a browser worker starts Web
// Workers when the page is cross-origin isolated (COOP/COEP: shared memory posts); anywhere else the
// single-threaded build loads and `initThreads` says why. After it, the whole API runs on the chosen
// build: the terrain records its versions on a pool thread while the caller inserts.
import { type WasmModule, isNode, loaded, useModule } from './core.js';
import * as core from './core.js';

/** What `initThreads` set up. */
export interface Threads {
  /** The pool's worker threads (0 on the single-threaded build). */
  threads: number;
  /** Whether the threaded build is loaded. */
  threaded: boolean;
  /** Why the single-threaded build was loaded instead, or an empty string. */
  reason: string;
}

export interface ThreadsOptions {
  /** Worker threads in the pool (1 to 64): by default the machine's cores (at most 16). */
  threads?: number;
}

/** The threaded build's glue: the same bindings, its own start-up and the pool's calls. */
type Threaded = Omit<WasmModule, 'initSync'> & {
  initSync(o: { module: WebAssembly.Module }): { memory: WebAssembly.Memory };
  threadsPrepare(n: number): void;
  threadsBuild(): void;
  threadsCount(): number;
};

/** Each pool thread's stack (a multiple of 64 KiB, as wasm-bindgen asks). */
const STACK = 2 << 20;

let started: Promise<Threads> | null = null;

/**
 * Loads the threaded build with a pool of worker threads, or, where threads cannot run, the
 * single-threaded build (the result says which, and why). Call it instead of `init`, before
 * anything is built; later calls return the same promise.
 */
export function initThreads(options: ThreadsOptions = {}): Promise<Threads> {
  if (started) return started;
  const n = options.threads;
  if (n !== undefined && !(Number.isInteger(n) && n >= 1 && n <= 64)) {
    return Promise.reject(new RangeError(`threads must be an integer from 1 to 64, got ${String(n)}`));
  }
  if (loaded() !== 'none') {
    return Promise.reject(new Error('ptri: initThreads must come before init() (the single-threaded build is already loaded)'));
  }
  started = start(n);
  return started;
}

/** The pool's worker threads: 0 before `initThreads` or on the single-threaded build. */
export function threadCount(): number {
  const m = core.wasm as Partial<Threaded>;
  return loaded() === 'threaded' && m.threadsCount ? m.threadsCount() : 0;
}

async function single(reason: string): Promise<Threads> {
  await core.init();
  return { threads: 0, threaded: false, reason };
}

async function start(asked: number | undefined): Promise<Threads> {
  const g = globalThis as { crossOriginIsolated?: boolean; window?: unknown; navigator?: { hardwareConcurrency?: number } };
  if (!isNode) {
    if (g.window !== undefined) return single('a page’s main thread cannot wait for other threads: call initThreads in a Worker');
    if (!g.crossOriginIsolated) return single('the page is not cross-origin isolated (it needs the COOP and COEP headers), so it has no shared memory');
  }
  const glue = new URL('../dist/wasm-mt/ptri_wasm.js', import.meta.url).href;
  const bin = new URL('../dist/wasm-mt/ptri_wasm_bg.wasm', import.meta.url);
  let mt: Threaded;
  let bytes: BufferSource;
  try {
    mt = (await import(/* @vite-ignore */ glue)) as Threaded;
    if (isNode) {
      const fs = 'node:fs/promises';
      const { readFile } = (await import(/* @vite-ignore */ fs)) as { readFile(path: URL): Promise<Uint8Array<ArrayBuffer>> };
      bytes = await readFile(bin);
    } else {
      bytes = await (await fetch(bin)).arrayBuffer();
    }
  } catch (e) {
    return single(`the threaded build could not be loaded (${e instanceof Error ? e.message : String(e)}): run scripts/build-wasm.sh`);
  }
  const cores = isNode ? await nodeCores() : (g.navigator?.hardwareConcurrency ?? 2);
  const n = asked ?? Math.max(1, Math.min(16, cores));
  const module = await WebAssembly.compile(bytes);
  const { memory } = mt.initSync({ module });
  mt.threadsPrepare(n);
  const start = { glue, module, memory, stack: STACK };
  try {
    await Promise.all(Array.from({ length: n }, () => (isNode ? nodeWorker(new URL('./thread-worker.js', import.meta.url), start) : webWorker(start))));
  } catch (e) {
    // nothing runs on the threaded build yet: the single-threaded one serves instead
    return single(`${e instanceof Error ? e.message : String(e)}; running on one thread`);
  }
  // every worker waits for its thread now: rayon starts them and returns once all run
  mt.threadsBuild();
  useModule(mt as unknown as WasmModule, memory, Promise.resolve());
  return { threads: mt.threadsCount(), threaded: true, reason: '' };
}

async function nodeCores(): Promise<number> {
  const os = 'node:os';
  const m = (await import(/* @vite-ignore */ os)) as { availableParallelism?(): number; cpus(): unknown[] };
  return m.availableParallelism ? m.availableParallelism() : m.cpus().length;
}

type Said = { ready: true } | { error: string };

function settle(resolve: () => void, reject: (e: Error) => void): (m: Said) => void {
  return (m) => {
    if ('ready' in m) resolve();
    else reject(new Error(`ptri: a pool thread failed to start: ${m.error}`));
  };
}

async function nodeWorker(url: URL, workerData: unknown): Promise<void> {
  const wt = 'node:worker_threads';
  const { Worker } = (await import(/* @vite-ignore */ wt)) as {
    Worker: new (u: URL, o: { workerData: unknown }) => {
      once(ev: 'message', f: (m: Said) => void): void;
      once(ev: 'error', f: (e: Error) => void): void;
      unref(): void;
    };
  };
  const w = new Worker(url, { workerData });
  // the pool's threads never end: they must not keep the process alive
  w.unref();
  await new Promise<void>((resolve, reject) => {
    w.once('message', settle(resolve, reject));
    w.once('error', reject);
  });
}

function webWorker(start: unknown): Promise<void> {
  // written out as bundlers look for it (Vite, webpack): the worker is bundled as a worker of its own
  const w = new Worker(new URL('./thread-worker.js', import.meta.url), { type: 'module' });
  w.postMessage(start);
  return new Promise<void>((resolve, reject) => {
    w.onmessage = (e: MessageEvent<Said>) => settle(resolve, reject)(e.data);
    w.onerror = (e) => reject(new Error(`ptri: a pool thread failed to start: ${e.message}`));
  });
}

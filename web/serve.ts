// What the pages' workers share: the library loaded once and announced, each request handled with
// its failure answered as an error the page shows (in words: a WebAssembly trap says it is a bug).
import { init, initThreads, type Threads } from '../js/index.js';

export const post = (m: unknown, transfer: Transferable[] = []) => (self as unknown as Worker).postMessage(m, transfer);

/** An error as words for a person. */
export const words = (e: unknown) =>
  e instanceof WebAssembly.RuntimeError
    ? `the library stopped on an internal error (a bug, please report it; reload the page to go on): ${e.message}`
    : (e instanceof Error ? e.message : String(e)).replace(/^ptri: /, '');

/**
 * Loads the library with `load` (by default the single-threaded build; the hull's and the
 * terrain's workers ask for threads), posting `ready`, then handles each message; `fail` makes a failure's reply.
 */
export function serve<M extends { type: string }>(handle: (m: M) => Promise<void> | void, fail: (m: M, message: string) => unknown, load: () => Promise<unknown> = init): void {
  load().then(
    () => post({ type: 'ready' }),
    (e: unknown) => post({ type: 'error', during: 'build', message: `the WebAssembly module did not load: ${words(e)}` }),
  );
  self.onmessage = (ev: MessageEvent<M>) => {
    const m = ev.data;
    Promise.resolve()
      .then(() => handle(m))
      .catch((e: unknown) => post(fail(m, words(e))));
  };
}

let withPool: Promise<Threads> | null = null;
/**
 * The threaded build with a pool of one thread where the page is cross-origin isolated (that
 * thread writes a build's persistent store while the worker plans each step), else the
 * single-threaded one and why; loaded once.
 */
export function loadWithPool(): Promise<Threads> {
  withPool ??= self.crossOriginIsolated
    ? initThreads({ threads: 1 })
    : init().then(() => ({ threads: 0, threaded: false, reason: 'the page is not cross-origin isolated (no COOP/COEP headers), so it has no shared memory' }));
  return withPool;
}

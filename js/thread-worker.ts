// One thread of the threaded build's pool (`initThreads`): instantiates the threaded module over the
// page's or process's shared memory, says it is ready, then runs one of rayon's threads for as long
// as the module lives. The same file serves Node's worker_threads and browsers' Web Workers.

/** What the pool sends each worker. */
interface Start {
  glue: string;
  module: WebAssembly.Module;
  memory: WebAssembly.Memory;
  stack: number;
}

interface Threaded {
  initSync(o: { module: WebAssembly.Module; memory: WebAssembly.Memory; thread_stack_size: number }): unknown;
  threadsWork(): void;
}

type Say = (m: { ready: true } | { error: string }) => void;

async function run(d: Start, say: Say): Promise<void> {
  try {
    const mt = (await import(/* @vite-ignore */ d.glue)) as Threaded;
    mt.initSync({ module: d.module, memory: d.memory, thread_stack_size: d.stack });
    say({ ready: true });
    mt.threadsWork();
  } catch (e) {
    say({ error: e instanceof Error ? e.message : String(e) });
  }
}

const nodeProcess = (globalThis as { process?: { versions?: { node?: string } } }).process;
// no top-level await: bundlers' default worker format (Vite's iife) has none
if (nodeProcess?.versions?.node) {
  const wt = 'node:worker_threads';
  void (import(/* @vite-ignore */ wt) as Promise<{ workerData: Start; parentPort: { postMessage(m: unknown): void } }>).then(({ workerData, parentPort }) =>
    run(workerData, (m) => parentPort.postMessage(m)),
  );
} else {
  const scope = globalThis as unknown as { onmessage: ((e: MessageEvent<Start>) => void) | null; postMessage(m: unknown): void };
  scope.onmessage = (e) => {
    scope.onmessage = null;
    void run(e.data, (m) => scope.postMessage(m));
  };
}

export {};

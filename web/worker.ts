// The construction runs here, off the main thread: builds and forks are advanced a chunk of steps
// at a time and their records streamed to the page, which shows and scrubs the steps made so far.
import { History, init, points, startHull, type Construction, type DistributionName } from '../js/index.js';
import type { Reply, Request, WireStep } from './protocol';

const histories = new Map<number, History>();
let nextLocal = 1;

function post(r: Reply, transfer: Transferable[] = []): void {
  (self as unknown as Worker).postMessage(r, transfer);
}

function wire(steps: { light: number; removed: Uint32Array; added: Uint32Array }[]): { steps: WireStep[]; transfer: Transferable[] } {
  const transfer: Transferable[] = [];
  const out = steps.map((s) => {
    transfer.push(s.removed.buffer, s.added.buffer);
    return { light: s.light, removed: s.removed, added: s.added };
  });
  return { steps: out, transfer };
}

/** Streams `c`'s steps to the page, then keeps its history. `parent` is the page's name for the
 * future it forks from; the fork step and summary are the library's. */
async function run(local: number, c: Construction, parent: number | null): Promise<void> {
  const points = c.points;
  const total = points.length / 3;
  const base = c.baseFaces;
  post({ type: 'started', local, points, parent, forkStep: c.parent?.step ?? 0, summary: c.editSummary, base }, [points.buffer, base.buffer]);
  const chunk = 2000;
  let lastPost = 0;
  let warning: string | undefined;
  for (;;) {
    let taken: number;
    try {
      taken = c.advance(chunk);
    } catch (e) {
      // the memory budget: keep the steps that fit, scrubbable, and say why it stopped
      if (!(e instanceof RangeError)) throw e;
      warning = e.message;
      const r = c.takeRecords();
      const { steps, transfer } = wire(r.steps);
      post({ type: 'steps', local, first: r.first, steps, pending: c.pendingCount, total }, transfer);
      break;
    }
    const now = performance.now();
    if (c.done || now - lastPost > 50) {
      const r = c.takeRecords();
      const { steps, transfer } = wire(r.steps);
      post({ type: 'steps', local, first: r.first, steps, pending: c.pendingCount, total }, transfer);
      lastPost = now;
      await new Promise((res) => setTimeout(res, 0)); // let requests in
    }
    if (c.done || taken === 0) break;
  }
  const h = warning === undefined ? c.finish() : c.finishHere();
  histories.set(local, h);
  const s0 = h.snapshot(0);
  const faces = h.snapshot(h.length - 1).faceCount;
  post({ type: 'done', local, id: h.id, parent, forkStep: h.parent?.step ?? 0, summary: h.editSummary, length: h.length, faces, stats: { ...h.stats }, memoryBytes: h.memoryBytes, version0: s0.indices, warning });
}

async function handle(m: Request): Promise<void> {
  await init();
  switch (m.type) {
    case 'build': {
      const pts = m.points ?? points(m.dist as DistributionName, m.n, m.seed);
      const c = startHull(pts, { seed: m.seed, history: 'full' });
      await run(nextLocal++, c, null);
      break;
    }
    case 'fork': {
      const h = histories.get(m.local);
      if (!h) throw new Error(`no future ${m.local}`);
      await run(nextLocal++, h.forkStart(m.step, m.edit), m.local);
      break;
    }
    case 'states': {
      const h = histories.get(m.local);
      if (!h) return;
      const s = h.snapshot(Math.min(m.step, h.length - 1));
      post({ type: 'states', local: m.local, step: s.stepNumber, states: s.states, pendingFaces: s.pendingFaces, faceCount: s.faceCount }, [
        s.states.buffer,
        s.pendingFaces.buffer,
      ]);
      break;
    }
    case 'counters': {
      const h = histories.get(m.local);
      if (!h) return;
      const c = h.stepCounters;
      post({ type: 'counters', local: m.local, planeSideTests: c.planeSideTests, keyComparisons: c.keyComparisons });
      break;
    }
  }
}

self.onmessage = (ev: MessageEvent<Request>) => {
  handle(ev.data).catch((e: unknown) => post({ type: 'error', message: e instanceof Error ? e.message : String(e) }));
};

// The construction runs here, off the main thread: builds and forks are advanced a chunk of steps
// at a time and their records streamed to the page, which shows and scrubs the steps made so far.
import { History, init, points, startHull, type Construction, type DistributionName, type Edit } from '../js/index.js';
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

async function run(local: number, c: Construction, total: number, parent: number | null, forkStep: number, summary: string): Promise<void> {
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
  post({ type: 'done', local, id: h.id, parent, forkStep, summary, length: h.length, faces, stats: { ...h.stats }, memoryBytes: h.memoryBytes, version0: s0.indices, warning });
}

async function handle(m: Request): Promise<void> {
  await init();
  switch (m.type) {
    case 'build': {
      const pts = m.points ?? points(m.dist as DistributionName, m.n, m.seed);
      const local = nextLocal++;
      const c = startHull(pts, { seed: m.seed, history: 'full' });
      post({ type: 'started', local, points: pts.slice(), parent: null, forkStep: 0, summary: 'root', base: c.baseFaces });
      await run(local, c, pts.length / 3, null, 0, 'root');
      break;
    }
    case 'fork': {
      const h = histories.get(m.local);
      if (!h) throw new Error(`no future ${m.local}`);
      const edit: Edit = {};
      if (m.addPoints) edit.addPoints = m.addPoints;
      if (m.removePoints) edit.removePoints = m.removePoints;
      if (m.moveIndices && m.movePositions) edit.movePoints = { indices: m.moveIndices, positions: m.movePositions };
      if (m.reseed !== undefined) edit.reseed = m.reseed;
      const c = h.forkStart(m.step, edit);
      const local = nextLocal++;
      const summary = describe(edit);
      const base = h.points;
      const all = new Float64Array(base.length + (m.addPoints?.length ?? 0));
      all.set(base);
      if (m.addPoints) all.set(m.addPoints, base.length);
      m.moveIndices?.forEach((i, k) => all.set(m.movePositions!.subarray(3 * k, 3 * k + 3), 3 * i));
      post({ type: 'started', local, points: all, parent: m.local, forkStep: m.step, summary, base: c.baseFaces });
      await run(local, c, all.length / 3, m.local, m.step, summary);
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

function describe(e: Edit): string {
  const parts: string[] = [];
  if (e.addPoints) parts.push(`+${e.addPoints.length / 3} points`);
  if (e.removePoints) parts.push(`-${e.removePoints.length} points`);
  if (e.movePoints) parts.push(`${e.movePoints.indices.length} moved`);
  if (e.reseed !== undefined) parts.push(`reseed ${e.reseed}`);
  return parts.length ? parts.join(', ') : 'no change';
}

self.onmessage = (ev: MessageEvent<Request>) => {
  handle(ev.data).catch((e: unknown) => post({ type: 'error', message: e instanceof Error ? e.message : String(e) }));
};

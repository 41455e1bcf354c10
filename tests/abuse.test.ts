// The JS API under abuse: random sequences of calls (good and bad arguments, use after free,
// double frees, budgets, edits with NaN, terrains of odd shapes) against a model of what is live.
// After every call: nothing trapped (no WebAssembly.RuntimeError), every failure is an Error with
// a message, every live version reads exactly as it did when it was made, and the module still
// builds. Concurrent workers: two worker threads build at once, each the same hull as here.
import { Worker } from 'node:worker_threads';
import { fileURLToPath } from 'node:url';
import fc from 'fast-check';
import { beforeAll, describe, expect, it } from 'vitest';
import {
  buildHull,
  buildTerrain,
  init,
  points,
  startHull,
  startTerrain,
  type Construction,
  type History,
  type TerrainBuild,
  type TerrainHistory,
} from '../js/index.js';

beforeAll(async () => {
  await init();
});

/** What a live object must still read: a few versions, copied when it was made. */
interface LiveHull {
  h: History;
  freed: boolean;
  seen: Map<number, string>;
}
interface LiveTerrain {
  t: TerrainHistory;
  freed: boolean;
  seen: Map<number, string>;
}

const key = (a: ArrayLike<number>) => Array.from(a).join(',');

function remember(h: History): LiveHull {
  const seen = new Map<number, string>();
  for (const s of new Set([0, h.length >> 1, h.length - 1])) seen.set(s, key(h.snapshot(s).indices));
  return { h, freed: false, seen };
}

function rememberTerrain(t: TerrainHistory): LiveTerrain {
  const seen = new Map<number, string>();
  for (const k of new Set([0, t.length >> 1, t.length - 1])) seen.set(k, key(t.version(k).indices));
  return { t, freed: false, seen };
}

// arguments a careless caller passes: fine ones and every kind of wrong one
const anyStep = fc.oneof(
  fc.nat(40),
  fc.constantFrom(-1, 1.5, NaN, Infinity, -Infinity, 2 ** 32, Number.MAX_SAFE_INTEGER),
  fc.constantFrom('1', null, undefined, {}) as fc.Arbitrary<unknown>,
);
const dist = fc.constantFrom('on-sphere', 'in-ball', 'bord-heavy', 'eq-heavy', 'pol-heavy');
const historyOpt = fc.constantFrom('full', 'none', 'every:3', 'every:0', 'every:x', 'sometimes', 7 as unknown as string);
const edit = fc.record(
  {
    addPoints: fc.array(fc.oneof(fc.double({ min: -3, max: 3, noNaN: true }), fc.constantFrom(NaN, Infinity, 1e300)), { maxLength: 12 }),
    removePoints: fc.array(fc.oneof(fc.nat(60), fc.constantFrom(-1, 2 ** 32, 0.5)), { maxLength: 4 }),
    reseed: fc.oneof(fc.nat(), fc.constantFrom(-1, NaN)),
  },
  { requiredKeys: [] },
);

type Op =
  | { op: 'build'; dist: string; n: number; seed: number; history: string; maxBytes: number }
  | { op: 'buildRaw'; coords: number[] }
  | { op: 'start'; n: number; steps: unknown[]; end: 'finish' | 'finishHere' | 'free' | 'twice' }
  | { op: 'snapshot' | 'verify'; i: number; step: unknown }
  | { op: 'diff'; i: number; a: unknown; b: unknown }
  | { op: 'fork'; i: number; step: unknown; edit: object }
  | { op: 'forkStart'; i: number; step: unknown; edit: object; steps: number }
  | { op: 'union'; i: number; j: number; a: unknown; b: unknown }
  | { op: 'free'; i: number }
  | { op: 'terrain'; w: number; h: number; extra: number; bad: number; maxError: number; maxPoints: number; maxBytes: number }
  | { op: 'terrainRead'; i: number; how: 'meshAt' | 'meshAtError' | 'version' | 'export'; arg: unknown; format: string }
  | { op: 'terrainStep'; w: number; steps: unknown[]; end: 'finish' | 'free' | 'twice' }
  | { op: 'terrainFree'; i: number };

const ops: fc.Arbitrary<Op> = fc.oneof(
  // mostly good builds, so that there is much to read, fork and free
  fc.record({
    op: fc.constant('build' as const),
    dist,
    n: fc.integer({ min: 4, max: 300 }),
    seed: fc.nat(1000),
    history: fc.constantFrom('full', 'every:3'),
    maxBytes: fc.constant(Infinity),
  }),
  fc.record({
    op: fc.constant('build' as const),
    dist,
    n: fc.oneof(fc.nat(300), fc.constantFrom(-1, 2.5)),
    seed: fc.nat(1000),
    history: historyOpt,
    maxBytes: fc.oneof(fc.constant(Infinity), fc.constantFrom(1, 5000, 0, -1, NaN)),
  }),
  fc.record({ op: fc.constant('buildRaw' as const), coords: fc.array(fc.oneof(fc.double({ min: -1, max: 1, noNaN: true }), fc.constantFrom(NaN, -Infinity, 2 ** -1070, 2 ** 1000)), { maxLength: 40 }) }),
  fc.record({ op: fc.constant('start' as const), n: fc.nat(200), steps: fc.array(anyStep, { maxLength: 4 }), end: fc.constantFrom('finish' as const, 'finishHere' as const, 'free' as const, 'twice' as const) }),
  fc.record({ op: fc.constantFrom('snapshot' as const, 'verify' as const), i: fc.nat(), step: anyStep }),
  fc.record({ op: fc.constant('diff' as const), i: fc.nat(), a: anyStep, b: anyStep }),
  fc.record({ op: fc.constant('fork' as const), i: fc.nat(), step: anyStep, edit }),
  fc.record({ op: fc.constant('forkStart' as const), i: fc.nat(), step: anyStep, edit, steps: fc.nat(30) }),
  fc.record({ op: fc.constant('union' as const), i: fc.nat(), j: fc.nat(), a: anyStep, b: anyStep }),
  fc.record({ op: fc.constant('free' as const), i: fc.nat() }),
  fc.record({
    op: fc.constant('terrain' as const),
    w: fc.nat(24),
    h: fc.nat(24),
    extra: fc.constantFrom(0, 0, 0, 1, -1),
    bad: fc.constantFrom(0, 0, 1, 2),
    maxError: fc.oneof(fc.double({ min: 0, max: 5, noNaN: true }), fc.constantFrom(-1, NaN)),
    maxPoints: fc.oneof(fc.constant(Infinity), fc.nat(100), fc.constantFrom(2.5, -3)),
    maxBytes: fc.oneof(fc.constant(Infinity), fc.constantFrom(1000, 0)),
  }),
  fc.record({ op: fc.constant('terrainRead' as const), i: fc.nat(), how: fc.constantFrom('meshAt' as const, 'meshAtError' as const, 'version' as const, 'export' as const), arg: anyStep, format: fc.constantFrom('obj', 'stl', 'ply', 'glb', 'gif') }),
  fc.record({ op: fc.constant('terrainStep' as const), w: fc.integer({ min: 2, max: 30 }), steps: fc.array(anyStep, { maxLength: 4 }), end: fc.constantFrom('finish' as const, 'free' as const, 'twice' as const) }),
  fc.record({ op: fc.constant('terrainFree' as const), i: fc.nat() }),
);

function heightsOf(w: number, h: number, bad: number, extra: number): Float64Array {
  const a = new Float64Array(Math.max(0, w * h + extra));
  for (let i = 0; i < a.length; i++) a[i] = Math.sin(i * 0.7) * 10 + (i % 7);
  if (bad === 1 && a.length > 0) a[a.length >> 1] = NaN; // NODATA: fine
  if (bad === 2 && a.length > 0) a[0] = Infinity; // an error
  return a;
}

/** Calls made, and how many failed (with an Error), over the whole property. */
const tally = { ok: 0, failed: 0, checks: 0 };

/** Runs one call: it returns, or throws an Error with a message; a trap fails the test. */
function attempt<T>(f: () => T): T | undefined {
  try {
    const r = f();
    tally.ok++;
    return r;
  } catch (e) {
    tally.failed++;
    expect(e).toBeInstanceOf(Error);
    expect(e).not.toBeInstanceOf(WebAssembly.RuntimeError);
    expect((e as Error).message.length).toBeGreaterThan(5);
    return undefined;
  }
}

function run(seq: Op[]): void {
  const hulls: LiveHull[] = [];
  const terrains: LiveTerrain[] = [];
  const pick = <T>(xs: T[], i: number) => (xs.length ? xs[i % xs.length] : undefined);
  const keep = (h: History | undefined) => {
    if (h) hulls.push(remember(h));
  };
  for (const o of seq) {
    switch (o.op) {
      case 'build':
        keep(attempt(() => buildHull(points(o.dist as 'on-sphere', o.n, o.seed), { seed: o.seed, history: o.history as 'full', maxBytes: o.maxBytes })));
        break;
      case 'buildRaw':
        keep(attempt(() => buildHull(Float64Array.from(o.coords))));
        break;
      case 'start': {
        const c = attempt(() => startHull(points('on-sphere', o.n, 3))) as Construction | undefined;
        if (!c) break;
        for (const s of o.steps) attempt(() => c.advance(s as number));
        if (o.end === 'free') c.free();
        else if (o.end === 'twice') {
          keep(attempt(() => c.finish()));
          attempt(() => c.finish());
          attempt(() => c.advance(1));
          c.free();
        } else keep(attempt(() => (o.end === 'finish' ? c.finish() : c.finishHere())));
        break;
      }
      case 'snapshot':
      case 'verify': {
        const l = pick(hulls, o.i);
        if (!l) break;
        const r = attempt(() => (o.op === 'snapshot' ? l.h.snapshot(o.step as number).faceCount : l.h.verify(o.step as number)));
        if (l.freed) expect(r).toBeUndefined();
        break;
      }
      case 'diff': {
        const l = pick(hulls, o.i);
        if (l) attempt(() => l.h.diff(o.a as number, o.b as number));
        break;
      }
      case 'fork': {
        const l = pick(hulls, o.i);
        if (l) keep(attempt(() => l.h.fork(o.step as number, o.edit)));
        break;
      }
      case 'forkStart': {
        const l = pick(hulls, o.i);
        const c = l && (attempt(() => l.h.forkStart(o.step as number, o.edit)) as Construction | undefined);
        if (c) {
          attempt(() => c.advance(o.steps));
          keep(attempt(() => c.finish()));
        }
        break;
      }
      case 'union': {
        const a = pick(hulls, o.i);
        const b = pick(hulls, o.j);
        if (a && b) keep(attempt(() => a.h.union(o.a as number, b.h, o.b as number)));
        break;
      }
      case 'free': {
        const l = pick(hulls, o.i);
        if (l) {
          l.h.free();
          l.h.free(); // twice: harmless
          l.freed = true;
        }
        break;
      }
      case 'terrain': {
        const t = attempt(() => buildTerrain(heightsOf(o.w, o.h, o.bad, o.extra), o.w, o.h, { maxError: o.maxError, maxPoints: o.maxPoints, maxBytes: o.maxBytes }));
        if (t) terrains.push(rememberTerrain(t));
        break;
      }
      case 'terrainRead': {
        const l = pick(terrains, o.i);
        if (!l) break;
        const r = attempt(() => {
          if (o.how === 'export') return l.t.export(o.arg as number, o.format as 'obj');
          return l.t[o.how](o.arg as number);
        });
        if (l.freed) expect(r).toBeUndefined();
        break;
      }
      case 'terrainStep': {
        const b = attempt(() => startTerrain(heightsOf(o.w, o.w, 0, 0), o.w, o.w, { maxError: 0.1 })) as TerrainBuild | undefined;
        if (!b) break;
        for (const s of o.steps) attempt(() => b.advance(s as number));
        if (o.end === 'free') {
          b.free();
          b.free();
          attempt(() => b.advance(1));
        } else {
          const t = attempt(() => b.finish());
          if (t) terrains.push(rememberTerrain(t));
          if (o.end === 'twice') attempt(() => b.finish());
        }
        break;
      }
      case 'terrainFree': {
        const l = pick(terrains, o.i);
        if (l) {
          l.t.free();
          l.freed = true;
        }
        break;
      }
    }
    // every live version as it was made
    for (const l of hulls) {
      if (l.freed) continue;
      for (const [s, k] of l.seen) expect(key(l.h.snapshot(s).indices)).toBe(k);
      tally.checks++;
    }
    for (const l of terrains) {
      if (l.freed) continue;
      for (const [s, k] of l.seen) expect(key(l.t.version(s).indices)).toBe(k);
    }
  }
  // and the module still builds
  const h = buildHull(points('in-ball', 500, 9));
  expect(h.verify(h.length - 1)).toBe(true);
  h.free();
  for (const l of hulls) l.h.free();
  for (const l of terrains) l.t.free();
}

describe('the JS API under random call sequences', () => {
  it('never traps, fails only with Errors, and never changes a live version', () => {
    fc.assert(fc.property(fc.array(ops, { minLength: 10, maxLength: 30 }), (seq) => run(seq)), { numRuns: Number(process.env.PTRI_ABUSE_RUNS ?? 60), seed: Number(process.env.PTRI_ABUSE_SEED ?? 20261215) });
    // both paths were exercised, and live versions were re-read many times
    expect(tally.ok).toBeGreaterThan(200);
    expect(tally.failed).toBeGreaterThan(100);
    expect(tally.checks).toBeGreaterThan(500);
    console.log(`abuse: ${tally.ok} calls returned, ${tally.failed} failed with an Error, ${tally.checks} live histories re-read`);
  }, 120_000);

  it('builds in two workers at once, each the hull built here', async () => {
    const script = `
      const { parentPort, workerData } = require('node:worker_threads');
      import(workerData.lib).then(async (m) => {
        await m.init();
        const h = m.buildHull(m.points('on-sphere', 3000, workerData.seed), { seed: 2 });
        const s = h.snapshot(h.length - 1);
        parentPort.postMessage({ length: h.length, indices: Array.from(s.indices) });
      }).catch((e) => parentPort.postMessage({ error: String(e) }));`;
    const lib = new URL('../js/index.js', import.meta.url).href;
    const go = (seed: number) =>
      new Promise<{ length: number; indices: number[]; error?: string }>((resolve, reject) => {
        const w = new Worker(script, { eval: true, workerData: { lib, seed } });
        w.once('message', (m) => {
          void w.terminate();
          resolve(m);
        });
        w.once('error', reject);
      });
    const [a, b] = await Promise.all([go(5), go(6)]);
    for (const [r, seed] of [[a, 5], [b, 6]] as const) {
      expect(r.error).toBeUndefined();
      const h = buildHull(points('on-sphere', 3000, seed), { seed: 2 });
      expect(r.length).toBe(h.length);
      expect(r.indices).toEqual(Array.from(h.snapshot(h.length - 1).indices));
      h.free();
    }
    expect(fileURLToPath(lib)).toMatch(/index\.js$/);
  }, 60_000);
});

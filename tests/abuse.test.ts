// The JS API under abuse: random sequences of calls (good and bad arguments, use after free,
// double frees, budgets, edits with NaN, terrains of odd shapes) against a model of what is live.
// Each call is held to what its arguments call for (an oracle worked out from them alone): a
// call with nothing wrong must succeed (and what it builds verify), a bad one must throw the
// error class and message its bad argument names; nothing traps; every live version reads exactly
// as it did when it was made; and the module still builds. Concurrent workers: two worker threads build at once, each the same hull as here.
import { Worker } from 'node:worker_threads';
import { fileURLToPath } from 'node:url';
import fc from 'fast-check';
import { beforeAll, describe, expect, it } from 'vitest';
import {
  buildDelaunay,
  buildHull,
  buildTerrain,
  init,
  points,
  startHull,
  startTerrain,
  type Construction,
  type DelaunayHistory,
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
  length: number;
  dim: number;
  freed: boolean;
  seen: Map<number, string>;
}
interface LiveTerrain {
  t: TerrainHistory;
  length: number;
  freed: boolean;
  seen: Map<number, string>;
}

interface LiveDelaunay {
  d: DelaunayHistory;
  length: number;
  dim: number;
  freed: boolean;
  seen: Map<number, string>;
}

const key = (a: ArrayLike<number>) => Array.from(a).join(',');

function rememberDelaunay(d: DelaunayHistory): LiveDelaunay {
  const seen = new Map<number, string>();
  if (d.dimension === 2) for (const k of new Set([0, d.length >> 1, d.length - 1])) seen.set(k, key(d.snapshot(k).triangles));
  return { d, length: d.length, dim: d.dimension, freed: false, seen };
}

function remember(h: History): LiveHull {
  const seen = new Map<number, string>();
  for (const s of new Set([0, h.length >> 1, h.length - 1])) seen.set(s, key(h.snapshot(s).indices));
  return { h, length: h.length, dim: h.dimension, freed: false, seen };
}

function rememberTerrain(t: TerrainHistory): LiveTerrain {
  const seen = new Map<number, string>();
  for (const k of new Set([0, t.length >> 1, t.length - 1])) seen.set(k, key(t.version(k).indices));
  return { t, length: t.length, freed: false, seen };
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
  | { op: 'terrainFree'; i: number }
  | { op: 'delaunay'; coords: number[]; history: string }
  | { op: 'delaunayRead'; i: number; how: 'snapshot' | 'verify' | 'pending'; step: unknown }
  | { op: 'delaunayFork'; i: number; step: unknown; edit: { addPoints?: number[]; removePoints?: number[] } }
  | { op: 'delaunayFree'; i: number };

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
  // the Delaunay history: lattice points mostly (duplicates, collinear runs), a bad value now and then
  fc.record({
    op: fc.constant('delaunay' as const),
    coords: fc.array(fc.oneof(fc.integer({ min: -4, max: 4 }), fc.double({ min: -5, max: 5, noNaN: true }), fc.constantFrom(NaN, Infinity, 1e300)), { maxLength: 60 }),
    history: fc.constantFrom('full', 'full', 'every:2', 'none', 'every:0'),
  }),
  fc.record({ op: fc.constant('delaunayRead' as const), i: fc.nat(), how: fc.constantFrom('snapshot' as const, 'verify' as const, 'pending' as const), step: anyStep }),
  fc.record({
    op: fc.constant('delaunayFork' as const),
    i: fc.nat(),
    step: anyStep,
    edit: fc.record(
      {
        addPoints: fc.array(fc.oneof(fc.integer({ min: -6, max: 6 }), fc.constantFrom(NaN, 0.5)), { maxLength: 9 }),
        removePoints: fc.array(fc.oneof(fc.nat(40), fc.constantFrom(-1, 0.5)), { maxLength: 3 }),
      },
      { requiredKeys: [] },
    ),
  }),
  fc.record({ op: fc.constant('delaunayFree' as const), i: fc.nat() }),
);

function heightsOf(w: number, h: number, bad: number, extra: number): Float64Array {
  const a = new Float64Array(Math.max(0, w * h + extra));
  for (let i = 0; i < a.length; i++) a[i] = Math.sin(i * 0.7) * 10 + (i % 7);
  if (bad === 1 && a.length > 0) a[a.length >> 1] = NaN; // NODATA: fine
  if (bad === 2 && a.length > 0) a[0] = Infinity; // an error
  return a;
}

/** Calls made, and how many failed (with the error they should), over the whole property. */
const tally = { ok: 0, failed: 0, checks: 0 };

// What a call must do, worked out from its arguments alone (the oracle): succeed, or fail with one
// of the errors its bad arguments name (exact class, message pattern); `budget`: a build under a
// finite memory budget may also stop with the budget's RangeError.
type Bad = [ErrorConstructor, RegExp];
type Want = { bad: Bad[]; budget?: boolean };
const OK: Want = { bad: [] };
const FREED: Want = { bad: [[Error, /has been (finished or )?freed/]] };
const LOWER: Want = { bad: [[Error, /lower-dimensional/]] };
const bad = (...b: Bad[]): Want => ({ bad: b });
/** The first of `wants` with a failure (the order the library checks them in), else OK. */
const first = (...wants: Want[]): Want => wants.find((w) => w.bad.length > 0) ?? { bad: [], budget: wants.some((w) => w.budget) };
/** All of `wants`' failures (checked in one place, in an order not promised). */
const any = (...wants: Want[]): Want => ({ bad: wants.flatMap((w) => w.bad), budget: wants.some((w) => w.budget) });

const integer = (v: unknown): v is number => typeof v === 'number' && Number.isInteger(v);
function stepWant(v: unknown, length: number, what = 'step'): Want {
  if (!integer(v)) return bad([TypeError, new RegExp(`${what} must be an integer`)]);
  return v < 0 || v >= length ? bad([RangeError, /is out of range/]) : OK;
}
function countWant(v: unknown, what: string, min = 0): Want {
  if (!integer(v)) return bad([TypeError, new RegExp(`${what} must be a`)]);
  return v < min ? bad([RangeError, new RegExp(`${what} must be a`)]) : OK;
}
function historyWant(h: unknown): Want {
  if (typeof h !== 'string') return bad([TypeError, /history must be a string/]);
  return h === 'full' || h === 'none' || /^every:[1-9][0-9]*$/.test(h) ? OK : bad([TypeError, /history '.*': expected/]);
}
function budgetWant(b: number): Want {
  if (!(b > 0)) return bad([RangeError, /maxBytes must be a positive number/]);
  return b === Infinity ? OK : { bad: [], budget: true };
}
/** Coordinates' failures: a length not a multiple of `dim`, a non-finite value (every finite
 * coordinate is accepted, however wide the set). */
function coordsWant(c: number[], what = 'points'): Want {
  const out: Bad[] = [];
  if (c.length % 3 !== 0) out.push([RangeError, new RegExp(`${what}: length ${c.length} is not a multiple of 3`)]);
  if (c.some((x) => !Number.isFinite(x))) out.push([RangeError, /non-finite/]);
  return { bad: out };
}
/** 2D coordinates' failures (xy pairs). */
function coords2Want(c: number[], what: string): Want {
  const out: Bad[] = [];
  if (c.length % 2 !== 0) out.push([RangeError, new RegExp(`${what} has ${c.length} numbers; xy pairs need an even count`)]);
  if (c.some((x) => !Number.isFinite(x))) out.push([RangeError, /non-finite/]);
  return { bad: out };
}
const NO_TRIANGLE: Want = bad([Error, /has no triangle/]);
const isIndex = (v: unknown) => integer(v) && v >= 0 && v <= 0xffffffff;
/** An edit's argument types (checked by the facade, before anything else of the edit). */
const editTypesWant = (e: { removePoints?: number[] }): Want => ((e.removePoints ?? []).some((v) => !isIndex(v)) ? bad([TypeError, /removePoints: .* is not a point index/]) : OK);
/** An edit of version `step` of `h` (a valid step of a polytope, the types right). */
function editWant(h: History, step: number, e: { addPoints?: number[]; removePoints?: number[]; reseed?: number }): Want {
  const rm = e.removePoints ?? [];
  const states = h.snapshot(step).states;
  const out: Bad[] = [...coordsWant(e.addPoints ?? [], 'addPoints').bad];
  if (rm.some((i) => !(states[i] === 0))) out.push([RangeError, /is not pending/]);
  if (new Set(rm).size !== rm.length) out.push([RangeError, /named twice/]);
  if (e.reseed !== undefined && !(integer(e.reseed) && e.reseed >= 0)) out.push([RangeError, /seed .* must be an integer/]);
  return { bad: out };
}

/** Runs one call, held to `want`: it returns (when nothing is wrong with its arguments), or throws
 * the error its arguments call for; never a trap. */
function attempt<T>(want: Want, what: string, f: () => T): T | undefined {
  let r: T;
  try {
    r = f();
  } catch (e) {
    expect(e, what).not.toBeInstanceOf(WebAssembly.RuntimeError);
    const err = e as Error;
    const budget = want.budget && err.constructor === RangeError && /out of memory budget/.test(err.message);
    const named = want.bad.some(([C, re]) => err.constructor === C && re.test(err.message));
    if (!budget && !named) {
      const wanted = want.bad.length ? `one of ${want.bad.map(([C, re]) => `${C.name} ${re}`).join(', ')}` : 'success';
      throw new Error(`${what}: ${err.constructor.name} "${err.message}", but the arguments call for ${wanted}`);
    }
    tally.failed++;
    return undefined;
  }
  if (want.bad.length) throw new Error(`${what}: returned, but the arguments call for one of ${want.bad.map(([C, re]) => `${C.name} ${re}`).join(', ')}`);
  tally.ok++;
  return r;
}

const str = (v: unknown) => (typeof v === 'string' ? `'${v}'` : typeof v === 'object' && v !== null ? JSON.stringify(v) : String(v));
const heightsWant = (o: { w: number; h: number; extra: number; bad: number }): Want => {
  const n = Math.max(0, o.w * o.h + o.extra);
  return first(countWant(o.w, 'width', 1), countWant(o.h, 'height', 1), n !== o.w * o.h ? bad([RangeError, /heights has \d+ values/]) : OK);
};

function run(seq: Op[]): void {
  const hulls: LiveHull[] = [];
  const terrains: LiveTerrain[] = [];
  const delaunays: LiveDelaunay[] = [];
  const pick = <T>(xs: T[], i: number) => (xs.length ? xs[i % xs.length] : undefined);
  const keep = (h: History | undefined) => {
    if (h) hulls.push(remember(h));
  };
  const polytope = (l: LiveHull) => l.dim === 3;
  for (const o of seq) {
    switch (o.op) {
      case 'build': {
        const n = countWant(o.n, 'n');
        const want = first(n, any(historyWant(o.history), budgetWant(o.maxBytes)));
        keep(attempt(want, `buildHull(${o.dist}, n ${o.n}, history ${str(o.history)}, maxBytes ${o.maxBytes})`, () => buildHull(points(o.dist as 'on-sphere', o.n, o.seed), { seed: o.seed, history: o.history as 'full', maxBytes: o.maxBytes })));
        break;
      }
      case 'buildRaw':
        keep(attempt(coordsWant(o.coords), `buildHull(${o.coords.length} coordinates)`, () => buildHull(Float64Array.from(o.coords))));
        break;
      case 'start': {
        const c = attempt(OK, `startHull(${o.n})`, () => startHull(points('on-sphere', o.n, 3))) as Construction;
        for (const s of o.steps) attempt(countWant(s, 'steps'), `advance(${str(s)})`, () => c.advance(s as number));
        if (o.end === 'free') c.free();
        else if (o.end === 'twice') {
          keep(attempt(OK, 'finish', () => c.finish()));
          attempt(FREED, 'finish again', () => c.finish());
          attempt(FREED, 'advance after finish', () => c.advance(1));
          c.free();
        } else keep(attempt(OK, o.end, () => (o.end === 'finish' ? c.finish() : c.finishHere())));
        break;
      }
      case 'snapshot':
      case 'verify': {
        const l = pick(hulls, o.i);
        if (!l) break;
        const want = l.freed ? FREED : stepWant(o.step, l.length);
        const r = attempt(want, `${o.op}(${str(o.step)}) of ${l.length} versions`, () => (o.op === 'snapshot' ? l.h.snapshot(o.step as number).faceCount : l.h.verify(o.step as number)));
        if (o.op === 'verify' && r !== undefined) expect(r).toBe(true);
        break;
      }
      case 'diff': {
        const l = pick(hulls, o.i);
        if (!l) break;
        const want = l.freed ? FREED : first(stepWant(o.a, l.length, 'a'), stepWant(o.b, l.length, 'b'), polytope(l) ? OK : LOWER);
        const r = attempt(want, `diff(${str(o.a)}, ${str(o.b)})`, () => l.h.diff(o.a as number, o.b as number));
        // a version's diff with itself is empty
        if (r && o.a === o.b) expect([r.added.length, r.removed.length]).toEqual([0, 0]);
        break;
      }
      case 'fork':
      case 'forkStart': {
        const l = pick(hulls, o.i);
        if (!l) break;
        const e = o.edit as { addPoints?: number[]; removePoints?: number[]; reseed?: number };
        const want = l.freed ? FREED : first(stepWant(o.step, l.length), editTypesWant(e), polytope(l) ? OK : LOWER);
        const full = want.bad.length ? want : editWant(l.h, o.step as number, e);
        const what = `${o.op}(${str(o.step)}, ${JSON.stringify(e)})`;
        if (o.op === 'fork') {
          const f = attempt(full, what, () => l.h.fork(o.step as number, o.edit));
          if (f) expect(f.verify(f.length - 1), `${what}: its last version`).toBe(true);
          keep(f);
        } else {
          const c = attempt(full, what, () => l.h.forkStart(o.step as number, o.edit)) as Construction | undefined;
          if (c) {
            attempt(OK, `advance(${o.steps})`, () => c.advance(o.steps));
            keep(attempt(OK, 'finish', () => c.finish()));
          }
        }
        break;
      }
      case 'union': {
        const a = pick(hulls, o.i);
        const b = pick(hulls, o.j);
        if (!a || !b) break;
        const want = a.freed || b.freed ? FREED : first(stepWant(o.a, a.length, 'step'), (o.b === undefined ? OK : stepWant(o.b, b.length, 'otherStep')), polytope(a) && polytope(b) ? OK : LOWER);
        const u = attempt(want, `union(${str(o.a)}, ${str(o.b)})`, () => a.h.union(o.a as number, b.h, o.b as number));
        if (u) expect(u.verify(u.length - 1)).toBe(true);
        keep(u);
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
        const heights = heightsOf(o.w, o.h, o.bad, o.extra);
        const core = any(
          o.bad === 2 && heights.length > 0 ? bad([RangeError, /is infinite/]) : OK,
          typeof o.maxError === 'number' && o.maxError >= 0 ? OK : bad([RangeError, /maxError .* must be a non-negative number/]),
          o.maxPoints === Infinity || (integer(o.maxPoints) && o.maxPoints >= 0) ? OK : bad([RangeError, /maxPoints .* must be a non-negative integer/]),
          budgetWant(o.maxBytes),
        );
        const want = first(heightsWant(o), core);
        const t = attempt(want, `buildTerrain(${o.w}x${o.h}${o.extra ? ` ${o.extra > 0 ? '+' : ''}${o.extra}` : ''}, bad ${o.bad}, maxError ${o.maxError}, maxPoints ${o.maxPoints}, maxBytes ${o.maxBytes})`, () =>
          buildTerrain(heights, o.w, o.h, { maxError: o.maxError, maxPoints: o.maxPoints, maxBytes: o.maxBytes }),
        );
        if (t) terrains.push(rememberTerrain(t));
        break;
      }
      case 'terrainRead': {
        const l = pick(terrains, o.i);
        if (!l) break;
        let want: Want;
        if (l.freed) want = FREED;
        else if (o.how === 'meshAt') want = countWant(o.arg, 'points');
        else if (o.how === 'meshAtError') want = typeof o.arg !== 'number' ? bad([TypeError, /the error must be a number/]) : o.arg >= 0 ? OK : bad([RangeError, /the error must be a non-negative number/]);
        else if (o.how === 'version') want = stepWant(o.arg, l.length, 'version');
        else want = any(stepWant(o.arg, l.length, 'version'), ['obj', 'stl', 'ply', 'glb'].includes(o.format) ? OK : bad([TypeError, /format '.*': expected/]));
        attempt(want, `terrain ${o.how}(${str(o.arg)}${o.how === 'export' ? `, ${o.format}` : ''})`, () => {
          if (o.how === 'export') return l.t.export(o.arg as number, o.format as 'obj');
          return l.t[o.how](o.arg as number);
        });
        break;
      }
      case 'terrainStep': {
        const b = attempt(OK, `startTerrain(${o.w}x${o.w})`, () => startTerrain(heightsOf(o.w, o.w, 0, 0), o.w, o.w, { maxError: 0.1 })) as TerrainBuild;
        for (const s of o.steps) attempt(countWant(s, 'steps'), `terrain advance(${str(s)})`, () => b.advance(s as number));
        if (o.end === 'free') {
          b.free();
          b.free();
          attempt(FREED, 'terrain advance after free', () => b.advance(1));
        } else {
          const t = attempt(OK, 'terrain finish', () => b.finish());
          if (t) terrains.push(rememberTerrain(t));
          if (o.end === 'twice') attempt(FREED, 'terrain finish again', () => b.finish());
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
      case 'delaunay': {
        const want = any(coords2Want(o.coords, 'points'), historyWant(o.history));
        const d = attempt(want, `buildDelaunay(${o.coords.length} numbers, history ${o.history})`, () => buildDelaunay(o.coords, { history: o.history as 'full' }));
        if (d) {
          if (d.dimension === 2) expect(d.verify(d.length - 1)).toBe(true);
          delaunays.push(rememberDelaunay(d));
        }
        break;
      }
      case 'delaunayRead': {
        const l = pick(delaunays, o.i);
        if (!l) break;
        const want = l.freed ? FREED : first(l.dim === 2 ? OK : NO_TRIANGLE, stepWant(o.step, l.length));
        const r = attempt(want, `delaunay ${o.how}(${str(o.step)})`, () => l.d[o.how](o.step as number));
        if (o.how === 'verify' && r !== undefined) expect(r).toBe(true);
        break;
      }
      case 'delaunayFork': {
        const l = pick(delaunays, o.i);
        if (!l) break;
        const e = o.edit;
        const odd = (e.addPoints ?? []).length % 2 !== 0;
        let want = l.freed ? FREED : first(l.dim === 2 ? OK : NO_TRIANGLE, stepWant(o.step, l.length), odd ? coords2Want(e.addPoints!, 'addPoints') : OK, editTypesWant(e));
        if (!want.bad.length) {
          const pending = new Set(l.d.pending(o.step as number));
          const rm = e.removePoints ?? [];
          want = any(
            coords2Want(e.addPoints ?? [], 'addPoints'),
            rm.some((i) => !pending.has(i)) ? bad([RangeError, /is not pending/]) : OK,
            new Set(rm).size !== rm.length ? bad([RangeError, /named twice/]) : OK,
          );
        }
        const f = attempt(want, `delaunay fork(${str(o.step)}, ${JSON.stringify(e)})`, () => l.d.fork(o.step as number, e));
        if (f) {
          expect(f.verify(f.length - 1)).toBe(true);
          delaunays.push(rememberDelaunay(f));
        }
        break;
      }
      case 'delaunayFree': {
        const l = pick(delaunays, o.i);
        if (l) {
          l.d.free();
          l.d.free();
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
    for (const l of delaunays) {
      if (l.freed) continue;
      for (const [s, k] of l.seen) expect(key(l.d.snapshot(s).triangles)).toBe(k);
    }
  }
  // and the module still builds
  const h = buildHull(points('in-ball', 500, 9));
  expect(h.verify(h.length - 1)).toBe(true);
  h.free();
  for (const l of hulls) l.h.free();
  for (const l of terrains) l.t.free();
  for (const l of delaunays) l.d.free();
}

describe('the JS API under random call sequences', () => {
  it('succeeds on valid calls, fails bad ones with the error they call for, never traps or changes a live version', () => {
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

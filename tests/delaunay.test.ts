// The npm package's Delaunay API in Node: exact checks on four point families, agreement with
// delaunator where the triangulation is unique, persistence (versions, forks), and errors.
import { beforeAll, describe, expect, it } from 'vitest';
import Delaunator from 'delaunator';
import { DelaunayHistory, buildDelaunay, buildHull, delaunayPoints, init } from '../js/index.js';
import { checkDelaunay } from './delaunay-check';
import { canon } from './faces';
import { rng } from './support';

beforeAll(async () => {
  await init();
});


function family(name: string, n: number, seed = 1): Float64Array {
  const r = rng(seed);
  const out = new Float64Array(2 * n);
  const w = Math.ceil(Math.sqrt(n));
  for (let i = 0; i < n; i++) {
    let x: number;
    let y: number;
    if (name === 'uniform') [x, y] = [r(), r()];
    else if (name === 'gaussian') {
      const m = Math.sqrt(-2 * Math.log(1 - r()));
      const a = 2 * Math.PI * r();
      [x, y] = [m * Math.cos(a), m * Math.sin(a)];
    } else if (name === 'grid') [x, y] = [i % w, Math.floor(i / w)];
    else {
      // degenerate: repeated grid points, two lines, points on a circle, duplicates
      const k = i % 4;
      if (k === 0) [x, y] = [Math.floor(r() * 20), Math.floor(r() * 20)];
      else if (k === 1) {
        const t = Math.floor(r() * 200) - 100;
        [x, y] = i % 8 === 1 ? [t, t / 2] : [t / 2, -t];
      } else if (k === 2) {
        const a = 2 * Math.PI * r();
        [x, y] = [100 * Math.cos(a), 100 * Math.sin(a)];
      } else {
        const j = Math.floor(r() * i);
        [x, y] = [out[2 * j], out[2 * j + 1]];
      }
    }
    out[2 * i] = x;
    out[2 * i + 1] = y;
  }
  return out;
}


/** The points in version k of `d`: version 0's triangle and each later version's inserted point. */
function insertedBy(d: DelaunayHistory): (k: number) => number[] {
  const first = Array.from(new Set(d.snapshot(0).triangles));
  const order = Array.from({ length: d.length }, (_, k) => (k === 0 ? -1 : d.snapshot(k).inserted));
  return (k) => [...first, ...order.slice(1, k + 1)];
}

/** Version k checked by the independent checker against the points inserted by then, and those
 * with the pending ones against every point of the future but the `removed`. */
function checkVersion(d: DelaunayHistory, by: (k: number) => number[], k: number, removed: Set<number> = new Set()): void {
  const ins = by(k);
  checkDelaunay(d.points, d.snapshot(k).triangles, ins);
  // every other point of the future is pending, removed, or a duplicate of an inserted one (by
  // its coordinates: resolved when its turn came)
  const xy = d.points;
  const place = (i: number) => `${xy[2 * i]},${xy[2 * i + 1]}`;
  const placed = new Set(ins.map(place));
  const seen = new Set([...ins, ...d.pending(k)]);
  expect(seen.size, `version ${k}: a point both inserted and pending, or twice`).toBe(ins.length + d.pending(k).length);
  for (let i = 0; i < xy.length / 2; i++) {
    if (removed.has(i)) expect(seen.has(i), `version ${k}: removed point ${i} is there`).toBe(false);
    else if (!seen.has(i)) expect(placed.has(place(i)), `version ${k}: point ${i} is neither inserted, pending nor a duplicate`).toBe(true);
  }
}

describe('the independent Delaunay checker', () => {
  for (const fam of ['uniform', 'gaussian', 'grid', 'degenerate']) {
    it(`holds every 97th version of ${fam} points to the points inserted by then`, () => {
      const d = buildDelaunay(family(fam, 2000, 3));
      const by = insertedBy(d);
      for (let k = 0; k < d.length; k += 97) checkVersion(d, by, k);
      checkVersion(d, by, d.length - 1);
      d.free();
    });
  }

  it('holds forks and a fork of a fork: the parent shared, removed points gone, added ones in', () => {
    const d = buildDelaunay(family('degenerate', 1200, 5));
    const drop = Array.from(d.pending(300)).filter((_, i) => i % 3 === 0);
    const f = d.fork(300, { addPoints: [3, 3, -150, 7, 0.25, 0.5, 3, 3], removePoints: drop });
    const at = Math.floor(f.length * 0.6);
    const fDrop = [Array.from(f.pending(at))[5], 1200].filter((i) => Array.from(f.pending(at)).includes(i));
    expect(fDrop.length).toBe(2);
    const g = f.fork(at, { addPoints: [200, 200], removePoints: fDrop });
    // each future from its fork step on (before it, its versions are its parent's: the same
    // triangles, checked above, as the persistence test shows)
    for (const [h, from, removed] of [
      [d, 0, new Set<number>()],
      [f, 300, new Set(drop)],
      [g, at, new Set([...drop, ...fDrop])],
    ] as const) {
      const by = insertedBy(h);
      for (let k = from; k < h.length; k += 53) checkVersion(h, by, k, removed);
      checkVersion(h, by, h.length - 1, removed);
    }
    // the fork of the fork kept its grandparent's removals and its parent's additions
    const last = new Set(g.snapshot(g.length - 1).triangles);
    expect([1201, 1202, 1204].every((i) => last.has(i)) && !last.has(1200) && !drop.some((i) => last.has(i))).toBe(true);
    g.free();
    f.free();
    d.free();
  });

  it('fails a fork that drops a point it kept, an edge not Delaunay, a triangle turned, a hole, a double cover', () => {
    const d = buildDelaunay(family('uniform', 400, 9));
    const keep = Array.from(d.pending(100))[7];
    // the fork removes `keep`: checked as if it had been kept, the fork "dropped" it
    const f = d.fork(100, { removePoints: [keep] });
    const t = f.snapshot(f.length - 1).triangles;
    const all = Array.from({ length: 400 }, (_, i) => i);
    expect(() => checkDelaunay(f.points, t, all)).toThrow(new RegExp(`point ${keep} .*expected`));
    checkDelaunay(f.points, t, all.filter((i) => i !== keep));
    const last = d.snapshot(d.length - 1).triangles;
    checkDelaunay(d.points, last, all);
    // an interior edge flipped: two triangles no longer Delaunay
    const flipped = flipAnEdge(d.points, last);
    expect(() => checkDelaunay(d.points, flipped, all)).toThrow(/not Delaunay/);
    // a triangle turned clockwise
    const turned = last.slice();
    [turned[1], turned[2]] = [turned[2], turned[1]];
    expect(() => checkDelaunay(d.points, turned, all)).toThrow(/does not turn left/);
    // a triangle gone: a hole (or a dent in the boundary)
    const holed = interiorTriangleRemoved(last);
    expect(() => checkDelaunay(d.points, holed, all)).toThrow(/boundary/);
    // every triangle twice
    const twice = new Uint32Array([...last, ...last]);
    expect(() => checkDelaunay(d.points, twice, all)).toThrow(/two triangles/);
    // an extra point expected, and one vertex not expected
    expect(() => checkDelaunay(d.points, last, all.slice(1))).toThrow(/vertex 0 was not expected/);
    f.free();
    d.free();
  });
});

/** `t` with one interior edge flipped (the first whose flip keeps both triangles turning left). */
function flipAnEdge(xy: Float64Array, t: Uint32Array): Uint32Array {
  const orient = (a: number, b: number, c: number) => (xy[2 * b] - xy[2 * a]) * (xy[2 * c + 1] - xy[2 * a + 1]) - (xy[2 * b + 1] - xy[2 * a + 1]) * (xy[2 * c] - xy[2 * a]);
  const tri = new Map<string, number>();
  for (let i = 0; i < t.length; i += 3) for (let j = 0; j < 3; j++) tri.set(`${t[i + j]},${t[i + ((j + 1) % 3)]}`, i);
  for (let i = 0; i < t.length; i += 3) {
    for (let j = 0; j < 3; j++) {
      const [a, b, c] = [t[i + j], t[i + ((j + 1) % 3)], t[i + ((j + 2) % 3)]];
      const o = tri.get(`${b},${a}`);
      if (o === undefined) continue;
      const d = [t[o], t[o + 1], t[o + 2]].find((v) => v !== a && v !== b)!;
      // (a, b, c) and (b, a, d) become (c, d, b) and (d, c, a) where the quad is convex
      if (orient(c, d, b) > 1e-9 && orient(d, c, a) > 1e-9) {
        const out = t.slice();
        out.set([c, d, b], i);
        out.set([d, c, a], o);
        return out;
      }
    }
  }
  throw new Error('no edge to flip');
}

/** `t` without a triangle that touches no boundary edge. */
function interiorTriangleRemoved(t: Uint32Array): Uint32Array {
  const edges = new Set<string>();
  for (let i = 0; i < t.length; i += 3) for (let j = 0; j < 3; j++) edges.add(`${t[i + j]},${t[i + ((j + 1) % 3)]}`);
  for (let i = 0; i < t.length; i += 3) {
    const inner = [0, 1, 2].every((j) => edges.has(`${t[i + ((j + 1) % 3)]},${t[i + j]}`));
    if (inner) return new Uint32Array([...t.slice(0, i), ...t.slice(i + 3)]);
  }
  throw new Error('no interior triangle');
}

describe('buildDelaunay', () => {
  for (const fam of ['uniform', 'gaussian', 'grid', 'degenerate']) {
    it(`is exactly Delaunay on ${fam} points, every version`, () => {
      const pts = family(fam, 2000, 3);
      const d = buildDelaunay(pts);
      expect(d.dimension).toBe(2);
      for (let k = 0; k < d.length; k += 97) expect(d.verify(k)).toBe(true);
      expect(d.verify(d.length - 1)).toBe(true);
      const last = d.snapshot(d.length - 1);
      // Euler on a triangulated convex polygon: T = 2V - h - 2
      expect(last.triangleCount).toBe(2 * last.vertexCount - last.hull.length - 2);
      // every point is a vertex or a duplicate of one
      expect(last.vertexCount + d.duplicates.length / 2).toBe(2000);
      d.free();
    });
  }

  it('agrees with delaunator on random points (one Delaunay triangulation)', () => {
    for (const fam of ['uniform', 'gaussian']) {
      const pts = family(fam, 20000, 7);
      const d = buildDelaunay(pts, { history: 'none' });
      const ours = canon(d.snapshot(d.length - 1).triangles);
      // delaunator's triangles are clockwise in y-up coordinates: reverse each
      const t = new Delaunator(pts).triangles;
      const rev = new Uint32Array(t.length);
      for (let i = 0; i < t.length; i += 3) [rev[i], rev[i + 1], rev[i + 2]] = [t[i], t[i + 2], t[i + 1]];
      expect(ours).toEqual(canon(rev));
      d.free();
    }
  });

  it('keeps every version and forks without changing the past', () => {
    const pts = family('uniform', 500, 11);
    const d = buildDelaunay(pts);
    const before = Array.from({ length: d.length }, (_, k) => canon(d.snapshot(k).triangles));
    const pending = d.pending(200);
    const drop = Array.from(pending.filter((_, i) => i % 2 === 0));
    const f = d.fork(200, { addPoints: [0.5, 0.5, 3, 3], removePoints: drop });
    expect(f.parent).toEqual({ step: 200 });
    for (let k = 0; k <= 200; k++) expect(canon(f.snapshot(k).triangles)).toEqual(before[k]);
    expect(f.verify(f.length - 1)).toBe(true);
    const verts = new Set(f.snapshot(f.length - 1).triangles);
    for (const x of drop) expect(verts.has(x)).toBe(false);
    expect(verts.has(500) && verts.has(501)).toBe(true);
    for (let k = 0; k < d.length; k++) expect(canon(d.snapshot(k).triangles)).toEqual(before[k]);
    expect(f instanceof DelaunayHistory).toBe(true);
    f.free();
    d.free();
  });

  it('names bad input, and a line has no triangle', () => {
    expect(() => buildDelaunay(new Float64Array([0, 0, 1]))).toThrow(RangeError);
    expect(() => buildDelaunay(new Float64Array([0, 0, 1, NaN, 2, 2]))).toThrow(/point 1.*y|y.*point 1|NaN|finite/i);
    expect(() => buildDelaunay('nope' as unknown as Float64Array)).toThrow(TypeError);
    expect(() => buildDelaunay(new Float64Array([0, 0, 1, 1, 2, 0]), { history: 'every:0' as 'full' })).toThrow(TypeError);
    for (const t of [0, 65, 1.5, NaN]) expect(() => buildDelaunay(new Float64Array([0, 0, 1, 1, 2, 0]), { threads: t })).toThrowError(/threads must be an integer from 1 to 64/);
    expect(() => buildDelaunay(new Float64Array([0, 0, 1, 1, 2, 0]), { threads: 'two' as unknown as number })).toThrowError(TypeError);
    // on the single-threaded build two threads run as one: the same history
    const xy = new Float64Array(Array.from({ length: 600 }, (_, i) => Math.sin(i * 12.9898) * 43758.5453 % 1));
    const [one, two] = [buildDelaunay(xy, { threads: 1 }), buildDelaunay(xy, { threads: 2 })];
    expect(two.length).toBe(one.length);
    expect(Array.from(two.snapshot(two.length - 1).triangles)).toEqual(Array.from(one.snapshot(one.length - 1).triangles));
    one.free();
    two.free();
    const line = buildDelaunay(new Float64Array([0, 0, 2, 2, 1, 1, 3, 3]));
    expect(line.dimension).toBe(1);
    expect(Array.from(line.degenerateVertices)).toEqual([0, 2, 1, 3]);
    expect(() => line.snapshot(0)).toThrow(/no triangle/);
    const d = buildDelaunay(new Float64Array([0, 0, 1, 0, 0, 1, 1, 1]));
    expect(() => d.snapshot(d.length)).toThrow(RangeError);
    expect(() => d.fork(0, { removePoints: [0] })).toThrow(/pending/);
    expect(() => d.fork(0, { addPoints: [1] })).toThrow(RangeError);
    d.free();
    expect(() => d.snapshot(0)).toThrow(/freed/);
  });

  it('refuses options it would not honour: an unknown key names itself', () => {
    const xy = new Float64Array([0, 0, 1, 0, 0, 1, 1, 1, 0.3, 0.6]);
    expect(() => buildDelaunay(xy, { seed: 3 } as never)).toThrow(/Delaunay options: unknown option 'seed' \(it takes history, onProgress, maxBytes, threads\)/);
    expect(() => buildDelaunay(xy, { maxbytes: 10 } as never)).toThrow(TypeError);
    const d = buildDelaunay(xy);
    expect(() => d.fork(1, { reseed: 4 } as never)).toThrow(/Delaunay fork edit: unknown option 'reseed'/);
    expect(() => d.fork(1, {}, { history: 'none' } as never)).toThrow(/Delaunay fork options: unknown option 'history'/);
    d.free();
    expect(() => buildHull(new Float64Array([0, 0, 0]), { seeed: 1 } as never)).toThrow(/hull options: unknown option 'seeed'/);
  });

  it('keeps a memory budget: a RangeError whose history is the versions that fit, the rest pending', () => {
    const xy = delaunayPoints('uniform', 30_000, 2);
    const full = buildDelaunay(xy);
    const limit = Math.floor(full.memoryBytes / 5);
    let err: unknown;
    try {
      buildDelaunay(xy, { maxBytes: limit });
    } catch (e) {
      err = e;
    }
    expect(err).toBeInstanceOf(RangeError);
    expect((err as { budget?: boolean }).budget).toBe(true);
    expect((err as Error).message).toMatch(/out of memory budget: the build stopped after \d+ steps/);
    const part = (err as RangeError & { history: DelaunayHistory }).history;
    expect(part).toBeInstanceOf(DelaunayHistory);
    expect(part.length).toBeGreaterThan(100);
    expect(part.length).toBeLessThan(full.length / 2);
    expect(part.memoryBytes).toBeLessThanOrEqual(limit);
    const k = part.length - 1;
    // the versions that fit are the full build's, checked independently against their points
    expect(Array.from(part.snapshot(k).triangles)).toEqual(Array.from(full.snapshot(k).triangles));
    const pending = new Set(part.pending(k));
    expect(pending.size).toBeGreaterThan(15_000);
    checkDelaunay(xy, part.snapshot(k).triangles, Array.from({ length: 30_000 }, (_, i) => i).filter((i) => !pending.has(i)));
    // its forks keep the budget too; a fork with room takes in every pending point
    expect(() => part.fork(k)).toThrow(RangeError);
    const rest = part.fork(k, {}, { maxBytes: Infinity });
    checkDelaunay(xy, rest.snapshot(rest.length - 1).triangles, Array.from({ length: 30_000 }, (_, i) => i));
    // the module goes on working
    const again = buildDelaunay(xy, { history: 'none' });
    expect(again.snapshot(again.length - 1).triangleCount).toBe(full.snapshot(full.length - 1).triangleCount);
    for (const x of [full, part, rest, again]) x.free();
  });
});

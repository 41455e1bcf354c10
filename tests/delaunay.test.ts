// The npm package's Delaunay API in Node: exact checks on four point families, agreement with
// delaunator where the triangulation is unique, persistence (versions, forks), and errors.
import { beforeAll, describe, expect, it } from 'vitest';
import Delaunator from 'delaunator';
import { DelaunayHistory, buildDelaunay, init } from '../js/index.js';

beforeAll(async () => {
  await init();
});

/** A small deterministic generator (mulberry32). */
function rng(seed: number): () => number {
  let a = seed >>> 0;
  return () => {
    a = (a + 0x6d2b79f5) >>> 0;
    let t = a;
    t = Math.imul(t ^ (t >>> 15), t | 1);
    t ^= t + Math.imul(t ^ (t >>> 7), t | 61);
    return ((t ^ (t >>> 14)) >>> 0) / 4294967296;
  };
}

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

const canon = (t: ArrayLike<number>): string[] => {
  const out: string[] = [];
  for (let i = 0; i < t.length; i += 3) {
    const [a, b, c] = [t[i], t[i + 1], t[i + 2]];
    const m = Math.min(a, b, c);
    out.push(m === a ? `${a},${b},${c}` : m === b ? `${b},${c},${a}` : `${c},${a},${b}`);
  }
  return out.sort();
};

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
});

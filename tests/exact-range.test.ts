// Every finite coordinate, exactly: point sets mixing every magnitude a double has (zero,
// subnormals, 1e-300, ordinary, 1e300, ±MAX and their last-bit neighbours) built by the package,
// each result checked by the tests' own BigInt checkers (nothing imported from the library). The
// hull's sliver with no double point inside its first tetrahedron, and the Delaunay set whose
// incircle products underflow at 2^-161, are the issue's own repros.
import { beforeAll, describe, expect, it } from 'vitest';
import { buildDelaunay, buildHull, buildTerrain, init } from '../js/index.js';
import { checkDelaunay } from './delaunay-check';
import { checkHull } from './hull-check';
import { rng } from './support';

beforeAll(async () => {
  await init();
});


const view = new DataView(new ArrayBuffer(8));
/** The double `k` ulps from `x` (same sign side; 0 and ±MAX stay put). */
function step(x: number, k: number): number {
  if (x === 0 || Math.abs(x) === Number.MAX_VALUE) return x;
  view.setFloat64(0, Math.abs(x));
  view.setBigUint64(0, view.getBigUint64(0) + BigInt(k));
  return Math.sign(x) * view.getFloat64(0);
}

const BASE = [0, 5e-324, 2.2250738585072014e-308, 1e-300, 1e-200, 1e-30, 0.5, 1, 3, 1e30, 1e200, 1e300, Number.MAX_VALUE];

/** A coordinate anywhere in the doubles, as the Rust property test draws them. */
function wide(r: () => number): number {
  const x = r() < 0.15 ? (r() - 0.5) * 2000 : BASE[Math.floor(r() * BASE.length)];
  const y = step(x, Math.floor(r() * 3) - 1);
  return r() < 0.5 ? -y : y;
}

const all = (n: number) => Array.from({ length: n }, (_, i) => i);

describe('every finite coordinate, exactly', () => {
  it('hulls of sets mixing 1e-300, 1e300, subnormals and ±MAX: every kept version checked', () => {
    let polytopes = 0;
    for (let seed = 1; seed <= 60; seed++) {
      const r = rng(seed);
      const n = 4 + Math.floor(r() * 20);
      const pts = Float64Array.from({ length: 3 * n }, () => wide(r));
      const h = buildHull(pts, { seed });
      try {
        if (h.dimension !== 3) continue;
        polytopes++;
        for (let k = 0; k < h.length; k++) {
          const s = h.snapshot(k);
          // pending points may be outside a past version; the final one holds every point
          const inside = k === h.length - 1 ? all(n) : all(n).filter((i) => s.states[i] !== 0);
          try {
            checkHull(pts, s.indices, inside);
          } catch (e) {
            throw new Error(`seed ${seed}, version ${k} of ${h.length}: ${(e as Error).message}`);
          }
        }
      } finally {
        h.free();
      }
    }
    expect(polytopes).toBeGreaterThan(40);
  });

  it('the sliver with no double point inside its first tetrahedron gives its four faces', () => {
    const pts = Float64Array.of(0, 1, 1, 0, 0.3333333333333333, 0, 890.51, -2, -812.17, 0, -1, -2);
    const h = buildHull(pts);
    const s = h.snapshot(h.length - 1);
    expect(s.faceCount).toBe(4);
    checkHull(pts, s.indices, all(4));
    h.free();
  });

  it('Delaunay triangulations of sets across the exponent range, and the 2^-161 repro', () => {
    const t = 3.4211388289180104e-49;
    const cases: Float64Array[] = [Float64Array.of(0, 0, 1, 0, 0, 1, t, t)];
    for (let seed = 1; seed <= 60; seed++) {
      const r = rng(1000 + seed);
      const n = 3 + Math.floor(r() * 24);
      cases.push(Float64Array.from({ length: 2 * n }, () => wide(r)));
    }
    let planar = 0;
    for (const [c, xy] of cases.entries()) {
      const d = buildDelaunay(xy);
      try {
        if (d.dimension !== 2) continue;
        planar++;
        try {
          checkDelaunay(xy, d.snapshot(d.length - 1).triangles, all(xy.length / 2));
        } catch (e) {
          throw new Error(`case ${c}: ${(e as Error).message}`);
        }
      } finally {
        d.free();
      }
    }
    expect(planar).toBeGreaterThan(40);
  });

  it('terrains of heights mixing 1e-300, 1e300 and ±MAX: the TIN an exact Delaunay triangulation', () => {
    const r = rng(7);
    const [w, hh] = [24, 18];
    const heights = Float64Array.from({ length: w * hh }, () => wide(r));
    const t = buildTerrain(heights, w, hh);
    const m = t.version(t.length - 1);
    const xy = Float64Array.from({ length: (2 * m.positions.length) / 3 }, (_, i) => m.positions[3 * (i >> 1) + (i & 1)]);
    checkDelaunay(xy, m.indices, all(xy.length / 2));
    expect(m.positions.every(Number.isFinite)).toBe(true);
    // the levels are well-ordered numbers, not NaN, whatever the heights
    for (const l of t.levels) expect(Number.isNaN(l.maxError) || Number.isNaN(l.rmse)).toBe(false);
    t.free();
  });
});

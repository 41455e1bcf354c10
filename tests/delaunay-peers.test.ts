// The peers' own hard inputs (tests/data/peers/README.md names each source): delaunator's fixtures
// and inline issue cases, spade's fuzz regressions, and the 2^-161 repro, each
// triangulated by the package and checked exactly by the tests' own BigInt checker against every
// point (duplicates counted once).
import { readFileSync } from 'node:fs';
import { beforeAll, describe, expect, it } from 'vitest';
import { buildDelaunay, init } from '../js/index.js';
import { checkDelaunay } from './delaunay-check';

beforeAll(async () => {
  await init();
});

const data = (f: string) => JSON.parse(readFileSync(new URL(`./data/peers/${f}`, import.meta.url), 'utf8'));

function check(name: string, pts: number[][]): void {
  const xy = Float64Array.from(pts.flat());
  const d = buildDelaunay(xy);
  try {
    expect(d.dimension, name).toBe(2);
    try {
      checkDelaunay(xy, d.snapshot(d.length - 1).triangles, pts.map((_, i) => i));
    } catch (e) {
      throw new Error(`${name}: ${(e as Error).message}`);
    }
  } finally {
    d.free();
  }
}

describe('peers’ test inputs', () => {
  it("delaunator's fixtures and issue cases (test/fixtures, test/test.js)", () => {
    for (const f of ['issue13', 'issue43', 'issue44', 'robustness2', 'robustness3', 'robustness4', 'ukraine']) check(`delaunator ${f}`, data(`delaunator-${f}.json`));
    const r1: number[][] = data('delaunator-robustness1.json');
    for (const s of [1, 1e-9, 1 / 100, 100, 1e9]) check(`delaunator robustness1 × ${s}`, r1.map(([x, y]) => [x * s, y * s]));
    check('delaunator robustness2, first 100', data('delaunator-robustness2.json').slice(0, 100));
    check('delaunator issue #11', [[516, 661], [369, 793], [426, 539], [273, 525], [204, 694], [747, 750], [454, 390]]);
    check('delaunator issue #24', [[382, 302], [382, 328], [382, 205], [623, 175], [382, 188], [382, 284], [623, 87], [623, 341], [141, 227]]);
  });

  it("spade's bulk-load fuzz regressions (src/delaunay_core/bulk_load_fuzz_tests.rs)", () => {
    const { cases } = data('spade-bulk-load-fuzz.json') as { cases: Record<string, number[][]> };
    expect(Object.keys(cases).length).toBe(21);
    let checked = 0;
    for (const [name, pts] of Object.entries(cases)) {
      const distinct = new Set(pts.map((p) => p.join(','))).size;
      const collinear = pts.every((p) => (p[0] - pts[0][0]) * (pts[1][1] - pts[0][1]) === (p[1] - pts[0][1]) * (pts[1][0] - pts[0][0]));
      if (distinct < 3 || collinear) continue;
      check(`spade ${name}`, pts);
      checked++;
    }
    expect(checked).toBeGreaterThanOrEqual(19);
  });

  it("the every-input issue's repro: a point at 2^-161 beside the unit triangle", () => {
    const t = 3.4211388289180104e-49;
    check('2^-161', [[0, 0], [1, 0], [0, 1], [t, t]]);
  });
});

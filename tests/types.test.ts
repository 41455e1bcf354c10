// The package's hand-kept declarations (js/index.d.ts) hold only what js/index.js has: every
// exported function, constant and class (and declares every export), and every member a declared
// class names exists on a live instance of it.
import { readFileSync } from 'node:fs';
import { beforeAll, describe, expect, it } from 'vitest';
import * as ptri from '../js/index.js';

beforeAll(async () => {
  await ptri.init();
});

/** One live instance of each declared class. */
function instances(): Record<string, object> {
  const pts = ptri.points('in-ball', 200, 1);
  const h = ptri.buildHull(pts);
  const heights = new Float64Array(64).map((_, i) => (i % 8) * Math.floor(i / 8));
  const d = ptri.buildDelaunay(ptri.delaunayPoints('uniform', 50, 1));
  return {
    Snapshot: h.snapshot(3),
    History: h,
    Construction: ptri.startHull(pts),
    TerrainHistory: ptri.buildTerrain(heights, 8, 8),
    TerrainBuild: ptri.startTerrain(heights, 8, 8),
    DelaunaySnapshot: d.snapshot(5),
    DelaunayHistory: d,
    HullView: new ptri.HullView(),
  };
}

const dts = readFileSync(new URL('../js/index.d.ts', import.meta.url), 'utf8');

/** Declared classes and the members their bodies name (getters, fields, methods). */
function classes(): Map<string, string[]> {
  const out = new Map<string, string[]>();
  for (const [, name, body] of dts.matchAll(/^export class (\w+) \{\n([\s\S]*?)\n\}/gm)) {
    const members = [...body.matchAll(/^ {2}(?:readonly )?(\w+)[(:?]/gm)].map((m) => m[1]).filter((m) => m !== 'constructor');
    out.set(name, members);
  }
  return out;
}

describe('js/index.d.ts', () => {
  it('declares only exports the module has, of the kind declared', () => {
    const declared = [...dts.matchAll(/^export (function|const|class) (\w+)/gm)];
    expect(declared.length).toBeGreaterThan(20);
    const mod = ptri as Record<string, unknown>;
    for (const [, kind, name] of declared) {
      expect(name in mod, `${name} is declared but not exported`).toBe(true);
      if (kind !== 'const') expect(typeof mod[name], `${name} is a ${kind}`).toBe('function');
    }
    // and every export is declared
    const names = new Set(declared.map((d) => d[2]));
    for (const name of Object.keys(mod)) expect(names.has(name), `${name} is exported but not declared`).toBe(true);
  });

  it('declares only members each class has', () => {
    const cs = classes();
    const live = instances();
    expect([...cs.keys()].sort()).toEqual(Object.keys(live).sort());
    for (const [name, members] of cs) {
      const x = live[name];
      expect(x).toBeInstanceOf((ptri as Record<string, unknown>)[name] as new () => object);
      expect(members.length, `${name} declares members`).toBeGreaterThan(0);
      for (const m of members) expect(m in x, `${name}.${m} is declared but the class has no such member`).toBe(true);
    }
  });
});

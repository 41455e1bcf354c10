// The npm package's hull API in Node: correctness (exact verifier exported from Rust), persistence,
// agreement with the native CLI, errors, memory, and the three.js helper.
import { execFileSync, spawnSync } from 'node:child_process';
import { beforeAll, describe, expect, it } from 'vitest';
import { BufferGeometry } from 'three';
import { canon } from './faces';
import { above, checkHull } from './hull-check';
import { DISTRIBUTIONS, HULL_FORMATS, History, HullView, PointState, buildHull, exportHull, init, parsePoints, points, startHull, wasmMemoryBytes } from '../js/index.js';
import { applyDiff, geometryFaces, snapshotGeometry } from '../js/three.js';
import { cli } from './support';

beforeAll(async () => {
  await init();
});



describe('buildHull', () => {
  it('gives exact hulls on the five distributions, in every version checked', () => {
    for (const d of DISTRIBUTIONS) {
      const h = buildHull(points(d, 1500, 3), { seed: 2 });
      expect(h.dimension).toBe(3);
      for (const k of [0, 1, Math.floor(h.length / 2), h.length - 1]) {
        expect(h.verify(k)).toBe(true);
      }
      const last = h.snapshot(h.length - 1);
      expect(last.indices.length).toBe(3 * last.faceCount);
      expect(last.faceCount).toBe(2 * last.vertexCount - 4);
      expect(last.states.every((s) => s !== PointState.PENDING)).toBe(true);
      h.free();
    }
  });

  it('handles degenerate families', () => {
    const grid: number[] = [];
    for (let x = 0; x < 5; x++) for (let y = 0; y < 5; y++) for (let z = 0; z < 5; z++) grid.push(x, y, z);
    const g = buildHull(Float64Array.from(grid));
    expect(g.verify(g.length - 1)).toBe(true);
    expect(g.snapshot(g.length - 1).vertexCount).toBe(8);
    const dup = buildHull(Float64Array.from([...grid, ...grid]));
    expect(dup.snapshot(dup.length - 1).vertexCount).toBe(8);
    const square = buildHull(Float64Array.of(0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0, 0.5, 0.5, 0));
    expect(square.dimension).toBe(2);
    expect(Array.from(square.degenerateVertices).sort()).toEqual([0, 1, 2, 3]);
    expect(square.length).toBe(1);
    const seg = buildHull(Float64Array.of(0, 0, 0, 1, 1, 1, 2, 2, 2));
    expect(seg.dimension).toBe(1);
    expect(buildHull(new Float64Array(0)).dimension).toBe(-1);
  });

  it("takes qhull's light source when asked, with the same exact hull and fewer steps' tests", () => {
    const pts = points('in-ball', 20000, 4);
    const random = buildHull(pts, { seed: 3, history: 'none' });
    const furthest = buildHull(pts, { seed: 3, history: 'none', light: 'furthest' });
    const faces = (h: History) => canon(h.snapshot(h.length - 1).indices);
    expect(faces(furthest)).toEqual(faces(random));
    expect(furthest.verify(furthest.length - 1)).toBe(true);
    expect(furthest.verify(Math.floor(furthest.length / 2))).toBe(true);
    // the furthest point discards more points per step: fewer tests in all
    expect(furthest.stats.planeSideTests).toBeLessThan(random.stats.planeSideTests);
    // a fork keeps the rule
    const f = furthest.fork(5, { reseed: 9 });
    expect(faces(f)).toEqual(faces(random));
    expect(() => buildHull(pts, { light: 'nearest' as never })).toThrow(TypeError);
    for (const h of [random, furthest, f]) h.free();
  });

  it('takes the pending point of lowest priority when asked: the same hull, the same steps as the native build', () => {
    const pts = points('on-sphere', 5000, 7);
    const random = buildHull(pts, { seed: 7, history: 'none' });
    const byPriority = buildHull(pts, { seed: 7, history: 'every:50', light: 'priority' });
    const faces = (h: History) => canon(h.snapshot(h.length - 1).indices);
    expect(faces(byPriority)).toEqual(faces(random));
    expect(byPriority.verify(byPriority.length - 1)).toBe(true);
    // the CLI's build with the same points, seed and rule takes the same steps
    const r = spawnSync(cli(), ['hull', '--dist', 'on-sphere', '-n', '5000', '--seed', '7', '--light', 'priority', '--format', 'none', '--stats'], { encoding: 'utf8' });
    expect(r.status).toBe(0);
    const n = JSON.parse(r.stderr);
    const pick = (s: { steps: number; planeSideTests: number; pointMoves: number }) => [s.steps, s.planeSideTests, s.pointMoves];
    expect(pick(byPriority.stats)).toEqual([n.steps, n.plane_side_tests, n.point_moves]);
    expect(pick(byPriority.stats)).not.toEqual(pick(random.stats));
    for (const h of [random, byPriority]) h.free();
  });

  it('agrees with the native CLI (same seed, same triangles, the same steps taken)', () => {
    // the CLI's --seed seeds the points and the build: the same here
    const pts = points('bord-heavy', 3000, 5);
    const h = buildHull(pts, { seed: 5 });
    const native = (seed: number) => {
      const r = spawnSync(cli(), ['hull', '--dist', 'bord-heavy', '-n', '3000', '--seed', String(seed), '--format', 'qhull-i', '--stats'], { encoding: 'utf8' });
      expect(r.status).toBe(0);
      return { faces: r.stdout.trim().split('\n').slice(1).join(' ').split(' ').map(Number), stats: JSON.parse(r.stderr) };
    };
    const n = native(5);
    expect(canon(h.snapshot(h.length - 1).indices)).toEqual(canon(n.faces));
    // the final hull does not depend on the seed; the construction does: its counters must agree
    const pick = (s: { steps: number; planeSideTests: number; dictOps: number; pointMoves: number; facesCreated: number }) => [s.steps, s.planeSideTests, s.dictOps, s.pointMoves, s.facesCreated];
    expect(pick(h.stats)).toEqual([n.stats.steps, n.stats.plane_side_tests, n.stats.dict_ops, n.stats.point_moves, n.stats.faces_created]);
    expect(h.length).toBe(n.stats.versions);
    // (and they would differ for another seed: this comparison can fail)
    const other = buildHull(points('bord-heavy', 3000, 5), { seed: 6 });
    expect(pick(other.stats)).not.toEqual(pick(h.stats));
    other.free();
  });
});

describe('the independent hull checker', () => {
  it('holds versions of the five distributions: convex, closed, discarded points inside, pending ones outside their face, every vertex a corner', () => {
    for (const dist of DISTRIBUTIONS) {
      const pts = points(dist, 1000, 7);
      const h = buildHull(pts, { seed: 3 });
      for (const k of [0, 1, 17, Math.floor(h.length / 3), h.length - 1]) {
        const s = h.snapshot(k);
        const inside = [...s.states.entries()].filter(([, st]) => st === PointState.ON_HULL || st === PointState.DISCARDED).map(([i]) => i);
        checkHull(pts, s.indices, inside);
        // each pending point strictly above the face it waits on
        const pending = [...s.states.entries()].filter(([, st]) => st === PointState.PENDING).map(([i]) => i);
        expect(s.pendingFaces.length).toBe(3 * pending.length);
        const faces = new Set(canon(s.indices));
        pending.forEach((p, j) => {
          const face = s.pendingFaces.subarray(3 * j, 3 * j + 3);
          expect(above(pts, face, p), `${dist} step ${k}: pending point ${p} is not above its face`).toBe(true);
          expect(faces.has(canon(face)[0]), `${dist} step ${k}: point ${p} waits on a face not in the version`).toBe(true);
        });
      }
      // the last version holds every point
      checkHull(pts, h.snapshot(h.length - 1).indices, Array.from({ length: pts.length / 3 }, (_, i) => i));
      h.free();
    }
  }, 120_000);

  it('fails what is not a convex hull: a face turned, a face gone, a point outside, a vertex that is no corner', () => {
    const pts = points('in-ball', 400, 2);
    const h = buildHull(pts);
    const f = h.snapshot(h.length - 1).indices;
    const all = Array.from({ length: 400 }, (_, i) => i);
    checkHull(pts, f, all);
    const turned = f.slice();
    [turned[1], turned[2]] = [turned[2], turned[1]];
    expect(() => checkHull(pts, turned, all)).toThrow(/two faces|no twin|above face/);
    expect(() => checkHull(pts, f.slice(3), all)).toThrow(/no twin/);
    const far = Float64Array.from([...pts, 5, 5, 5]);
    expect(() => checkHull(far, f, [...all, 400])).toThrow(/point 400 is above face/);
    // a square pyramid whose base is split at its centre: the centre is no corner
    const pyr = Float64Array.of(0, 0, 0, 2, 0, 0, 2, 2, 0, 0, 2, 0, 1, 1, 0, 1, 1, 2);
    // the base, split at its centre (4), facing down (outward); the sides counter-clockwise from outside
    const down = [0, 4, 1, 1, 4, 2, 2, 4, 3, 3, 4, 0];
    const sides = [0, 1, 5, 1, 2, 5, 2, 3, 5, 3, 0, 5];
    expect(() => checkHull(pyr, Uint32Array.from([...down, ...sides]), [0, 1, 2, 3, 4, 5])).toThrow(/vertex 4 is not a corner/);
    h.free();
  });
});

describe('persistence', () => {
  it('keeps every snapshot identical across forks and later steps', () => {
    const h = buildHull(points('on-sphere', 3000, 1), { seed: 4, history: 'full' });
    const ks = [0, 10, 500, 1500, h.length - 1];
    const before = ks.map((k) => h.snapshot(k));
    const copies = before.map((s) => ({ idx: Array.from(s.indices), st: Array.from(s.states) }));
    const f = h.fork(500, { addPoints: Float64Array.of(2, 0, 0, 0, 2, 0), reseed: 9 });
    const g = f.fork(800, { removePoints: Array.from(f.snapshot(800).states.entries()).filter(([, s]) => s === 0).map(([i]) => i).slice(0, 20) });
    expect(f.parent).toEqual({ id: h.id, step: 500 });
    expect(g.parent).toEqual({ id: f.id, step: 800 });
    expect(f.editSummary).toBe('+2 points, reseed 9');
    expect(f.verify(f.length - 1)).toBe(true);
    expect(g.verify(g.length - 1)).toBe(true);
    ks.forEach((k, i) => {
      expect(Array.from(before[i].indices)).toEqual(copies[i].idx);
      const again = h.snapshot(k);
      expect(Array.from(again.indices)).toEqual(copies[i].idx);
      expect(Array.from(again.states)).toEqual(copies[i].st);
    });
    // the fork shares the past
    expect(Array.from(f.snapshot(400).indices)).toEqual(Array.from(h.snapshot(400).indices));
    expect(f.points.length).toBe(h.points.length + 6);
    const s = f.snapshot(f.length - 1);
    const fresh = buildHull(f.points);
    expect(canon(s.indices)).toEqual(canon(fresh.snapshot(fresh.length - 1).indices));
  });

  it('records each step and diffs between versions', () => {
    const h = buildHull(points('in-ball', 2000, 2));
    const s = h.snapshot(7);
    expect(s.stepNumber).toBe(7);
    expect(s.step.light).not.toBeNull();
    expect(s.step.added.length).toBe(3 * (s.step.horizon.length / 2));
    expect(h.snapshot(0).step.light).toBeNull();
    const d = h.diff(3, 40);
    const a = new Set(canon(h.snapshot(3).indices));
    for (const f of canon(d.removed)) expect(a.delete(f)).toBe(true);
    for (const f of canon(d.added)) a.add(f);
    expect([...a].sort()).toEqual(canon(h.snapshot(40).indices));
  });

  it("tells a fork's points, edit and parent before it is built, as its history will", () => {
    const pts = points('in-ball', 1500, 4);
    const h = buildHull(pts);
    const root = startHull(pts);
    expect(root.parent).toBeNull();
    expect(root.editSummary).toBe('root');
    expect(root.points).toEqual(pts);
    root.free();
    const pending = [...h.snapshot(100).states.entries()].filter(([, s]) => s === PointState.PENDING).map(([i]) => i);
    const add = points('on-sphere', 7, 9);
    const edit = { addPoints: add, removePoints: pending.slice(0, 3), movePoints: { indices: [pending[5]], positions: [0.01, 0.02, 0.03] }, reseed: 11 };
    const c = h.forkStart(100, edit);
    expect(c.parent).toEqual({ id: h.id, step: 100 });
    expect(c.editSummary).toBe('+7 points, -3 points, 1 moved, reseed 11');
    const want = new Float64Array(pts.length + add.length);
    want.set(pts);
    want.set(add, pts.length);
    want.set([0.01, 0.02, 0.03], 3 * pending[5]);
    expect(c.points).toEqual(want);
    const f = c.finish();
    expect(f.parent).toEqual({ id: h.id, step: 100 });
    expect(f.editSummary).toBe('+7 points, -3 points, 1 moved, reseed 11');
    expect(f.points).toEqual(want);
    f.verify(f.length - 1);
    f.free();
    h.free();
  });

  it('builds the hull of a union', () => {
    const a = buildHull(points('in-ball', 1000, 1));
    const shifted = points('on-sphere', 800, 2).map((x, i) => (i % 3 === 0 ? x + 1.5 : x));
    const b = buildHull(shifted);
    const u = a.union(a.length - 1, b);
    expect(u.verify(u.length - 1)).toBe(true);
    const both = new Float64Array([...a.points, ...b.points]);
    const fresh = buildHull(both);
    // the same vertices, by their coordinates (not just as many)
    const verts = (h: History) => {
      const ix = new Set(h.snapshot(h.length - 1).indices);
      const p = h.points;
      return [...ix].map((i) => `${p[3 * i]},${p[3 * i + 1]},${p[3 * i + 2]}`).sort();
    };
    expect(verts(u)).toEqual(verts(fresh));
    expect(verts(u).length).toBe(u.snapshot(u.length - 1).vertexCount);
  });
});

describe('errors are JavaScript errors with messages', () => {
  it('rejects bad input', () => {
    expect(() => buildHull(Float64Array.of(1, 2))).toThrowError(/not a multiple of 3/);
    expect(() => buildHull(Float64Array.of(0, 0, 0, 1, NaN, 0))).toThrowError(/point 1 has a non-finite y coordinate/);
    expect(() => buildHull('nope' as unknown as Float64Array)).toThrowError(TypeError);
    expect(() => buildHull(Float64Array.of(0, 0, 0), { history: 'sometimes' as 'full' })).toThrowError(TypeError);
    expect(() => points('cube' as 'in-ball', 10, 1)).toThrowError(/unknown distribution 'cube'/);
    for (const t of [0, 65, 1.5, NaN]) expect(() => buildHull(points('in-ball', 50, 1), { threads: t })).toThrowError(/threads must be an integer from 1 to 64/);
    expect(() => startHull(points('in-ball', 50, 1), { threads: 0 })).toThrowError(RangeError);
    expect(() => buildHull(points('in-ball', 50, 1), { threads: 'two' as unknown as number })).toThrowError(TypeError);
    const h = buildHull(points('in-ball', 200, 1));
    expect(() => h.snapshot(h.length)).toThrowError(RangeError);
    expect(() => h.snapshot(-1)).toThrowError(RangeError);
    expect(() => h.snapshot(1.5)).toThrowError(TypeError);
    expect(() => h.fork(h.length + 3)).toThrowError(RangeError);
    const onHull = h.snapshot(h.length - 1).states.indexOf(PointState.ON_HULL);
    expect(() => h.fork(h.length - 1, { removePoints: [onHull] })).toThrowError(/is not pending \(it is on the hull\)/);
    expect(() => h.fork(3, { movePoints: { indices: [1, 2], positions: [0, 0, 0] } })).toThrowError(/2 indices but 1 positions/);
    h.free();
    expect(() => h.snapshot(0)).toThrowError(/freed/);
    expect(() => h.length).toThrowError(/freed/);
    h.free(); // a second free is harmless
  });

  it('never lets a panic or trap through on odd input', () => {
    const odd = [
      Float64Array.of(1e100, 0, 0, 0, 1e100, 0, 0, 0, 1e100, -1e100, -1e100, -1e100),
      Float64Array.of(0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0),
      Float64Array.of(1e-300, 0, 0, 0, 1e-300, 0, 0, 0, 1e-300, 0, 0, 0),
    ];
    // a tetrahedron at 1e100, all at one point, a tetrahedron at 1e-300: what each is, exactly
    const want = [
      { dimension: 3, faces: 4 },
      { dimension: 0, faces: 0 },
      { dimension: 3, faces: 4 },
    ];
    odd.forEach((p, i) => {
      const h = buildHull(p);
      const last = h.snapshot(h.length - 1);
      expect({ dimension: last.dimension, faces: last.faceCount }).toEqual(want[i]);
      if (last.dimension === 3) expect(h.verify(h.length - 1)).toBe(true);
      h.free();
    });
    // every finite double is taken: a single far point is a point, not an error
    expect(buildHull(Float64Array.of(1e200, 0, 0)).snapshot(0).dimension).toBe(0);
    expect(() => buildHull(Float64Array.of(0, Number.NaN, 0))).toThrowError(/point 0 .*y/);
  });

  it('stops at its memory budget with the steps that fit, and the module goes on', () => {
    const p = points('on-sphere', 20000, 1);
    let caught: unknown;
    try {
      buildHull(p, { maxBytes: 4_000_000 });
    } catch (e) {
      caught = e;
    }
    expect(caught).toBeInstanceOf(RangeError);
    const err = caught as RangeError & { history: History };
    expect(err.message).toMatch(/out of memory budget: the build stopped after \d+ steps.*every:16/s);
    const h = err.history;
    expect(h.length).toBeGreaterThan(500);
    expect(h.length).toBeLessThan(19000);
    expect(h.verify(h.length - 1)).toBe(true);
    // the same steps as a build without a budget
    const full = buildHull(p);
    const k = h.length - 1;
    expect(h.snapshot(k).step).toEqual(full.snapshot(k).step);
    expect(Array.from(h.snapshot(k).indices)).toEqual(Array.from(full.snapshot(k).indices));
    // the module and other histories go on
    const small = buildHull(points('in-ball', 1000, 2));
    expect(small.verify(small.length - 1)).toBe(true);
    // step by step: advance throws a RangeError and takes no step; finishHere keeps the steps
    const c = startHull(p, { maxBytes: 4_000_000 });
    expect(() => c.advance(1_000_000_000)).toThrowError(RangeError);
    expect(() => c.advance(10)).toThrowError(/out of memory budget/);
    // told apart from other RangeErrors by its field, not its message
    expect(() => c.advance(10)).toThrowError(expect.objectContaining({ budget: true }));
    expect(() => c.stepInfo(-1)).toThrowError(expect.not.objectContaining({ budget: true }));
    const hh = c.finishHere();
    expect(hh.length).toBe(h.length);
    expect(() => buildHull(p, { maxBytes: -1 })).toThrowError(/maxBytes/);
    for (const x of [h, full, small, hh]) x.free();
  });

  it.skipIf(!process.env.PTRI_BIG_TESTS)('stops before WebAssembly runs out of its 4 GiB (PTRI_BIG_TESTS=1)', () => {
    const before = buildHull(points('in-ball', 2000, 1));
    let caught: unknown;
    try {
      buildHull(points('on-sphere', 3_000_000, 1), { history: 'full' });
    } catch (e) {
      caught = e;
    }
    expect(caught).toBeInstanceOf(RangeError);
    const h = (caught as { history: History }).history;
    expect(h.length).toBeGreaterThan(100_000);
    expect(h.verify(h.length - 1)).toBe(true);
    expect(before.verify(before.length - 1)).toBe(true);
    h.free();
    const after = buildHull(points('in-ball', 2000, 1));
    expect(after.verify(after.length - 1)).toBe(true);
  }, 600_000);

  it('gives the same exact hull at every power-of-two scale', () => {
    const p = points('in-ball', 2000, 4);
    const vertexSet = (xyz: Float64Array) => {
      const h = buildHull(xyz);
      const last = h.snapshot(h.length - 1);
      const v = [...new Set(last.indices)].sort((a, b) => a - b);
      expect(h.verify(h.length - 1)).toBe(true);
      h.free();
      return v;
    };
    const want = vertexSet(p);
    for (const k of [500, -500, 1000, -1000]) {
      const f = 2 ** (k / 2);
      const q = p.map((x) => x * f * f);
      expect(vertexSet(q), `2^${k}`).toEqual(want);
    }
    // subnormal: integers times the smallest double
    const ints = p.map((x) => Math.round(x * 1000));
    const tiny = ints.map((x) => x * Number.MIN_VALUE);
    expect(vertexSet(tiny)).toEqual(vertexSet(ints));
  });
});

describe('memory', () => {
  it('is released by free()', () => {
    const pts = points('on-sphere', 20000, 1);
    buildHull(pts).free();
    const base = wasmMemoryBytes();
    for (let i = 0; i < 8; i++) {
      const h = buildHull(pts, { history: 'full' });
      expect(h.length).toBe(19997);
      h.free();
    }
    // linear memory never shrinks, but freed histories are reused: no growth per build
    expect(wasmMemoryBytes()).toBeLessThanOrEqual(base * 1.25);
  });

  it('reports what a history retains', () => {
    const pts = points('on-sphere', 20000, 2);
    const full = buildHull(pts, { history: 'full' });
    const none = buildHull(pts, { history: 'none' });
    const fork = full.fork(19000, { reseed: 3 });
    expect(full.memoryBytes).toBeGreaterThan(none.memoryBytes);
    expect(none.memoryBytes).toBeGreaterThan(20000 * 24);
    expect(fork.memoryBytes).toBeLessThan(full.memoryBytes / 4); // it shares 19000 versions
    [full, none, fork].forEach((h) => h.free());
  });

  it('supports `using`-style disposal', () => {
    const h = buildHull(points('in-ball', 100, 1));
    h[Symbol.dispose]();
    expect(() => h.stats).toThrowError(/freed/);
  });
});

describe('ptri/three', () => {
  it('updates a BufferGeometry in place from diffs while scrubbing', () => {
    const pts = points('on-sphere', 2000, 3);
    const h = buildHull(pts);
    const geo = snapshotGeometry(h.snapshot(0), pts, new BufferGeometry());
    const indexArray = geo.getIndex()!.array;
    let at = 0;
    for (const k of [5, 100, 37, h.length - 1, 0, 1200, 1199]) {
      applyDiff(geo, h.diff(at, k));
      at = k;
      expect(canon(geometryFaces(geo))).toEqual(canon(h.snapshot(k).indices));
      expect(geo.getIndex()!.array).toBe(indexArray); // the same buffer: nothing rebuilt
      expect(geo.drawRange.count).toBe(3 * h.snapshot(k).faceCount);
    }
  });

  it('is a History class users can check with instanceof', () => {
    expect(buildHull(points('in-ball', 50, 1))).toBeInstanceOf(History);
  });
});

describe('hull files: the CLI reader and writers, in the package', () => {
  it('parses point files as the CLI does and writes byte for byte what `ptri hull --format` writes', () => {
    const text = execFileSync(cli(), ['points', '--dist', 'in-ball', '-n', '400', '--seed', '3'], { encoding: 'utf8' });
    const pts = parsePoints(text);
    expect(pts).toEqual(points('in-ball', 400, 3));
    const qi = execFileSync(cli(), ['hull', '--input', '-', '--format', 'qhull-i'], { input: text, encoding: 'utf8' });
    const faces = qi.trim().split('\n').slice(1).flatMap((l) => l.split(' ').map(Number));
    for (const format of HULL_FORMATS) {
      const native = execFileSync(cli(), ['hull', '--input', '-', '--format', format], { input: text, encoding: 'utf8' });
      expect(exportHull(pts, faces, format)).toBe(native);
    }
  });

  it("lists the hull crate's formats, as the CLI does", () => {
    const help = execFileSync(cli(), ['hull', '--help'], { encoding: 'utf8' });
    const values = [...help.matchAll(/^\s+- ([a-z-]+):/gm)].map((m) => m[1]).filter((v) => v !== 'json' && v !== 'none');
    expect(values).toEqual([...HULL_FORMATS]);
  });

  it('names what is wrong', () => {
    expect(() => parsePoints('1 2 3\n4 five 6\n')).toThrow("line 2: 'five' is not a number");
    expect(() => parsePoints('2\n1\n1 2\n')).toThrow('line 1: dimension 2');
    expect(() => exportHull(new Float64Array(9), [0, 1, 5], 'obj')).toThrow('face 0 names point 5, but there are 3 points');
    expect(() => exportHull(new Float64Array(9), [0, 1], 'obj')).toThrow('multiple of 3');
    expect(() => exportHull(new Float64Array(9), [0, 1, 2], 'stla' as 'obj')).toThrow(TypeError);
    expect(() => exportHull(new Float64Array(9), [0, 1, 2], 'stla' as 'obj')).toThrow("format 'stla': expected one of qhull-i, off, obj, ply, stl");
  });
});

describe('one check, in the core, with its JavaScript class', () => {
  it('the CLI and the package accept and refuse the same history words', () => {
    const pts = points('in-ball', 200, 1);
    for (const h of ['full', 'none', 'every:1', 'every:16']) {
      expect(buildHull(pts, { history: h as 'full' }).length).toBeGreaterThan(1);
      execFileSync(cli(), ['hull', '--dist', 'in-ball', '-n', '200', '--history', h, '--format', 'none']);
    }
    for (const h of ['every:0', 'every:+5', 'every:05', 'every:', 'every: 5', 'Full']) {
      expect(() => buildHull(pts, { history: h as 'full' })).toThrow(TypeError);
      expect(() => buildHull(pts, { history: h as 'full' })).toThrow(`history '${h}'`);
      expect(() => execFileSync(cli(), ['hull', '--dist', 'in-ball', '-n', '200', '--history', h, '--format', 'none'], { stdio: 'pipe' })).toThrow(`history '${h}'`);
    }
  });

  it('bad values are RangeErrors, unknown words TypeErrors, each with the core message', () => {
    const pts = points('in-ball', 100, 1);
    expect(() => buildHull(pts, { maxBytes: 0 })).toThrow(RangeError);
    expect(() => buildHull(pts, { seed: 1.5 })).toThrow(RangeError);
    expect(() => buildHull(pts, { light: 'brightest' as 'random' })).toThrow(TypeError);
    const bad = Float64Array.from(pts);
    bad[7] = NaN;
    expect(() => buildHull(bad)).toThrow(RangeError);
    expect(() => buildHull(bad)).toThrow('point 2 has a non-finite y coordinate');
    expect(() => points('in-ball', 10, -1)).toThrow(RangeError);
  });
});

describe('HullView', () => {
  // a renderer's buffers, patched; then held to the snapshot of the version shown
  class Model {
    faces = new Uint32Array(0);
    count = 0;
    states = new Uint8Array(0);
    keys = new Uint32Array(0);
    apply(p: ReturnType<HullView['show']>): void {
      if (p.full) {
        this.faces = Uint32Array.from(p.faces);
      } else {
        const f = new Uint32Array(3 * p.faceCount);
        f.set(this.faces.subarray(0, Math.min(this.faces.length, f.length)));
        p.slots.forEach((s, i) => f.set(p.faces.subarray(3 * i, 3 * i + 3), 3 * s));
        this.faces = f;
      }
      this.count = p.faceCount;
      if (p.edited) {
        // an edited point set (a fork's): the buffers grow, the new points' states follow
        const n = p.points!.length / 3;
        expect(n).toBeGreaterThanOrEqual(this.states.length);
        const [s, k] = [new Uint8Array(n).fill(9), new Uint32Array(n)];
        s.set(this.states);
        k.set(this.keys);
        [this.states, this.keys] = [s, k];
      }
      if (p.pointsFull) {
        this.states = Uint8Array.from(p.states);
        this.keys = Uint32Array.from(p.keys);
      } else {
        p.indices.forEach((i, j) => {
          this.states[i] = p.states[j];
          this.keys[i] = p.keys[j];
        });
      }
    }
    check(h: History, step: number): void {
      const s = h.snapshot(step);
      expect(this.faces.length).toBe(3 * this.count);
      expect(canon(this.faces)).toEqual(canon(s.indices));
      expect(Array.from(this.states)).toEqual(Array.from(s.states));
      // pending points tinted by their face: the same face, the same key
      let p = 0;
      const byFace = new Map<string, number>();
      for (let i = 0; i < s.states.length; i++) {
        if (s.states[i] !== PointState.PENDING) {
          expect(this.keys[i]).toBe(0);
          continue;
        }
        const face = canon(s.pendingFaces.subarray(3 * p, 3 * p + 3))[0];
        p++;
        expect(this.keys[i]).not.toBe(0);
        const k = byFace.get(face);
        if (k === undefined) byFace.set(face, this.keys[i]);
        else expect(this.keys[i]).toBe(k);
      }
    }
  }

  it('patches a viewer from any version to any other, across futures and builds in progress', () => {
    const h = buildHull(points('in-ball', 3000, 4), { seed: 3 });
    const pending = Array.from(h.snapshot(60).states.entries())
      .filter(([, s]) => s === PointState.PENDING)
      .map(([i]) => i);
    const f = h.fork(60, { addPoints: Float64Array.of(0.1, 1.6, 0, -1.4, 0.2, 0.3), removePoints: pending.slice(0, 3) });
    const view = new HullView();
    const m = new Model();
    let seed = 7;
    const rnd = (n: number) => ((seed = (seed * 1103515245 + 12345) >>> 0) % n);
    let patches = 0;
    let at = 0;
    for (let i = 0; i < 120; i++) {
      // small moves mostly, a far jump or another future now and then
      const src = i % 10 < 7 ? h : f;
      const step = i % 5 === 0 ? rnd(src.length) : Math.min(src.length - 1, Math.max(0, at + rnd(7) - 2));
      at = step;
      const p = view.show(src, step);
      expect(p.step).toBe(step);
      if (!p.full) patches++;
      m.apply(p);
      m.check(src, step);
    }
    expect(patches).toBeGreaterThan(20);
    // from the parent's version to its fork's: the same points and two more, a patch
    m.apply(view.show(h, 60));
    m.check(h, 60);
    const onto = view.show(f, 60);
    expect([onto.newPoints, onto.edited, onto.full]).toEqual([false, true, false]);
    expect(Array.from(onto.moved)).toEqual([3000, 3001]);
    expect(Array.from(onto.points!)).toEqual(Array.from(f.points));
    m.apply(onto);
    m.check(f, 60);
    const back = view.show(h, 61);
    expect(back.newPoints).toBe(true);
    m.apply(back);
    m.check(h, 61);
    // a build in progress, shown as it goes, then its finished history
    const c = startHull(points('on-sphere', 2000, 9), { seed: 1 });
    while (!c.done) {
      c.advance(150);
      m.apply(view.show(c, c.length - 1));
    }
    const done = c.finish();
    const p = view.show(done, done.length - 1);
    expect(p.newPoints).toBe(false);
    m.apply(p);
    m.check(done, done.length - 1);
    // what a step did, for a caption
    const info = done.stepInfo(10);
    expect(info.light).toBe(done.snapshot(10).step.light);
    expect(info.summary!.tent).toBe(info.added.length / 3);
    expect(info.summary!.lit).toBe(info.removed.length / 3);
    expect(done.stepInfo(0).summary).toBeNull();
    expect(() => view.show(done, done.length)).toThrow(RangeError);
    view.free();
    for (const x of [h, f, done]) x.free();
  });
});

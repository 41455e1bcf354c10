// Histories as files in the package: save() and loadHistory() give every version back, forks
// included; files cross between WASM and the native CLI both ways; bad files are named errors.
import { execFileSync, spawnSync } from 'node:child_process';
import { mkdtempSync, readFileSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { fileURLToPath } from 'node:url';
import { beforeAll, describe, expect, it } from 'vitest';
import { DISTRIBUTIONS, History, buildDelaunay, buildHull, buildTerrain, decodeDem, delaunayPoints, init, loadDelaunay, loadHistory, loadTerrain, points } from '../js/index.js';
import { cli } from './support';

beforeAll(async () => {
  await init();
});

/** What a user reads of version k. */
function version(h: History, k: number) {
  const s = h.snapshot(k);
  return { indices: Array.from(s.indices), states: Array.from(s.states), pending: Array.from(s.pendingFaces), step: s.step };
}

function sameHistory(a: History, b: History) {
  expect(b.length).toBe(a.length);
  expect(b.points).toEqual(a.points);
  expect(b.editSummary).toBe(a.editSummary);
  // every counter (the build time differs between a native build and a WASM one, which JS times)
  expect({ ...b.stats, buildMs: 0 }).toEqual({ ...a.stats, buildMs: 0 });
  for (let k = 0; k < a.length; k++) {
    expect(version(b, k)).toEqual(version(a, k));
  }
}

describe('history files', () => {
  it('give every version of the five distributions back', () => {
    for (const d of DISTRIBUTIONS) {
      const h = buildHull(points(d, 400, 2), { seed: 3 });
      const bytes = h.save();
      expect(bytes).toBeInstanceOf(Uint8Array);
      expect(new TextDecoder().decode(bytes.subarray(0, 8))).toBe('PTRIHIST');
      const back = loadHistory(bytes);
      sameHistory(h, back);
      expect(back.stats.buildMs).toBe(h.stats.buildMs);
      expect(back.verify(back.length - 1)).toBe(true);
      // an ArrayBuffer reads the same; the loaded history saves the very same bytes
      const again = loadHistory(bytes.slice().buffer);
      expect(again.save()).toEqual(bytes);
      for (const x of [h, back, again]) x.free();
    }
  });

  it('keep a fork with its past, and fork again as the built one does', () => {
    const h = buildHull(points('on-sphere', 800, 1), { seed: 1 });
    const f = h.fork(200, { reseed: 7 });
    const back = loadHistory(f.save());
    sameHistory(f, back);
    expect(back.parent?.step).toBe(200);
    const g1 = f.fork(300, { reseed: 9 });
    const g2 = back.fork(300, { reseed: 9 });
    expect(version(g2, g2.length - 1)).toEqual(version(g1, g1.length - 1));
    for (const x of [h, f, back, g1, g2]) x.free();
  });

  it('cross between the package and the native CLI, both ways', () => {
    const dir = mkdtempSync(join(tmpdir(), 'ptri-hist-'));
    // native → WASM
    const file = join(dir, 'native.ptri');
    execFileSync(cli(), ['hull', '--dist', 'bord-heavy', '-n', '600', '--seed', '4', '--format', 'none', '--save', file]);
    const fromNative = loadHistory(new Uint8Array(readFileSync(file)));
    const built = buildHull(points('bord-heavy', 600, 4), { seed: 4 });
    sameHistory(built, fromNative);
    // WASM → native: version K written by `ptri open` is `ptri hull --step K`'s
    const mine = join(dir, 'wasm.ptri');
    writeFileSync(mine, built.save());
    const k = 150;
    const opened = execFileSync(cli(), ['open', mine, '--step', String(k), '--format', 'off', '--verify'], { encoding: 'utf8' });
    const fresh = execFileSync(cli(), ['hull', '--dist', 'bord-heavy', '-n', '600', '--seed', '4', '--step', String(k), '--format', 'off'], { encoding: 'utf8' });
    expect(opened).toBe(fresh);
    fromNative.free();
    built.free();
  });

  it('compact files replay every version, here and natively, both ways, with no predicate', () => {
    const dir = mkdtempSync(join(tmpdir(), 'ptri-compact-'));
    for (const [d, seed] of [['on-sphere', 2], ['pol-heavy', 5]] as const) {
      const h = buildHull(points(d, 700, seed), { seed });
      const compact = h.saveCompact();
      const full = h.save();
      expect(compact.length * 4).toBeLessThan(full.length);
      const back = loadHistory(compact);
      sameHistory(h, back);
      // the replayed store is the built one, word for word
      expect(back.save()).toEqual(full);
      // WASM → native: `ptri open` of the compact file writes version K as a fresh build does
      const mine = join(dir, `${d}.ptrih`);
      writeFileSync(mine, compact);
      const k = 333;
      const opened = execFileSync(cli(), ['open', mine, '--step', String(k), '--format', 'off'], { encoding: 'utf8' });
      const fresh = execFileSync(cli(), ['hull', '--dist', d, '-n', '700', '--seed', String(seed), '--step', String(k), '--format', 'off'], { encoding: 'utf8' });
      expect(opened).toBe(fresh);
      // native → WASM
      const native = join(dir, `${d}-native.ptrih`);
      execFileSync(cli(), ['hull', '--dist', d, '-n', '700', '--seed', String(seed), '--format', 'none', '--save', native, '--compact']);
      const fromNative = loadHistory(new Uint8Array(readFileSync(native)));
      sameHistory(h, fromNative);
      for (const x of [h, back, fromNative]) x.free();
    }
    // a future is not a compact file's: the message says to save it in full
    const root = buildHull(points('in-ball', 300, 1));
    const fork = root.fork(50, { reseed: 2 });
    expect(() => fork.saveCompact()).toThrow(/future .*save it in full/);
    root.free();
    fork.free();
  });

  it('refuse bad files with a message naming what is wrong', () => {
    const h = buildHull(points('in-ball', 200, 5));
    const bytes = h.save();
    const bad = (b: Uint8Array) => {
      try {
        loadHistory(b);
      } catch (e) {
        expect(e).toBeInstanceOf(Error);
        return (e as Error).message;
      }
      throw new Error('a bad file loaded');
    };
    expect(bad(bytes.subarray(0, bytes.length - 10))).toMatch(/^truncated history file: \d+ bytes, it should have \d+/);
    expect(bad(new TextEncoder().encode('OFF\n4 4 0\n'))).toMatch(/not a ptri history file/);
    const version = bytes.slice();
    version[8] = 7;
    expect(bad(version)).toBe('history file format version 7: this ptri reads version 1');
    const kind = bytes.slice();
    kind[12] = 3;
    expect(bad(kind)).toBe('a Delaunay history file, not a hull history');
    const flipped = bytes.slice();
    flipped[Math.floor(bytes.length / 2)] ^= 1;
    expect(bad(flipped)).toMatch(/^damaged history file: checksum/);
    expect(() => loadHistory('PTRIHIST' as unknown as Uint8Array)).toThrow(TypeError);
    // the saved history is untouched, and the module goes on
    expect(h.save()).toEqual(bytes);
    expect(h.verify(h.length - 1)).toBe(true);
    h.free();
  });

  it('the native CLI names a bad file too', () => {
    const dir = mkdtempSync(join(tmpdir(), 'ptri-hist-'));
    const file = join(dir, 'cut.ptri');
    const h = buildHull(points('in-ball', 100, 1));
    writeFileSync(file, h.save().subarray(0, 50));
    const r = spawnSync(cli(), ['open', file], { encoding: 'utf8' });
    expect(r.status).toBe(2);
    expect(r.stderr).toMatch(/cut\.ptri: truncated history file: 50 bytes/);
    h.free();
  });
});

describe('terrain history files', () => {
  it('give every version of a DEM back, and cross to the native CLI and back', () => {
    const text = readFileSync(new URL('../crates/ptri-terrain/tests/data/jacksboro.asc', import.meta.url));
    const g = decodeDem(new Uint8Array(text));
    const t = buildTerrain(g.heights, g.width, g.height, { maxError: 10 });
    const bytes = t.save();
    const back = loadTerrain(bytes);
    expect(back.length).toBe(t.length);
    expect(back.levels).toEqual(t.levels);
    for (const k of [0, 1, Math.floor(t.length / 2), t.length - 1]) expect(back.version(k)).toEqual(t.version(k));
    back.verify(back.length - 1);
    // WASM → native: the last mesh ptri open writes is the package's export of it
    const dir = mkdtempSync(join(tmpdir(), 'ptri-hist-'));
    const file = join(dir, 'jacksboro.ptrih');
    writeFileSync(file, bytes);
    execFileSync(cli(), ['open', file, '--out', join(dir, 'last.obj'), '--verify']);
    expect(readFileSync(join(dir, 'last.obj'))).toEqual(Buffer.from(t.export(t.length - 1, 'obj')));
    // native → WASM
    const native = join(dir, 'native.ptrih');
    execFileSync(cli(), ['terrain', '--input', fileURLToPath(new URL('../crates/ptri-terrain/tests/data/jacksboro.asc', import.meta.url)), '--max-error', '10', '--save', native]);
    const fromNative = loadTerrain(new Uint8Array(readFileSync(native)));
    expect(fromNative.levels).toEqual(t.levels);
    // a hull file is not a terrain file
    const h = buildHull(points('in-ball', 100, 1));
    expect(() => loadTerrain(h.save())).toThrow('a hull history file, not a terrain history');
    expect(() => loadHistory(bytes)).toThrow('a terrain history file, not a hull history');
    for (const x of [t, back, fromNative, h]) x.free();
  });
});

describe('Delaunay history files', () => {
  it('give every version back, with a fork, and cross to the native CLI and back', () => {
    const d = buildDelaunay(delaunayPoints('gaussian', 1500, 2));
    const f = d.fork(400, { addPoints: Float64Array.of(0.1, 0.2, 5, 5) });
    const back = loadDelaunay(f.save());
    expect(back.length).toBe(f.length);
    expect(back.parent?.step).toBe(400);
    for (const k of [0, 399, 400, 401, 1000, f.length - 1]) expect(back.snapshot(k).triangles).toEqual(f.snapshot(k).triangles);
    // WASM → native: version K written by ptri open is the package's
    const dir = mkdtempSync(join(tmpdir(), 'ptri-hist-'));
    const file = join(dir, 'd.ptrih');
    writeFileSync(file, d.save());
    const json = JSON.parse(execFileSync(cli(), ['open', file, '--step', '777', '--format', 'json', '--verify'], { encoding: 'utf8' }));
    expect(json.triangles.flat()).toEqual(Array.from(d.snapshot(777).triangles));
    // native → WASM
    const native = join(dir, 'native.ptrih');
    execFileSync(cli(), ['delaunay', '--dist', 'uniform', '-n', '800', '--save', native, '--format', 'none']);
    const fromNative = loadDelaunay(new Uint8Array(readFileSync(native)));
    const mine = buildDelaunay(delaunayPoints('uniform', 800, 1));
    expect(fromNative.length).toBe(mine.length);
    expect(fromNative.snapshot(500).triangles).toEqual(mine.snapshot(500).triangles);
    expect(() => loadDelaunay(buildHull(points('in-ball', 50, 1)).save())).toThrow('a hull history file, not a Delaunay history');
    for (const x of [d, f, back, fromNative, mine]) x.free();
  });
});

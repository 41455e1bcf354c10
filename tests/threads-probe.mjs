// The threads' probe, run in a process of its own (a process loads one build): `node
// tests/threads-probe.mjs single` or `... threads N` builds the same terrains, hull and Delaunay
// as the other and prints one JSON line with what each build gives (hashes of every version's
// mesh) and how the module was loaded, for tests/threads.test.ts to compare. A bad N is passed on
// to initThreads, which must refuse it.
import { createHash } from 'node:crypto';
import { readFileSync } from 'node:fs';
import * as core from '../js/core.js';
import { buildDelaunay, buildHull, buildTerrain, decodeDem, delaunayPoints, init, initThreads, points, threadCount } from '../js/index.js';

const [mode = 'single', asked] = process.argv.slice(2);
let loaded;
if (mode === 'single') {
  await init();
  loaded = { threads: 0, threaded: false, reason: 'init()' };
} else if (mode === 'after-init') {
  await init();
  loaded = await initThreads({ threads: 2 }).then(
    () => ({ error: null }),
    (e) => ({ error: String(e.message) }),
  );
  console.log(JSON.stringify({ loaded }));
  process.exit(0);
} else {
  const threads = asked === undefined ? undefined : Number.isNaN(Number(asked)) ? asked : Number(asked);
  try {
    loaded = await initThreads(threads === undefined ? {} : { threads });
  } catch (e) {
    console.log(JSON.stringify({ loaded: { error: `${e.name}: ${e.message}` } }));
    process.exit(0);
  }
}

const data = new URL('../crates/ptri-terrain/tests/data/', import.meta.url);
const hash = () => createHash('sha256');
const add = (h, a) => h.update(new Uint8Array(a.buffer, a.byteOffset, a.byteLength));

function terrain(file, maxError, every) {
  const d = decodeDem(readFileSync(new URL(file, data)));
  const t0 = performance.now();
  const t = buildTerrain(d.heights, d.width, d.height, { maxError });
  const ms = performance.now() - t0;
  const h = hash();
  // each version's figures, and the mesh of every `every`-th and the last: the record (on a pool
  // thread when threaded) wrote each of them
  for (const l of t.levels) h.update(`${l.points} ${l.triangles} ${l.maxError} ${l.rmse};`);
  for (let k = 0; k < t.length; k = k === t.length - 1 ? t.length : Math.min(k + every, t.length - 1)) {
    const m = t.version(k);
    add(h, m.positions);
    add(h, m.indices);
    h.update(`${m.maxError} ${m.rmse};`);
  }
  const out = { versions: t.length, points: t.levels[t.length - 1].points, sha: h.digest('hex'), ms };
  t.free();
  return out;
}

// every `every`-th version's triangles (and the last one's) of a hull or Delaunay history, hashed
function history(hs, every, triangles) {
  const h = hash();
  for (let k = 0; k < hs.length; k += every) add(h, triangles(hs.snapshot(k)));
  add(h, triangles(hs.snapshot(hs.length - 1)));
  const out = { versions: hs.length, sha: h.digest('hex') };
  hs.free();
  return out;
}
const hull = () => history(buildHull(points('in-ball', 20000, 3)), 7, (s) => s.indices);
// a hull asking for two threads: on the threaded build its store is written on a pool thread while
// this one plans each step (on the single-threaded build it runs on one thread); every version the same
const hullApart = () => history(buildHull(points('on-sphere', 20000, 3), { threads: 2, light: 'priority' }), 7, (s) => s.indices);
const hullOne = () => history(buildHull(points('on-sphere', 20000, 3), { threads: 1, light: 'priority' }), 7, (s) => s.indices);
const delaunay = () => history(buildDelaunay(delaunayPoints('uniform', 5000, 2)), 11, (s) => s.triangles);
// a Delaunay asking for two threads: each insertion planned here, made on the store by a pool
// thread (on the single-threaded build, one thread); every version and counter the same
function delaunayOn(threads) {
  const d = buildDelaunay(delaunayPoints('gaussian', 20000, 4), { threads });
  const { buildMs, ...counts } = d.stats;
  return { ...history(d, 13, (s) => s.triangles), counts };
}

const built = { bay: terrain('bay.png', 1, 1), jacksboro: terrain('jacksboro.asc', 5, 997), hull: hull(), hullApart: hullApart(), hullOne: hullOne(), delaunay: delaunay(), delaunayApart: delaunayOn(2), delaunayOne: delaunayOn(1) };
// terrain records, hull and Delaunay stores handed to the pool (the threaded build's own count), after the builds
const jobs = core.wasm.threadsJobs ? core.wasm.threadsJobs() : 0;
console.log(JSON.stringify({ loaded: { ...loaded, count: threadCount() }, jobs, ...built }));

// The threads' probe, run in a process of its own (a process loads one build): `node
// tests/threads-probe.mjs single` or `... threads N` builds the same terrains, hull and Delaunay
// as the other and prints one JSON line with what each build gives (hashes of every version's
// mesh) and how the module was loaded, for tests/threads.test.ts to compare. A bad N is passed on
// to initThreads, which must refuse it.
import { createHash } from 'node:crypto';
import { readFileSync } from 'node:fs';
import * as core from '../js/core.js';
import { buildDelaunay, buildDelaunayParallel, buildHull, buildHullParallel, buildTerrain, buildTerrainParallel, decodeDem, delaunayPoints, init, initThreads, points, threadCount } from '../js/index.js';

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
  return terrainOut(t, every, performance.now() - t0);
}

function terrainOut(t, every, ms) {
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
// the 20K-point sphere's versions have ~40K faces each: every 29th of its hulls' versions hashed
// (and every 61st of its forks'), which keeps a probe to a minute or two on a 2-core VM
const SPHERE_EVERY = 29;
const FORK_EVERY = 61;
const hull = () => history(buildHull(points('in-ball', 20000, 3)), 7, (s) => s.indices);
// a hull asking for two threads: on the threaded build its store is written on a pool thread while
// this one plans each step (on the single-threaded build it runs on one thread); every version the same
const hullApart = () => history(buildHull(points('on-sphere', 20000, 3), { threads: 2, light: 'priority' }), SPHERE_EVERY, (s) => s.indices);
const hullOne = () => history(buildHull(points('on-sphere', 20000, 3), { threads: 1, light: 'priority' }), SPHERE_EVERY, (s) => s.indices);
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

// The asynchronous builds: the same histories as the synchronous ones above; meanwhile this thread
// runs a 1 ms interval (on the threaded build the build runs on the pool and the interval keeps
// ticking; on the single-threaded one the build takes this thread) that reads another history.
const other = buildHull(points('in-ball', 2000, 5));
async function whileTicking(start) {
  let ticks = 0;
  let reads = 0;
  let last = performance.now();
  let gap = 0;
  const t = setInterval(() => {
    const now = performance.now();
    gap = Math.max(gap, now - last);
    last = now;
    ticks++;
    reads += other.snapshot(ticks % other.length).faceCount > 0 ? 1 : 0;
  }, 1);
  const t0 = performance.now();
  try {
    const r = await start();
    const ms = performance.now() - t0;
    gap = Math.max(gap, performance.now() - last);
    return { r, time: { ticks, reads, gap, ms } };
  } finally {
    clearInterval(t);
  }
}
const progress = [];
const jacks = decodeDem(readFileSync(new URL('jacksboro.asc', data)));
const hp = await whileTicking(() => buildHullParallel(points('on-sphere', 20000, 3), { light: 'priority' }));
const dp = await whileTicking(() => buildDelaunayParallel(delaunayPoints('gaussian', 20000, 4), { onProgress: (a, b) => progress.push([a, b]) }));
const tp = await whileTicking(() => buildTerrainParallel(jacks.heights, jacks.width, jacks.height, { maxError: 5 }));
const big = await whileTicking(() => buildHullParallel(points('on-sphere', 100000, 9), { light: 'priority', history: 'every:64' }));
const { buildMs, ...dpCounts } = dp.r.stats;
big.r.free();
const failures = {};
for (const [name, f] of Object.entries({
  length: () => buildHullParallel(new Float64Array(5)),
  nan: () => buildDelaunayParallel([0, 0, 1, NaN, 2, 2]),
  threads: () => buildDelaunayParallel([0, 0, 1, 0, 0, 1], { threads: 0 }),
  option: () => buildHullParallel(points('on-sphere', 10, 1), { thread: 2 }),
  grid: () => buildTerrainParallel(new Float64Array(5), 2, 2),
})) {
  failures[name] = await f().then(
    () => 'resolved',
    (e) => `${e.name}: ${e.message}`,
  );
}
const budget = await buildHullParallel(points('on-sphere', 20000, 3), { maxBytes: 200_000 }).then(
  () => null,
  (e) => ({ budget: e.budget === true, name: e.name, versions: e.history?.length ?? 0 }),
);
// forks: on one thread, on two (the store on a pool thread), and asynchronously with the parent
// freed while the future builds; the same versions
const baseHull = () => buildHull(points('on-sphere', 20000, 3), { light: 'priority' });
let b = baseHull();
const pendingAt = Array.from(b.snapshot(5000).states.entries()).filter(([, st]) => st === 0).map(([i]) => i);
const hullEdit = { addPoints: points('in-ball', 3000, 8), removePoints: pendingAt.slice(0, 3) };
const forkOne = history(b.fork(5000, hullEdit), FORK_EVERY, (s) => s.indices);
const forkTwo = history(b.fork(5000, hullEdit, { threads: 2 }), FORK_EVERY, (s) => s.indices);
let pending = b.forkParallel(5000, hullEdit);
b.free();
const forkAsync = history(await pending, FORK_EVERY, (s) => s.indices);
const baseDelaunay = () => buildDelaunay(delaunayPoints('gaussian', 20000, 4));
let d = baseDelaunay();
const dEdit = { addPoints: delaunayPoints('uniform', 2000, 6), removePoints: Array.from(d.pending(8000).slice(100, 102)) };
const dForkOne = history(d.fork(8000, dEdit), 13, (s) => s.triangles);
pending = d.forkParallel(8000, dEdit);
d.free();
const dForkAsync = history(await pending, 13, (s) => s.triangles);
// two futures of one version built at once (each a job on the pool; the paper's futures in parallel)
b = baseHull();
const reseeded = history(b.fork(5000, { reseed: 11 }), FORK_EVERY, (s) => s.indices);
const [fa, fb] = await Promise.all([b.forkParallel(5000, hullEdit, { threads: 1 }), b.forkParallel(5000, { reseed: 11 }, { threads: 1 })]);
b.free();
const atOnce = { edited: history(fa, FORK_EVERY, (s) => s.indices), reseeded: history(fb, FORK_EVERY, (s) => s.indices), reseededInTurn: reseeded };
const forkFailures = {};
b = baseHull();
d = baseDelaunay();
for (const [name, f] of Object.entries({
  step: () => b.forkParallel(b.length, {}),
  threads: () => b.forkParallel(1, {}, { threads: 0 }),
  option: () => b.forkParallel(1, {}, { thread: 2 }),
  edit: () => b.forkParallel(1, { addPoints: [1, 2] }),
  odd: () => d.forkParallel(1, { addPoints: [1, 2, 3] }),
})) {
  forkFailures[name] = await (async () => f())().then(
    () => 'resolved',
    (e) => `${e.name}: ${e.message}`,
  );
}
b.free();
d.free();
const forks = { hull: { one: forkOne, two: forkTwo, async: forkAsync }, atOnce, delaunay: { one: dForkOne, async: dForkAsync }, failures: forkFailures };
// stopping builds: an AbortSignal aborted before the call, right after it, or once the build has
// reported progress; the promise rejects with the signal's reason, the pool goes on with the next
// build (at once: the stopped job ends at its next look), whose versions are the same as ever
const jobsBefore = core.wasm.threadsJobs ? core.wasm.threadsJobs() : 0;
const outcome = (p) => p.then(
  (r) => {
    r.free();
    return 'resolved';
  },
  (e) => `${e.name}: ${e.message}`,
);
const stops = {};
stops.before = await outcome(buildHullParallel(points('on-sphere', 1000, 1), { signal: AbortSignal.abort() }));
stops.jobsBefore = (core.wasm.threadsJobs ? core.wasm.threadsJobs() : 0) - jobsBefore;
stops.badSignal = await outcome(buildHullParallel(points('on-sphere', 1000, 1), { signal: 3 }));
stops.badProgress = await outcome(buildTerrainParallel(jacks.heights, jacks.width, jacks.height, { onProgress: 'x' }));
{
  const ac = new AbortController();
  const p = buildDelaunayParallel(delaunayPoints('uniform', 5000, 1), { signal: ac.signal });
  ac.abort(new Error('mine'));
  stops.reason = await outcome(p);
}
const hullProgress = [];
{
  const ac = new AbortController();
  const n = 200000;
  let abortedAt = 0;
  const p = buildHullParallel(points('on-sphere', n, 12), {
    signal: ac.signal,
    onProgress: (done, total) => {
      hullProgress.push([done, total]);
      if (!abortedAt && done > n / 10) {
        abortedAt = performance.now();
        ac.abort();
      }
    },
  });
  stops.midway = await outcome(p);
  const rejectedMs = performance.now() - abortedAt;
  // the next build on the pool: it starts once the stopped one has ended
  const again = points('on-sphere', 20000, 3);
  const t0 = performance.now();
  const built = await buildHullParallel(again, { light: 'priority' });
  const nextMs = performance.now() - t0;
  // the whole build, unstopped, for its time
  const t1 = performance.now();
  (await buildHullParallel(points('on-sphere', n, 12))).free();
  stops.after = { rejectedMs, nextMs, fullMs: performance.now() - t1, next: history(built, SPHERE_EVERY, (s) => s.indices), progress: hullProgress };
}
{
  // a whole build's progress: rising, to every point considered
  const seen = [];
  const h = await buildHullParallel(points('in-ball', 100000, 4), { onProgress: (a, b) => seen.push([a, b]) });
  h.free();
  stops.progress = { calls: seen.length, rising: seen.every((p, i) => i === 0 || p[0] >= seen[i - 1][0]), first: seen[0] ?? null, last: seen.at(-1) ?? null };
}
for (const [name, start] of Object.entries({
  delaunay: (signal) => buildDelaunayParallel(delaunayPoints('gaussian', 300000, 2), { signal }),
  terrain: (signal) => buildTerrainParallel(jacks.heights, jacks.width, jacks.height, { maxError: 0, signal }),
  fork: (signal) => {
    const base = buildHull(points('on-sphere', 2000, 2), { history: 'none' });
    const f = base.forkParallel(1000, { addPoints: points('on-sphere', 300000, 3) }, { signal });
    base.free();
    return f;
  },
})) {
  const ac = new AbortController();
  const t0 = performance.now();
  setTimeout(() => ac.abort(), 40);
  const r = await outcome(start(ac.signal));
  stops[name] = { r, ms: performance.now() - t0 };
}
const parallel = {
  forks,
  hull: history(hp.r, SPHERE_EVERY, (s) => s.indices),
  delaunay: { ...history(dp.r, 13, (s) => s.triangles), counts: dpCounts },
  terrain: (({ ms, ...t }) => t)(terrainOut(tp.r, 997, 0)),
  times: { hull: hp.time, delaunay: dp.time, terrain: tp.time, big: big.time },
  progress: { calls: progress.length, rising: progress.every((p, i) => i === 0 || p[0] >= progress[i - 1][0]), last: progress.at(-1) ?? null },
  failures,
  budget,
  stops,
  // the jobs of the builds and forks above (the stops' are not counted: where a stop lands decides
  // whether a stopped build had started its store's)
  jobs: jobsBefore - jobs,
};
console.log(JSON.stringify({ loaded: { ...loaded, count: threadCount() }, jobs, ...built, parallel }));

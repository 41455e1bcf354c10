// `npm run stress [-- MINUTES]` (default 2; or PTRI_STRESS_MINUTES): builds, forks, unions,
// step-by-step constructions, terrain builds and queries, Delaunay builds and forks, and frees, in a loop in one process for
// that long, with some wrong calls mixed in. Reports the operations made, the errors (expected:
// the wrong calls; unexpected: anything else, which fails the run), and the module's live bytes
// after the first round and at the end with everything freed: a leak fails the run.
import { buildDelaunay, buildHull, buildTerrain, delaunayPoints, init, points, startHull, startTerrain, wasmLiveBytes, wasmMemoryBytes } from '../js/index.js';

const minutes = Number(process.argv[2] ?? process.env.PTRI_STRESS_MINUTES ?? 2);
if (!(minutes > 0)) {
  console.error(`stress: minutes must be a positive number, got ${process.argv[2]}`);
  process.exit(2);
}
await init();

let seed = 12345;
const rnd = (n) => {
  seed = (Math.imul(seed, 1664525) + 1013904223) >>> 0;
  return seed % n;
};
const dists = ['on-sphere', 'in-ball', 'bord-heavy', 'eq-heavy', 'pol-heavy'];
const counts = { ops: 0, expected: 0, unexpected: 0, hulls: 0, forks: 0, unions: 0, constructions: 0, terrains: 0, delaunays: 0, verified: 0 };
const families = ['uniform', 'gaussian', 'grid', 'degenerate'];
const problems = [];

/** A call that must work. */
function must(what, f) {
  counts.ops++;
  try {
    return f();
  } catch (e) {
    counts.unexpected++;
    if (problems.length < 10) problems.push(`${what}: ${e instanceof Error ? e.message : String(e)}`);
    return undefined;
  }
}
/** A wrong call: it must throw an Error (not trap). */
function wrong(what, f) {
  counts.ops++;
  try {
    f();
    counts.unexpected++;
    if (problems.length < 10) problems.push(`${what}: no error`);
  } catch (e) {
    // a budget error carries the steps that fit: the caller frees them
    e?.history?.free();
    e?.terrain?.free();
    if (e instanceof Error && !(e instanceof WebAssembly.RuntimeError)) counts.expected++;
    else {
      counts.unexpected++;
      if (problems.length < 10) problems.push(`${what}: trapped or threw a non-Error: ${String(e)}`);
    }
  }
}

function heights(w, h, s) {
  const a = new Float64Array(w * h);
  for (let i = 0; i < a.length; i++) a[i] = Math.sin((i % w) * 0.11 * s) * 40 + Math.cos(Math.floor(i / w) * 0.07) * 25 + ((i * 7919) % 13);
  return a;
}

/** One round: a handful of objects made, used, checked and freed. */
function round() {
  const live = [];
  const n = 1000 + rnd(20000);
  const h = must('buildHull', () => buildHull(points(dists[rnd(5)], n, rnd(1000)), { seed: rnd(100), history: rnd(4) === 0 ? 'every:8' : 'full' }));
  if (!h) return;
  counts.hulls++;
  live.push(h);
  const last = h.length - 1;
  const before = Array.from(h.snapshot(last).indices).join(',');
  for (let i = 0; i < 3; i++) {
    const step = rnd(h.length);
    // remove one point that is still pending at that step (only those can be edited)
    const states = h.snapshot(step).states;
    const pending = [];
    for (let q = 0; q < states.length && pending.length < 50; q += 1 + rnd(40)) if (states[q] === 0) pending.push(q);
    const removePoints = pending.length ? [pending[rnd(pending.length)]] : [];
    const f = must('fork', () => h.fork(step, { addPoints: points('on-sphere', 50 + rnd(200), rnd(100)).map((x) => x * 1.5), removePoints }));
    if (f) {
      counts.forks++;
      live.push(f);
      if (rnd(3) === 0 && must('verify', () => f.verify(f.length - 1))) counts.verified++;
    }
  }
  const u = must('union', () => live[1] && h.union(last, live[1], live[1].length - 1));
  if (u) {
    counts.unions++;
    live.push(u);
  }
  const c = must('startHull', () => startHull(points('in-ball', 2000 + rnd(5000), rnd(50))));
  if (c) {
    counts.constructions++;
    while (must('advance', () => c.advance(500)) > 0);
    const ch = must('finish', () => c.finish());
    if (ch) live.push(ch);
  }
  const w = 40 + rnd(160);
  const t = must('buildTerrain', () => buildTerrain(heights(w, w, 1 + rnd(5)), w, w, { maxError: 0.5 + rnd(5) }));
  if (t) {
    counts.terrains++;
    must('meshAt', () => t.meshAt(rnd(t.length + 10)));
    must('meshAtError', () => t.meshAtError(rnd(10)));
    must('export', () => t.export(rnd(t.length), ['obj', 'stl', 'ply', 'glb'][rnd(4)]));
    live.push(t);
  }
  const b = must('startTerrain', () => startTerrain(heights(64, 64, 2), 64, 64, { maxError: 1 }));
  if (b) {
    while (must('terrain advance', () => b.advance(100)));
    const bt = must('terrain finish', () => b.finish());
    if (bt) live.push(bt);
  }
  const d = must('buildDelaunay', () => buildDelaunay(delaunayPoints(families[rnd(4)], 500 + rnd(20000), rnd(1000)), { history: rnd(3) === 0 ? 'every:8' : 'full' }));
  if (d && d.dimension === 2) {
    counts.delaunays++;
    live.push(d);
    const dBefore = Array.from(d.snapshot(d.length - 1).triangles).join(',');
    const step = rnd(d.length);
    const pend = must('pending', () => d.pending(step)) ?? [];
    const df = must('Delaunay fork', () => d.fork(step, { addPoints: delaunayPoints('uniform', 20 + rnd(300), rnd(100)), removePoints: pend.slice(0, rnd(3)) }));
    if (df) {
      live.push(df);
      if (rnd(2) === 0 && must('Delaunay verify', () => df.verify(df.length - 1))) counts.verified++;
      const ff = must('fork of a fork', () => df.fork(Math.max(0, df.length - 1 - rnd(Math.max(1, df.length - step))), { addPoints: [1e-300, 1e300, -1e300, 5e-324] }));
      if (ff) {
        live.push(ff);
        if (must('Delaunay verify', () => ff.verify(ff.length - 1))) counts.verified++;
      }
    }
    wrong('Delaunay fork with a seed', () => d.fork(0, { reseed: 3 }));
    wrong('Delaunay budget', () => buildDelaunay(delaunayPoints('uniform', 20000, 1), { maxBytes: 100000 }));
    if (Array.from(d.snapshot(d.length - 1).triangles).join(',') !== dBefore) {
      counts.unexpected++;
      problems.push('a live Delaunay version changed');
    }
  } else if (d) live.push(d);
  // wrong calls, mixed in
  wrong('snapshot out of range', () => h.snapshot(h.length + rnd(5)));
  wrong('fork with NaN', () => h.fork(0, { addPoints: [NaN, 0, 0] }));
  wrong('terrain of the wrong length', () => buildTerrain(new Float64Array(10), 4, 4));
  wrong('budget', () => buildHull(points('on-sphere', 20000, 1), { maxBytes: 100000 }));
  // nothing made since changed the first history's last version
  if (Array.from(h.snapshot(last).indices).join(',') !== before) {
    counts.unexpected++;
    problems.push('a live version changed');
  }
  for (const x of live) x.free();
}

const t0 = Date.now();
round(); // the first round sets up the allocator's pools; leaks are counted after it
const start = wasmLiveBytes();
let rounds = 1;
while (Date.now() - t0 < minutes * 60_000) {
  round();
  rounds++;
}
const end = wasmLiveBytes();
const leak = end - start;
console.log(`ptri stress: ${minutes} min, ${rounds} rounds, ${counts.ops} operations`);
console.log(`  made: ${counts.hulls} hulls, ${counts.forks} forks, ${counts.unions} unions, ${counts.constructions} step-by-step builds, ${counts.terrains} terrains, ${counts.delaunays} Delaunay histories; ${counts.verified} versions verified`);
console.log(`  errors: ${counts.expected} expected (wrong calls, each an Error), ${counts.unexpected} unexpected`);
console.log(`  live bytes after round 1: ${start}; at the end, all freed: ${end} (difference ${leak}); WebAssembly memory ${wasmMemoryBytes()} bytes (it only grows)`);
for (const p of problems) console.log(`  problem: ${p}`);
if (counts.unexpected > 0 || leak > 1 << 20) {
  console.log('stress: FAILED');
  process.exit(1);
}
console.log('stress: ok');

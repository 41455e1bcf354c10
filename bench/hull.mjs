// npm run bench: ptri (WASM) against three.js ConvexHull and quickhull3d in one Node process, on
// the same points. A benchmark, not a test: it prints a table with ratios.
import { ConvexHull } from 'three/examples/jsm/math/ConvexHull.js';
import { Vector3 } from 'three';
import qh from 'quickhull3d';
import { execFileSync } from 'node:child_process';
import { existsSync } from 'node:fs';
import { buildHull, init, initThreads, points } from '../js/index.js';

// PTRI_BENCH_THREADS=2: the threaded build (a pool of that many workers), and a column of builds on
// two threads (the store written on a pool thread while this one plans each step)
const pool = Number(process.env.PTRI_BENCH_THREADS ?? 0);
const loaded = pool > 0 ? await initThreads({ threads: pool }) : (await init(), null);
const two = loaded?.threaded === true;
const quickhull = qh.default ?? qh;
const sizes = (process.env.PTRI_BENCH_SIZES ?? '100000,524288').split(',').map(Number);
const dists = (process.env.PTRI_BENCH_DISTS ?? 'on-sphere,in-ball').split(',');
const native = new URL('../crates/target/release/ptri', import.meta.url).pathname;

function time(f) {
  const t = performance.now();
  const r = f();
  return [performance.now() - t, r];
}

function nativeFull(dist, n) {
  if (!existsSync(native)) return NaN;
  const r = execFileSync('sh', ['-c', `"${native}" hull --dist ${dist} -n ${n} --format none --stats --history full --threads 1 2>&1 >/dev/null`], {
    encoding: 'utf8',
  });
  return JSON.parse(r.trim()).hull_ms;
}

const fmt = (x) => (Number.isFinite(x) ? x.toFixed(0) : 'n/a');
const ratio = (a, b) => (Number.isFinite(a) && Number.isFinite(b) && b > 0 ? (a / b).toFixed(2) : 'n/a');

console.log(
  `ptri bench (Node ${process.version}): ms per build, best of ${process.env.PTRI_BENCH_ROUNDS ?? 3} interleaved rounds, same points for every library`,
);
if (loaded) console.log(`threads: ${JSON.stringify(loaded)}`);
console.log();
console.log(
  '| distribution | n | ptri wasm, full history | ptri wasm, no history | ptri wasm, full, furthest light | native ptri, full history | three.js ConvexHull | quickhull3d | three / ptri full | quickhull3d / ptri full | three / ptri full furthest | ptri wasm / native |' +
    (two ? ' ptri wasm, full, 2 threads | three / ptri full 2 thr | 2 thr vs 1 |' : ''),
);
console.log('|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|' + (two ? '---:|---:|---:|' : ''));
const rounds = Number(process.env.PTRI_BENCH_ROUNDS ?? 3);
for (const dist of dists) {
  for (const n of sizes) {
    const pts = points(dist, n, 1);
    const vecs = [];
    for (let i = 0; i < n; i++) vecs.push(new Vector3(pts[3 * i], pts[3 * i + 1], pts[3 * i + 2]));
    const arr = [];
    for (let i = 0; i < n; i++) arr.push([pts[3 * i], pts[3 * i + 1], pts[3 * i + 2]]);
    // best of `rounds` interleaved runs of each
    let [full, none, three, qhm, nat, far, full2] = [Infinity, Infinity, Infinity, Infinity, Infinity, Infinity, Infinity];
    let faces = 0;
    let threeFaces = 0;
    let qhFaces = 0;
    for (let r = 0; r < rounds; r++) {
      const [tf, h] = time(() => buildHull(pts, { seed: 1, history: 'full' }));
      full = Math.min(full, tf);
      faces = h.snapshot(h.length - 1).faceCount;
      h.free();
      if (two) {
        const [t2, h2t] = time(() => buildHull(pts, { seed: 1, history: 'full', threads: 2 }));
        full2 = Math.min(full2, t2);
        h2t.free();
      }
      const [tn, h2] = time(() => buildHull(pts, { seed: 1, history: 'none' }));
      none = Math.min(none, tn);
      h2.free();
      const [tr, h3] = time(() => buildHull(pts, { seed: 1, history: 'full', light: 'furthest' }));
      far = Math.min(far, tr);
      h3.free();
      const [tt, th] = time(() => new ConvexHull().setFromPoints(vecs));
      three = Math.min(three, tt);
      threeFaces = th.faces.length;
      const [tq, qf] = time(() => quickhull(arr));
      qhm = Math.min(qhm, tq);
      qhFaces = qf.length;
      nat = Math.min(nat, nativeFull(dist, n));
    }
    console.log(
      `| ${dist} | ${n} | ${fmt(full)} | ${fmt(none)} | ${fmt(far)} | ${fmt(nat)} | ${fmt(three)} | ${fmt(qhm)} | ${ratio(three, full)} | ${ratio(qhm, full)} | ${ratio(three, far)} | ${ratio(full, nat)} |` +
        (two ? ` ${fmt(full2)} | ${ratio(three, full2)} | ${ratio(full, full2)} |` : ''),
    );
    if (Math.abs(threeFaces - faces) > faces * 0.02 || Math.abs(qhFaces - faces) > faces * 0.02) {
      console.log(`  (face counts: ptri ${faces}, three.js ${threeFaces}, quickhull3d ${qhFaces})`);
    }
  }
}

// Futures as cheap as the paper promises: a fork shares its prefix, so adding k points to the last
// version of an n-point history costs O(k log n) plus what changes, against building all n + k.
// Two kinds of added points: new samples of the same sphere (a small change), and points 15%
// outside it, which bury every face (the change is the whole hull: O(n) by nature).
{
  const n = Number(process.env.PTRI_BENCH_FORK_N ?? 200000);
  const k = Number(process.env.PTRI_BENCH_FORK_K ?? 2000);
  const base = points('on-sphere', n, 1);
  const h = buildHull(base, { seed: 1, history: 'full' });
  console.log();
  console.log(`Forks of the last version of a ${n}-point OnSphere history (every version kept), +${k} points, best of ${rounds} interleaved rounds:`);
  console.log();
  console.log('| added points | fork ms | rebuild of all n + k, ms | fork / rebuild | same final hull |');
  console.log('|---|---:|---:|---:|---|');
  for (const [label, scale] of [['on the sphere (new samples)', 1], ['15% outside (bury the hull)', 1.15]]) {
    const extra = points('on-sphere', k, 7).map((x) => x * scale);
    const all = new Float64Array(3 * (n + k));
    all.set(base);
    all.set(extra, 3 * n);
    let [tf, tb] = [Infinity, Infinity];
    let same = true;
    // the faces as a set, each turned to start at its smallest index
    const faceSet = (ix) => {
      const out = [];
      for (let i = 0; i < ix.length; i += 3) {
        const [a, b, c] = [ix[i], ix[i + 1], ix[i + 2]];
        out.push(a < b && a < c ? `${a},${b},${c}` : b < c ? `${b},${c},${a}` : `${c},${a},${b}`);
      }
      return out.sort().join(';');
    };
    for (let r = 0; r < rounds; r++) {
      const [a, f] = time(() => h.fork(h.length - 1, { addPoints: extra }));
      const [b, g] = time(() => buildHull(all, { seed: 1, history: 'full' }));
      tf = Math.min(tf, a);
      tb = Math.min(tb, b);
      if (r === 0) same = faceSet(f.snapshot(f.length - 1).indices) === faceSet(g.snapshot(g.length - 1).indices);
      f.free();
      g.free();
    }
    console.log(`| ${label} | ${fmt(tf)} | ${fmt(tb)} | ${ratio(tf, tb)} | ${same ? 'yes' : 'NO'} |`);
  }
  h.free();
}

// npm run bench:delaunay: ptri's persistent Delaunay triangulation (WASM, with and without
// history) against delaunator in one Node process on the same points, and the native build in
// the same run. A benchmark, not a test: it prints a table with ratios. `ptri bench delaunay`
// gives the native build against spade.
import Delaunator from 'delaunator';
import { execFileSync } from 'node:child_process';
import { existsSync } from 'node:fs';
import { POINT_FAMILIES, buildDelaunay, delaunayPoints, init, initThreads } from '../js/index.js';

// PTRI_BENCH_THREADS=2: the threaded build (a pool of that many workers), and columns of builds on
// two threads (each insertion planned here, made on the store by a pool thread), natively too
const pool = Number(process.env.PTRI_BENCH_THREADS ?? 0);
const loaded = pool > 0 ? await initThreads({ threads: pool }) : (await init(), null);
const two = loaded?.threaded === true;
const sizes = (process.env.PTRI_BENCH_SIZES ?? '100000,1000000').split(',').map(Number);
const fams = (process.env.PTRI_BENCH_FAMILIES ?? POINT_FAMILIES.join(',')).split(',');
const rounds = Number(process.env.PTRI_BENCH_ROUNDS ?? 2);
const native = new URL('../crates/target/release/ptri', import.meta.url).pathname;

function time(f) {
  const t = performance.now();
  const r = f();
  return [performance.now() - t, r];
}

function nativeMs(fam, n, history, threads = 1) {
  if (!existsSync(native)) return NaN;
  const r = execFileSync('sh', ['-c', `"${native}" delaunay --dist ${fam} -n ${n} --format none --stats --history ${history} --threads ${threads} 2>&1 >/dev/null`], {
    encoding: 'utf8',
  });
  return JSON.parse(r.trim()).build_ms;
}

const fmt = (x) => (Number.isFinite(x) ? x.toFixed(0) : 'n/a');
const ratio = (a, b) => (Number.isFinite(a) && Number.isFinite(b) && b > 0 ? (a / b).toFixed(2) : 'n/a');

console.log(`ptri Delaunay bench (Node ${process.version}): ms per build, best of ${rounds} interleaved rounds, same points for every library`);
if (loaded) console.log(`threads: ${JSON.stringify(loaded)}`);
console.log();
const twoHead = two ? ' wasm none 2 thr | wasm full 2 thr | native none 2 thr | native full 2 thr | wasm full 2 thr / delaunator | wasm full 2 vs 1 | native full 2 vs 1 |' : '';
console.log(`| family | n | triangles | delaunator triangles | ptri wasm, no history | ptri wasm, full history | delaunator | native ptri, no history | native ptri, full | wasm none / delaunator | wasm full / delaunator | wasm B/version |${twoHead}`);
console.log(`|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|${two ? '---:|'.repeat(7) : ''}`);
for (const fam of fams) {
  for (const n of sizes) {
    const pts = delaunayPoints(fam, n, 1);
    let [none, full, del, natNone, natFull] = [Infinity, Infinity, Infinity, Infinity, Infinity];
    let [none2, full2, natNone2, natFull2] = [Infinity, Infinity, Infinity, Infinity];
    let tris = 0;
    let delTris = 0;
    let bytes = NaN;
    for (let r = 0; r < rounds; r++) {
      const [tn, d1] = time(() => buildDelaunay(pts, { history: 'none' }));
      none = Math.min(none, tn);
      d1.free();
      const [tf, d2] = time(() => buildDelaunay(pts, { history: 'full' }));
      full = Math.min(full, tf);
      tris = d2.snapshot(d2.length - 1).triangleCount;
      bytes = d2.memoryBytes / d2.length;
      d2.free();
      if (two) {
        const [tn2, e1] = time(() => buildDelaunay(pts, { history: 'none', threads: 2 }));
        none2 = Math.min(none2, tn2);
        e1.free();
        const [tf2, e2] = time(() => buildDelaunay(pts, { history: 'full', threads: 2 }));
        full2 = Math.min(full2, tf2);
        if (e2.snapshot(e2.length - 1).triangleCount !== tris) throw new Error(`${fam} ${n}: two threads gave another triangulation`);
        e2.free();
        natNone2 = Math.min(natNone2, nativeMs(fam, n, 'none', 2));
        natFull2 = Math.min(natFull2, nativeMs(fam, n, 'full', 2));
      }
      const [td, t] = time(() => new Delaunator(pts));
      del = Math.min(del, td);
      delTris = t.triangles.length / 3;
      natNone = Math.min(natNone, nativeMs(fam, n, 'none'));
      natFull = Math.min(natFull, nativeMs(fam, n, 'full'));
    }
    const twoCols = two
      ? ` ${fmt(none2)} | ${fmt(full2)} | ${fmt(natNone2)} | ${fmt(natFull2)} | ${ratio(full2, del)} | ${ratio(full, full2)} | ${ratio(natFull, natFull2)} |`
      : '';
    console.log(
      `| ${fam} | ${n} | ${tris} | ${delTris} | ${fmt(none)} | ${fmt(full)} | ${fmt(del)} | ${fmt(natNone)} | ${fmt(natFull)} | ${ratio(none, del)} | ${ratio(full, del)} | ${fmt(bytes)} |${twoCols}`,
    );
  }
}

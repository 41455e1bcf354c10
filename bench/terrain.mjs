// npm run bench:terrain: ptri's greedy insertion (WASM package and native CLI, every version kept)
// against delatin (npm) on the same heights at the same max error, in one run. A benchmark, not a
// test: it prints a table with ratios against delatin measured in the same run.
//
// Rows: bay.png and fuji.png (Terrain-RGB tiles, max error 1 and 0.2), the Jacksboro DEM (20, 5),
// and a 4097 x 4097 fractal grid (diamond-square, seeded) to 0.1% of its range or 1,000,000
// points. Env: PTRI_TILES (comma-separated subset of bay.png,fuji.png,jacksboro.asc,fractal),
// PTRI_ROUNDS (best of N interleaved rounds, default 1), PTRI_REFERENCE=1 (also time the reference
// build on the paper's complex, slow), PTRI_THREADS (the threaded build's pool, default 2).
//
// hmm (C++, through pydelatin) is the native peer where `python3 -c 'import pydelatin'` works
// (`pip install pydelatin`); else its column says n/a and why.
//
// The threaded WASM column runs in a worker thread of this process that loaded the threaded build
// (initThreads: its pool's threads record the versions while the worker inserts), timed there
// around the same buildTerrain call, interleaved with the others in each round.
import Delatin from 'delatin';
import { Worker, isMainThread, parentPort, workerData } from 'node:worker_threads';
import { buildTerrain, decodeDem, init, initThreads, wasmMemoryBytes } from '../js/index.js';

if (!isMainThread) {
  const t = await initThreads({ threads: workerData.threads });
  parentPort.postMessage({ ready: t });
  parentPort.on('message', ({ h, width, height, e, maxPoints }) => {
    const t0 = performance.now();
    const wt = buildTerrain(h, width, height, { maxError: e, maxPoints });
    const ms = performance.now() - t0;
    const lv = wt.levels;
    const points = lv[lv.length - 1].points;
    wt.free();
    parentPort.postMessage({ ms, points });
  });
  await new Promise(() => {});
}
import { PNG } from 'pngjs';
import { execFileSync } from 'node:child_process';
import { readFileSync, writeFileSync, mkdtempSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';

await init();
const native = new URL('../crates/target/release/ptri', import.meta.url).pathname;
const dataDir = new URL('../../shared/data/', import.meta.url).pathname;
const fixtures = new URL('../crates/ptri-terrain/tests/data/', import.meta.url).pathname;
const tiles = (process.env.PTRI_TILES ?? 'bay.png,fuji.png,jacksboro.asc,fractal').split(',');
const rounds = Number(process.env.PTRI_ROUNDS ?? 1);
const withReference = process.env.PTRI_REFERENCE === '1';
const tmp = mkdtempSync(join(tmpdir(), 'ptri-bench-'));
const threads = Number(process.env.PTRI_THREADS ?? 2);

// the threaded build, in a worker of its own (a thread loads one build)
const mt = new Worker(new URL(import.meta.url), { workerData: { threads } });
const mtLoaded = await new Promise((resolve, reject) => {
  mt.once('message', (m) => resolve(m.ready));
  mt.once('error', reject);
});
if (!mtLoaded.threaded) throw new Error(`bench:terrain: the threaded build did not load: ${mtLoaded.reason}`);
// hmm through pydelatin, when installed
const hmmScript = new URL('./hmm.py', import.meta.url).pathname;
let hmmWhy = '';
try {
  execFileSync('python3', ['-c', 'import pydelatin, numpy'], { stdio: 'ignore' });
} catch {
  hmmWhy = 'pydelatin is not installed (pip install pydelatin)';
}
function hmm(path, width, height, e, maxPoints) {
  const out = execFileSync('python3', [hmmScript, path, String(width), String(height), String(e), ...(maxPoints ? [String(maxPoints)] : [])], { encoding: 'utf8' });
  return JSON.parse(out.trim().split('\n').pop());
}

let pending = null;
mt.on('message', (m) => pending?.resolve(m));
mt.on('error', (e) => pending?.reject(e));
function buildThreaded(job) {
  return new Promise((resolve, reject) => {
    pending = { resolve, reject };
    mt.postMessage(job);
  });
}

function file(name) {
  for (const d of [dataDir, fixtures]) {
    try {
      readFileSync(d + name, { flag: 'r' });
      return d + name;
    } catch {}
  }
  throw new Error(`bench:terrain: ${name} not found in ${dataDir} or ${fixtures}`);
}

function terrainRgb(path) {
  const png = PNG.sync.read(readFileSync(path));
  const h = new Float64Array(png.width * png.height);
  for (let i = 0; i < h.length; i++) {
    const [r, g, b] = [png.data[4 * i], png.data[4 * i + 1], png.data[4 * i + 2]];
    h[i] = (r * 65536 + g * 256 + b) / 10 - 10000;
  }
  return { width: png.width, height: png.height, h };
}

// diamond-square on a (2^k + 1)^2 grid, integer heights (so the .asc the CLI reads is exact)
function fractal(k, seed) {
  const n = (1 << k) + 1;
  const h = new Float64Array(n * n);
  let s = seed >>> 0;
  const rnd = () => {
    s = (Math.imul(s, 1664525) + 1013904223) >>> 0;
    return s / 4294967296 - 0.5;
  };
  let amp = 4000;
  for (let step = n - 1; step > 1; step >>= 1, amp *= 0.55) {
    const half = step >> 1;
    for (let y = half; y < n; y += step)
      for (let x = half; x < n; x += step) {
        const a = h[(y - half) * n + x - half], b = h[(y - half) * n + x + half];
        const c = h[(y + half) * n + x - half], d = h[(y + half) * n + x + half];
        h[y * n + x] = (a + b + c + d) / 4 + rnd() * amp;
      }
    for (let y = 0; y < n; y += half)
      for (let x = (y / half) % 2 === 0 ? half : 0; x < n; x += step) {
        let sum = 0, cnt = 0;
        for (const [dx, dy] of [[-half, 0], [half, 0], [0, -half], [0, half]]) {
          const xx = x + dx, yy = y + dy;
          if (xx >= 0 && xx < n && yy >= 0 && yy < n) {
            sum += h[yy * n + xx];
            cnt++;
          }
        }
        h[y * n + x] = sum / cnt + rnd() * amp;
      }
  }
  for (let i = 0; i < h.length; i++) h[i] = Math.round(h[i]);
  return { width: n, height: n, h };
}

function writeAsc(path, { width, height, h }) {
  const rows = [`ncols ${width}`, `nrows ${height}`, 'xllcorner 0', 'yllcorner 0', 'cellsize 1'];
  for (let y = 0; y < height; y++) rows.push(Array.from(h.subarray(y * width, (y + 1) * width)).join(' '));
  writeFileSync(path, rows.join('\n') + '\n');
}

function ptri(path, e, backend, maxPoints) {
  const mp = maxPoints ? ` --max-points ${maxPoints}` : '';
  // peak resident memory of the CLI process from GNU time, when there
  const cmd = `/usr/bin/time -f 'peak_kb %M' "${native}" terrain --input "${path}" --max-error ${e}${mp} --backend ${backend} --stats 2>&1 >/dev/null`;
  const out = execFileSync('sh', ['-c', cmd], { encoding: 'utf8', maxBuffer: 1 << 26 });
  const json = out.split('\n').find((l) => l.startsWith('{'));
  const peak = out.match(/peak_kb (\d+)/);
  return { ...JSON.parse(json), peak_mb: peak ? Number(peak[1]) / 1024 : NaN };
}

const cases = [];
for (const t of tiles) {
  if (t === 'fractal') {
    const g = fractal(12, 7);
    let lo = Infinity, hi = -Infinity;
    for (const v of g.h) {
      lo = Math.min(lo, v);
      hi = Math.max(hi, v);
    }
    const path = join(tmp, 'fractal-4097.asc');
    writeAsc(path, g);
    cases.push({ name: 'fractal 4097²', path, grid: g, errors: [0.001 * (hi - lo)], maxPoints: 1_000_000 });
  } else if (t.endsWith('.asc')) {
    const path = file(t);
    const d = decodeDem(readFileSync(path));
    cases.push({ name: t, path, grid: { width: d.width, height: d.height, h: d.heights }, errors: [20, 5] });
  } else {
    const path = file(t);
    cases.push({ name: t, path, grid: terrainRgb(path), errors: [1, 0.2] });
  }
}

console.log(`ptri terrain vs delatin 0.2 (Node ${process.version}): ms per build (after input), best of ${rounds} interleaved round(s); wasm: the single-threaded build (one thread inserts and records); wasm mt: the threaded build, ${mtLoaded.threads} pool thread(s) recording while the caller inserts`);
console.log();
const refHead = withReference ? ' native reference ms |' : '';
const refRule = withReference ? '---:|' : '';
console.log(`| grid | max error | delatin ms | delatin points | ptri wasm ms | wasm points | ptri wasm mt ms | ptri native ms | native points | hmm ms | hmm points | native B/version | native peak MB |${refHead} wasm / delatin | wasm mt / delatin | native / delatin | native / hmm | points vs delatin |`);
console.log(`|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|${refRule}---:|---:|---:|---:|---:|`);
for (const c of cases) {
  const { width, height, h } = c.grid;
  for (const e of c.errors) {
    let best = { d: Infinity, w: Infinity, m: Infinity, n: Infinity, r: Infinity, k: Infinity };
    let dpts = 0, wpts = 0, p = null, r = null, kpts = NaN;
    const raw = join(tmp, 'heights.f64');
    if (!hmmWhy) writeFileSync(raw, new Uint8Array(h.buffer, h.byteOffset, h.byteLength));
    for (let round = 0; round < rounds; round++) {
      const t0 = performance.now();
      const tin = new Delatin(h, width, height);
      if (c.maxPoints) {
        while (tin.getMaxError() > e && tin.coords.length / 2 < c.maxPoints) tin.refine();
      } else {
        tin.run(e);
      }
      best.d = Math.min(best.d, performance.now() - t0);
      dpts = tin.coords.length / 2;
      const w0 = performance.now();
      const wt = buildTerrain(h, width, height, { maxError: e, maxPoints: c.maxPoints ?? Infinity });
      best.w = Math.min(best.w, performance.now() - w0);
      const lv = wt.levels;
      wpts = lv[lv.length - 1].points;
      wt.free();
      const m = await buildThreaded({ h, width, height, e, maxPoints: c.maxPoints ?? Infinity });
      best.m = Math.min(best.m, m.ms);
      if (m.points !== wpts) throw new Error(`bench:terrain: the threaded build gave ${m.points} points, the single-threaded ${wpts}`);
      if (!hmmWhy) {
        const k = hmm(raw, width, height, e, c.maxPoints);
        best.k = Math.min(best.k, k.ms);
        kpts = k.points;
      }
      p = ptri(c.path, e, 'persistent', c.maxPoints);
      best.n = Math.min(best.n, p.build_ms);
      if (withReference && !c.maxPoints) {
        r = ptri(c.path, e, 'reference', c.maxPoints);
        best.r = Math.min(best.r, r.build_ms);
      }
    }
    const refCell = withReference ? ` ${r ? best.r.toFixed(0) : 'n/a'} |` : '';
    console.log(
      `| ${c.name} | ${+e.toFixed(3)} | ${best.d.toFixed(0)} | ${dpts} | ${best.w.toFixed(0)} | ${wpts} | ${best.m.toFixed(0)} | ${best.n.toFixed(0)} | ${p.points} | ${hmmWhy ? 'n/a' : best.k.toFixed(0)} | ${hmmWhy ? 'n/a' : kpts} | ${p.bytes_per_version.toFixed(0)} | ${p.peak_mb.toFixed(0)} |${refCell} ${(best.w / best.d).toFixed(2)} | ${(best.m / best.d).toFixed(2)} | ${(best.n / best.d).toFixed(2)} | ${hmmWhy ? 'n/a' : (best.n / best.k).toFixed(2)} | ${(((p.points - dpts) / dpts) * 100).toFixed(1)}% |`,
    );
  }
}
console.log();
if (hmmWhy) console.log(`hmm: n/a, ${hmmWhy}.`);
console.log(`WASM memory after the run: ${(wasmMemoryBytes() / 1048576).toFixed(0)} MB. B/version: bytes the native build retains per version (allocator count, grid excluded). Peak MB: the CLI process's peak resident memory (input included).`);
await mt.terminate();

// npm run bench (its second table), or node bench/history.mjs: histories as files. Build a full
// history, save it, reopen it, natively (ptri hull --save, ptri open) and in Node (WASM: save(),
// loadHistory()), best of PTRI_BENCH_ROUNDS interleaved rounds; the file's bytes per version. Then
// the same for the compact file (ptri hull --save --compact, saveCompact()), whose reading replays
// the build's dictionary work. A benchmark, not a test: it prints tables with ratios.
import { execFileSync } from 'node:child_process';
import { existsSync, mkdtempSync, readFileSync, rmSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { buildHull, init, loadHistory, points } from '../js/index.js';

await init();
const sizes = (process.env.PTRI_HISTORY_SIZES ?? '100000,524288').split(',').map(Number);
const dists = (process.env.PTRI_HISTORY_DISTS ?? 'on-sphere,in-ball').split(',');
const rounds = Number(process.env.PTRI_BENCH_ROUNDS ?? 3);
const native = new URL('../crates/target/release/ptri', import.meta.url).pathname;
const dir = mkdtempSync(join(tmpdir(), 'ptri-history-bench-'));

const fmt = (x) => (Number.isFinite(x) ? x.toFixed(0) : 'n/a');
const ratio = (a, b) => (Number.isFinite(a) && Number.isFinite(b) && b > 0 ? (a / b).toFixed(2) : 'n/a');
const time = (f) => {
  const t = performance.now();
  const r = f();
  return [performance.now() - t, r];
};

/** Native: build and save (its build time), then open the file (wall time of the read, file included). */
function nativeRound(dist, n, file, compact = false) {
  if (!existsSync(native)) return { build: NaN, open: NaN, bytes: NaN, versions: NaN };
  const c = compact ? ' --compact' : '';
  const b = execFileSync('sh', ['-c', `"${native}" hull --dist ${dist} -n ${n} --format none --stats --history full --save "${file}"${c} 2>&1 >/dev/null`], { encoding: 'utf8' });
  const t = performance.now();
  const o = execFileSync('sh', ['-c', `"${native}" open "${file}" --format none --stats 2>&1 >/dev/null`], { encoding: 'utf8' });
  const wall = performance.now() - t;
  const s = JSON.parse(o.trim());
  return { build: JSON.parse(b.trim()).hull_ms, open: s.load_ms, wall, bytes: s.file_bytes, versions: s.versions };
}

console.log(`ptri history files (Node ${process.version}, this machine): ms, best of ${rounds} interleaved rounds`);
console.log();
console.log(
  '| distribution | n | versions | file MB | bytes / version | native build | native open (read) | native open (process, file read) | open / build native | wasm build | wasm save | wasm open | open / build wasm |',
);
console.log('|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|');
const compactRows = [];
for (const dist of dists) {
  for (const n of sizes) {
    const pts = points(dist, n, 1);
    const file = join(dir, `${dist}-${n}.ptrih`);
    const cfile = join(dir, `${dist}-${n}-compact.ptrih`);
    let best = { nb: Infinity, no: Infinity, nw: Infinity, wb: Infinity, ws: Infinity, wo: Infinity };
    let cbest = { nb: Infinity, no: Infinity, ws: Infinity, wo: Infinity };
    let bytes = NaN;
    let cbytes = NaN;
    let versions = NaN;
    for (let r = 0; r < rounds; r++) {
      const nat = nativeRound(dist, n, file);
      best.nb = Math.min(best.nb, nat.build);
      best.no = Math.min(best.no, nat.open);
      best.nw = Math.min(best.nw, nat.wall);
      const cnat = nativeRound(dist, n, cfile, true);
      cbest.nb = Math.min(cbest.nb, cnat.build);
      cbest.no = Math.min(cbest.no, cnat.open);
      const [tb, h] = time(() => buildHull(pts, { seed: 1, history: 'full' }));
      const [ts, saved] = time(() => h.save());
      const [tc, compact] = time(() => h.saveCompact());
      versions = h.length;
      const last = h.snapshot(h.length - 1).faceCount;
      h.free();
      // the file as it comes off a disk: a fresh buffer, then read by the package
      const copy = new Uint8Array(saved);
      const [to, back] = time(() => loadHistory(copy));
      if (back.length !== versions || back.snapshot(back.length - 1).faceCount !== last) throw new Error('the reopened history differs');
      back.free();
      const [tco, cback] = time(() => loadHistory(new Uint8Array(compact)));
      if (cback.length !== versions || cback.snapshot(cback.length - 1).faceCount !== last) throw new Error('the replayed history differs');
      cback.free();
      bytes = saved.byteLength;
      cbytes = compact.byteLength;
      best = { ...best, wb: Math.min(best.wb, tb), ws: Math.min(best.ws, ts), wo: Math.min(best.wo, to) };
      cbest = { ...cbest, ws: Math.min(cbest.ws, tc), wo: Math.min(cbest.wo, tco) };
    }
    // the native file is the same size (one format): checked, not assumed
    if (existsSync(file) && readFileSync(file).byteLength !== bytes) console.warn(`${dist} ${n}: the native file's size differs from the WASM one's`);
    if (existsSync(cfile) && readFileSync(cfile).byteLength !== cbytes) console.warn(`${dist} ${n}: the native compact file's size differs from the WASM one's`);
    console.log(
      `| ${dist} | ${n} | ${versions} | ${(bytes / 1048576).toFixed(0)} | ${fmt(bytes / versions)} | ${fmt(best.nb)} | ${fmt(best.no)} | ${fmt(best.nw)} | ${ratio(best.no, best.nb)} | ${fmt(best.wb)} | ${fmt(best.ws)} | ${fmt(best.wo)} | ${ratio(best.wo, best.wb)} |`,
    );
    compactRows.push(
      `| ${dist} | ${n} | ${versions} | ${(cbytes / 1048576).toFixed(1)} | ${(cbytes / versions).toFixed(1)} | ${ratio(bytes, cbytes)} | ${fmt(cbest.nb)} | ${fmt(cbest.no)} | ${ratio(cbest.no, cbest.nb)} | ${fmt(best.wb)} | ${fmt(cbest.ws)} | ${fmt(cbest.wo)} | ${ratio(cbest.wo, best.wb)} |`,
    );
  }
}
console.log();
console.log('The compact file (the input, the options, one bit per plane-side test; reading replays the store work, no predicate):');
console.log();
console.log('| distribution | n | versions | compact MB | bytes / version | full / compact | native build | native open (replay) | open / build native | wasm build | wasm save compact | wasm open (replay) | open / build wasm |');
console.log('|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|');
for (const row of compactRows) console.log(row);
rmSync(dir, { recursive: true, force: true });

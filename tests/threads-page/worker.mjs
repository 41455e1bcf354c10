// The probe's worker: initThreads, then a terrain of a seeded grid, built synchronously and with
// buildTerrainParallel (on the pool when threaded, while this worker's interval goes on ticking);
// a larger one stopped by an AbortSignal; what it loaded and hashes of the last versions' meshes
// back to the page.
import { initThreads, threadCount, buildTerrain, buildTerrainParallel } from '/js/index.js';

async function digestOf(t) {
  const m = t.version(t.length - 1);
  const bytes = new Uint8Array([...new Uint8Array(m.positions.buffer), ...new Uint8Array(m.indices.buffer)]);
  return Array.from(new Uint8Array(await crypto.subtle.digest('SHA-256', bytes)), (b) => b.toString(16).padStart(2, '0')).join('');
}

try {
  const loaded = await initThreads({ threads: 2 });
  const w = 129, h = 129;
  const z = new Float64Array(w * h);
  for (let y = 0; y < h; y++) for (let x = 0; x < w; x++) z[y * w + x] = Math.round(400 * Math.sin(x / 9) * Math.cos(y / 13) + 3 * ((x * 7919 + y * 104729) % 17));
  const t = buildTerrain(z, w, h, { maxError: 1 });
  const digest = await digestOf(t);
  let ticks = 0;
  const tick = setInterval(() => ticks++, 1);
  const p = await buildTerrainParallel(z, w, h, { maxError: 1 });
  clearInterval(tick);
  // stopped once it has inserted 4,096 points: on the pool it rejects with AbortError (it reported
  // its progress as it went); on the worker's own thread it runs to its end (one report, at the end)
  const W = 257;
  const big = new Float64Array(W * W);
  for (let y = 0; y < W; y++) for (let x = 0; x < W; x++) big[y * W + x] = Math.round(300 * Math.sin(x / 7) * Math.cos(y / 11) + ((x * 31 + y * 17) % 23));
  const ac = new AbortController();
  let reports = 0;
  const stopped = await buildTerrainParallel(big, W, W, {
    maxError: 0,
    signal: ac.signal,
    onProgress: (done) => {
      reports++;
      if (done > 4096) ac.abort();
    },
  }).then(
    (r) => {
      r.free();
      return 'resolved';
    },
    (e) => e.name,
  );
  const parallel = { versions: p.length, digest: await digestOf(p), ticks, stopped, reports };
  postMessage({ loaded, count: threadCount(), versions: t.length, digest, parallel });
  t.free();
  p.free();
} catch (e) {
  postMessage({ error: String(e?.stack ?? e) });
}

// The probe's worker: initThreads, then a terrain of a seeded grid; what it loaded and a hash of
// the last version's mesh back to the page.
import { initThreads, threadCount, buildTerrain } from '/js/index.js';

try {
  const loaded = await initThreads({ threads: 2 });
  const w = 129, h = 129;
  const z = new Float64Array(w * h);
  for (let y = 0; y < h; y++) for (let x = 0; x < w; x++) z[y * w + x] = Math.round(400 * Math.sin(x / 9) * Math.cos(y / 13) + 3 * ((x * 7919 + y * 104729) % 17));
  const t = buildTerrain(z, w, h, { maxError: 1 });
  const m = t.version(t.length - 1);
  const bytes = new Uint8Array([...new Uint8Array(m.positions.buffer), ...new Uint8Array(m.indices.buffer)]);
  const digest = Array.from(new Uint8Array(await crypto.subtle.digest('SHA-256', bytes)), (b) => b.toString(16).padStart(2, '0')).join('');
  postMessage({ loaded, count: threadCount(), versions: t.length, digest });
  t.free();
} catch (e) {
  postMessage({ error: String(e?.stack ?? e) });
}

// Builds the terrain in the worker; the page asks for meshes by version as the slider moves.
import { decodeDem, init, startTerrain, type TerrainHistory } from '../js/index.js';

let t: TerrainHistory | null = null;

self.onmessage = async (ev: MessageEvent) => {
  const m = ev.data;
  try {
    await init();
    if (m.type === 'build') {
      t?.free();
      const g = decodeDem(m.bytes);
      (self as unknown as Worker).postMessage({ type: 'progress', phase: 'decoded', width: g.width, height: g.height });
      const t0 = performance.now();
      const b = startTerrain(g.heights, g.width, g.height, { maxError: m.maxError, maxPoints: m.maxPoints });
      const first = b.level.maxError;
      let warning: string | undefined;
      for (;;) {
        try {
          if (!b.advance(5000)) break;
        } catch (e) {
          // the memory budget: keep the versions that fit, scrubbable, and say why it stopped
          if (!(e instanceof RangeError)) throw e;
          warning = e.message;
          break;
        }
        const l = b.level;
        // progress on a log scale of the error, from the first version's to the target
        const f = Math.log(first / Math.max(l.maxError, 1e-12)) / Math.log(first / Math.max(m.maxError, 1e-12));
        (self as unknown as Worker).postMessage({ type: 'progress', phase: 'inserting', points: l.points, maxError: l.maxError, fraction: Math.min(Math.max(f, 0), 1) });
      }
      t = b.finish();
      const levels = t.levels;
      (self as unknown as Worker).postMessage({ type: 'built', width: g.width, height: g.height, cellSize: g.cellSize, levels, ms: performance.now() - t0, warning });
    } else if (m.type === 'mesh' && t) {
      const mesh = t.version(Math.min(m.version, t.length - 1));
      (self as unknown as Worker).postMessage({ type: 'mesh', seq: m.seq, mesh }, [mesh.positions.buffer, mesh.indices.buffer]);
    } else if (m.type === 'export' && t) {
      const bytes = t.export(m.version, m.format, { exaggerate: m.exaggerate, skirt: m.skirt, base: m.base });
      (self as unknown as Worker).postMessage({ type: 'file', format: m.format, bytes }, [bytes.buffer]);
    }
  } catch (e) {
    (self as unknown as Worker).postMessage({ type: 'error', message: e instanceof Error ? e.message : String(e) });
  }
};

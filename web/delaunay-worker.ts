// The Delaunay page's worker: builds (reporting progress), forks and checks triangulations, and
// makes each asked-for version into index buffers over the points (edges, hull, the new point's
// tent, the pending points), so the page only hands them to three.js.
import { loadWithPool, post, serve, words } from './serve';
import { buildDelaunay, delaunayPoints, loadDelaunay, parsePoints2, type DelaunayHistory } from '../js/index.js';

// the threaded build where the page is isolated (said with each build), else the single-threaded one
const load = loadWithPool;

const futures: DelaunayHistory[] = [];

function degenerate(d: DelaunayHistory, n: number): string {
  switch (d.dimension) {
    case 1:
      return `these ${n} points are collinear: they have no triangle (a Delaunay triangulation needs 3 points off one line)`;
    case 0:
      return n === 1 ? 'one point has no triangle (a Delaunay triangulation needs 3 points off one line)' : `these ${n} points are all the same point: there is no triangle`;
    default:
      return 'there are no points to triangulate';
  }
}

/** Version `step` of future `f` as index buffers over its points. */
function version(f: number, step: number) {
  const d = futures[f];
  const s = d.snapshot(Math.min(step, d.length - 1));
  const t = s.triangles;
  // each edge once: (a, b) with a < b from the triangles, and the hull edges with a > b
  const seg = new Uint32Array(3 * t.length + 2 * s.hull.length);
  let m = 0;
  for (let i = 0; i < t.length; i += 3) {
    for (let k = 0; k < 3; k++) {
      const a = t[i + k];
      const b = t[i + ((k + 1) % 3)];
      if (a < b) {
        seg[m++] = a;
        seg[m++] = b;
      }
    }
  }
  for (let i = 0; i < s.hull.length; i++) {
    const a = s.hull[i];
    const b = s.hull[(i + 1) % s.hull.length];
    if (a > b) {
      seg[m++] = a;
      seg[m++] = b;
    }
  }
  const edges = seg.slice(0, m);
  const tent: number[] = [];
  for (let i = 0; i < t.length; i += 3) {
    if (t[i] === s.inserted || t[i + 1] === s.inserted || t[i + 2] === s.inserted) tent.push(t[i], t[i + 1], t[i + 2]);
  }
  const pending = d.pending(s.stepNumber);
  return {
    step: s.stepNumber,
    edges,
    hull: s.hull,
    tent: Uint32Array.from(tent),
    pending,
    inserted: s.inserted,
    triangles: s.triangleCount,
    vertices: s.vertexCount,
  };
}

async function handle(m: { type: string; [k: string]: unknown }): Promise<void> {
  const threads = await load();
  switch (m.type) {
    case 'build': {
      let pts: Float64Array;
      try {
        pts = m.text !== undefined ? parsePoints2(m.text as string) : delaunayPoints(m.family as 'uniform', m.n as number, m.seed as number);
      } catch (e) {
        throw new Error(m.name ? `${m.name}: ${words(e)}` : words(e));
      }
      const n = pts.length / 2;
      const t0 = performance.now();
      let last = 0;
      const on = threads.threaded && threads.threads > 0 ? 2 : 1;
      const d = buildDelaunay(pts, {
        threads: on,
        onProgress: (done, total) => {
          const now = performance.now();
          if (now - last > 60) {
            post({ type: 'progress', done, total });
            last = now;
          }
        },
      });
      const ms = performance.now() - t0;
      if (d.dimension !== 2) {
        const text = degenerate(d, n);
        d.free();
        throw new Error(m.name ? `${m.name}: ${text}` : text);
      }
      // built: now the old futures go
      for (const f of futures) f.free();
      futures.length = 0;
      futures.push(d);
      const points = d.points;
      post({ type: 'built', future: 0, name: 'root', length: d.length, ms, memoryBytes: d.memoryBytes, points, duplicates: d.duplicates.length / 2, threads: on, oneThreadWhy: threads.reason }, [points.buffer]);
      return;
    }
    case 'open': {
      // a saved history: every version read back, nothing rebuilt
      const t0 = performance.now();
      let d: DelaunayHistory;
      try {
        d = loadDelaunay(new Uint8Array(m.bytes as ArrayBuffer));
      } catch (e) {
        throw new Error(`${m.name}: ${words(e)}`);
      }
      // read (and checked): now the old futures go
      for (const f of futures) f.free();
      futures.length = 0;
      futures.push(d);
      const points = d.points;
      post({ type: 'built', future: 0, name: `opened ${m.name}`, length: d.length, ms: performance.now() - t0, memoryBytes: d.memoryBytes, points, duplicates: 0, opened: true }, [points.buffer]);
      return;
    }
    case 'save': {
      const f = futures[m.future as number];
      if (!f) throw new Error('no triangulation built yet');
      const bytes = f.save();
      post({ type: 'saved', name: `delaunay-${f.points.length / 2}-points-${f.length}-versions.ptrih`, bytes }, [bytes.buffer]);
      return;
    }
    case 'show': {
      const v = version(m.future as number, m.step as number);
      post({ type: 'version', seq: m.seq, future: m.future, ...v }, [v.edges.buffer, v.hull.buffer, v.tent.buffer, v.pending.buffer]);
      return;
    }
    case 'fork': {
      const f = futures[m.future as number];
      const step = m.step as number;
      const t0 = performance.now();
      const pend = f.pending(step);
      const drop = Array.from(pend.filter((_, i) => i % 2 === 0));
      const g = f.fork(step, { addPoints: m.add as Float64Array, removePoints: drop });
      futures.push(g);
      const points = g.points;
      post(
        { type: 'built', future: futures.length - 1, name: `fork of #${m.future} at ${step}`, length: g.length, ms: performance.now() - t0, memoryBytes: g.memoryBytes, points, duplicates: g.duplicates.length / 2, forkStep: step },
        [points.buffer],
      );
      return;
    }
    case 'verify': {
      const t0 = performance.now();
      futures[m.future as number].verify(m.step as number);
      post({ type: 'verified', future: m.future, step: m.step, ms: performance.now() - t0 });
      return;
    }
  }
}

serve<{ type: string; [k: string]: unknown }>(handle, (m, message) => ({ type: 'error', during: m.type, seq: m.seq, message }), load);

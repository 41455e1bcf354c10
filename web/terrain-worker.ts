// The terrain page's worker: decodes the DEM, builds every resolution (greedy insertion on the
// persistent complex), and makes each asked-for version into buffers ready to draw (positions in
// view units, normals, colours by height), so the page only hands them to three.js.
import { post, serve, words } from './serve';
import { decodeDem, init, initThreads, loadTerrain, startTerrain, type TerrainHistory, type Threads } from '../js/index.js';
import { ElementProxy } from './offscreen';
import { isHistoryFile } from './ui';
import { TerrainScene } from './terrain-scene';

let t: TerrainHistory | null = null;
/** The view, when the page handed its canvas over: meshes then stay here. */
let view: { scene: TerrainScene; proxy: ElementProxy } | null = null;
let grid = { width: 1, height: 1, zlo: 0, zhi: 1 };


/** Version `k` as drawable buffers: x, y across the grid in [-0.5, 0.5], z the relief. */
function mesh(k: number, exaggerate: number) {
  const m = t!.version(Math.min(k, t!.length - 1));
  const { width: w, height: h, zlo, zhi } = grid;
  const span = Math.max(w, h);
  // relief relative to the extent (cell sizes may be degrees while heights are metres)
  const relief = (0.08 * exaggerate) / Math.max(zhi - zlo, 1e-9);
  const n = m.positions.length / 3;
  const pos = new Float32Array(3 * n);
  const col = new Float32Array(3 * n);
  for (let i = 0; i < n; i++) {
    const [x, y, z] = [m.positions[3 * i], m.positions[3 * i + 1], m.positions[3 * i + 2]];
    pos[3 * i] = x / span - w / span / 2;
    pos[3 * i + 1] = y / span - h / span / 2;
    pos[3 * i + 2] = (z - zlo) * relief;
    // green lowlands to pale peaks
    const s = Math.min(Math.max((z - zlo) / Math.max(zhi - zlo, 1e-9), 0), 1);
    col[3 * i] = 0.22 + 0.6 * s;
    col[3 * i + 1] = 0.36 + 0.45 * s;
    col[3 * i + 2] = 0.2 + 0.55 * s * s;
  }
  // area-weighted vertex normals (for the hillshade look)
  const nor = new Float32Array(3 * n);
  const ix = m.indices;
  for (let f = 0; f < ix.length; f += 3) {
    const [a, b, c] = [3 * ix[f], 3 * ix[f + 1], 3 * ix[f + 2]];
    const [ux, uy, uz] = [pos[b] - pos[a], pos[b + 1] - pos[a + 1], pos[b + 2] - pos[a + 2]];
    const [vx, vy, vz] = [pos[c] - pos[a], pos[c + 1] - pos[a + 1], pos[c + 2] - pos[a + 2]];
    const [nx, ny, nz] = [uy * vz - uz * vy, uz * vx - ux * vz, ux * vy - uy * vx];
    for (const v of [a, b, c]) {
      nor[v] += nx;
      nor[v + 1] += ny;
      nor[v + 2] += nz;
    }
  }
  for (let i = 0; i < nor.length; i += 3) {
    const l = Math.hypot(nor[i], nor[i + 1], nor[i + 2]) || 1;
    nor[i] /= l;
    nor[i + 1] /= l;
    nor[i + 2] /= l;
  }
  return { version: m.version, points: m.points, triangles: m.triangles, maxError: m.maxError, rmse: m.rmse, positions: pos, normals: nor, colors: col, indices: ix };
}

/** Builds asked for so far: a build that is no longer the newest gives up. */
let generation = 0;

// the threaded build where the page is cross-origin isolated (its pool records the versions while
// this worker inserts), else the single-threaded one: said with each build
let loading: Promise<Threads> | null = null;
function load(): Promise<Threads> {
  if (!loading) {
    const cores = (self.navigator as Navigator | undefined)?.hardwareConcurrency ?? 2;
    loading = self.crossOriginIsolated
      ? // the record takes one thread (a superseded build's, until it stops, a second)
        initThreads({ threads: Math.max(1, Math.min(2, cores - 1)) })
      : init().then(() => ({ threads: 0, threaded: false, reason: 'the page is not cross-origin isolated (no COOP/COEP headers), so it has no shared memory' }));
  }
  return loading;
}

async function handle(m: { type: string; [k: string]: unknown }): Promise<void> {
  if (m.type === 'init') {
    const proxy = new ElementProxy();
    proxy.place(m.rect as { width: number; height: number; left: number; top: number });
    view = { scene: new TerrainScene(m.canvas as OffscreenCanvas, proxy as unknown as HTMLElement), proxy };
    view.scene.setSize(proxy.clientWidth, proxy.clientHeight, m.dpr as number);
    return;
  }
  if (m.type === 'resize') {
    view?.proxy.place(m.rect as { width: number; height: number; left: number; top: number });
    view?.scene.setSize(view.proxy.clientWidth, view.proxy.clientHeight, m.dpr as number);
    return;
  }
  if (m.type === 'event') return view?.proxy.deliver(m.event as Record<string, unknown>);
  if (m.type === 'look') return view?.scene.setLook(m.look as string);
  const threads = await load();
  if (m.type === 'build' && isHistoryFile(m.bytes as Uint8Array)) {
    // a saved terrain history: every version read back, nothing rebuilt
    const t0 = performance.now();
    let loaded: TerrainHistory;
    try {
      loaded = loadTerrain(m.bytes as Uint8Array);
    } catch (e) {
      throw new Error(`${m.name ?? 'the file'}: ${words(e)}`);
    }
    // read (and checked): now the old terrain goes, and any build under way stops
    generation++;
    t?.free();
    t = loaded;
    const [zlo, zhi] = t.heightRange();
    grid = { width: t.width, height: t.height, zlo, zhi };
    post({ type: 'decoded', width: t.width, height: t.height });
    const levels = t.levels;
    const flat = new Float64Array(4 * levels.length);
    levels.forEach((l, i) => flat.set([l.points, l.triangles, l.maxError, l.rmse], 4 * i));
    const how = { method: t.method, insert: t.insert, circumcenters: t.circumcenters, threads: threads.threads, oneThreadWhy: threads.reason };
    post({ type: 'built', width: t.width, height: t.height, levels: flat, ms: performance.now() - t0, opened: m.name ?? 'the file', ...how }, [flat.buffer]);
  } else if (m.type === 'save') {
    if (!t) throw new Error('no terrain built yet');
    const bytes = t.save();
    post({ type: 'saved', name: `terrain-${t.width}x${t.height}-${t.length}-versions.ptrih`, bytes }, [bytes.buffer]);
  } else if (m.type === 'build') {
    let g;
    try {
      g = decodeDem(m.bytes as Uint8Array);
    } catch (e) {
      throw new Error(m.name ? `${m.name}: ${words(e)}` : words(e));
    }
    // checked: now the old terrain goes
    let zlo = Infinity;
    let zhi = -Infinity;
    for (const z of g.heights) {
      if (Number.isNaN(z)) continue;
      zlo = Math.min(zlo, z);
      zhi = Math.max(zhi, z);
    }
    if (!Number.isFinite(zlo)) throw new Error(`${m.name ?? 'the DEM'}: every sample is NODATA: there is no terrain to build`);
    // the newest good Build wins: an older build still under way stops at its next yield, unposted
    const gen = ++generation;
    const t0 = performance.now();
    const rule = { method: m.method as 'flip' | 'lift', insert: m.insert as 'sample' | 'circumcenter' };
    const b = startTerrain(g.heights, g.width, g.height, { maxError: m.maxError as number, maxPoints: m.maxPoints as number, ...rule });
    t?.free();
    t = null;
    grid = { width: g.width, height: g.height, zlo, zhi };
    post({ type: 'decoded', width: g.width, height: g.height });
    const first = b.level.maxError;
    let warning: string | undefined;
    for (;;) {
      try {
        if (!b.advance(2000)) break;
      } catch (e) {
        // the memory budget: keep the versions that fit, scrubbable, and say why it stopped
        if (!(e instanceof RangeError)) throw e;
        warning = words(e);
        break;
      }
      const l = b.level;
      // progress on a log scale of the error, from the first version's to the target
      const f = Math.log(first / Math.max(l.maxError, 1e-12)) / Math.log(first / Math.max(m.maxError as number, 1e-12));
      post({ type: 'progress', points: l.points, maxError: l.maxError, fraction: Math.min(Math.max(f, 0), 1) });
      await new Promise((r) => setTimeout(r, 0));
      if (gen !== generation) {
        b.free();
        return;
      }
    }
    t = b.finish();
    const levels = t.levels;
    const flat = new Float64Array(4 * levels.length);
    levels.forEach((l, i) => flat.set([l.points, l.triangles, l.maxError, l.rmse], 4 * i));
    const how = { method: t.method, insert: t.insert, circumcenters: t.circumcenters, threads: threads.threads, oneThreadWhy: threads.reason };
    post({ type: 'built', width: g.width, height: g.height, levels: flat, ms: performance.now() - t0, warning, ...how }, [flat.buffer]);
  } else if (m.type === 'mesh') {
    if (!t) throw new Error('no terrain built yet');
    const r = mesh(m.version as number, m.exaggerate as number);
    if (view) {
      // drawn here: the page hears only which level it is
      view.scene.setMesh(r);
      post({ type: 'mesh', seq: m.seq, version: r.version, points: r.points, triangles: r.triangles });
    } else {
      post({ type: 'mesh', seq: m.seq, ...r }, [r.positions.buffer, r.normals.buffer, r.colors.buffer, r.indices.buffer]);
    }
  } else if (m.type === 'export') {
    if (!t) throw new Error('no terrain built yet');
    const bytes = t.export(m.version as number, m.format as 'obj', { exaggerate: m.exaggerate as number, skirt: !!m.skirt, base: !!m.base });
    post({ type: 'file', format: m.format, version: m.version, bytes }, [bytes.buffer]);
  }
}

serve<{ type: string; [k: string]: unknown }>(handle, (m, message) => ({ type: 'error', during: m.type, seq: m.seq, message }), load);

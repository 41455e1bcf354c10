// The terrain view: build every resolution of a DEM in a worker, then move across them. One mesh
// request is out at a time; slider moves meanwhile only update the wish, so the newest level shows
// next (30 quick moves cost two meshes, not thirty).
import { canOffscreen, forwardEvents } from './offscreen';
import { TerrainScene, type MeshBuffers } from './terrain-scene';
import { $, download, drawChart, say, writeParams } from './ui';

interface Lv {
  points: number;
  triangles: number;
  maxError: number;
  rmse: number;
}

const canvas = $<HTMLCanvasElement>('t-view');
const lod = $<HTMLInputElement>('lod');
const errorBox = $('t-error');
const worker = new Worker(new URL('./terrain-worker.ts', import.meta.url), { type: 'module' });
let levels: Lv[] = [];
let shown = -1;
let wanted = -1;
let inFlight = false;
let seq = 0;
let fileName: string | null = null;
/** The level to land on when a build is done (a link's, or a coarse one on a first visit). */
let landAt: { points: number } | null = null;
/** The rule the shown terrain was built with (the select may have changed since). */
let builtRule: 'flip' | 'lift' | 'circumcenter' = 'flip';
let meshRequests = 0;
(window as unknown as { ptriView: object }).ptriView = { meshRequests: () => meshRequests };

// the view: drawn in the worker when the browser can hand it the canvas, else here
let scene: TerrainScene | null = null;
const rect = () => {
  const r = canvas.getBoundingClientRect();
  return { width: r.width, height: r.height, left: r.left, top: r.top };
};
if (canOffscreen()) {
  const off = canvas.transferControlToOffscreen();
  worker.postMessage({ type: 'init', canvas: off, rect: rect(), dpr: window.devicePixelRatio || 1 }, [off]);
  new ResizeObserver(() => worker.postMessage({ type: 'resize', rect: rect(), dpr: window.devicePixelRatio || 1 })).observe(canvas);
  forwardEvents(canvas, (event) => worker.postMessage({ type: 'event', event }));
} else {
  scene = new TerrainScene(canvas, canvas);
  new ResizeObserver(() => scene!.setSize(canvas.clientWidth, canvas.clientHeight, window.devicePixelRatio || 1)).observe(canvas);
}
const setLook = (look: string) => (scene ? scene.setLook(look) : worker.postMessage({ type: 'look', look }));

const showError = (m: string) => say(errorBox, m);

function readNumber(id: string, what: string, lo: number, integer = false): number | null {
  const raw = $<HTMLInputElement>(id).value.trim();
  const v = Number(raw);
  if (raw === '' || !Number.isFinite(v) || v < lo || (integer && !Number.isInteger(v))) {
    showError(`${what} must be ${integer ? 'a whole number' : 'a number'} of at least ${lo} (got "${raw}")`);
    return null;
  }
  return v;
}

/** The build's rule: the Delaunay step and the point each step inserts. */
function ruleOptions(): { method: 'flip' | 'lift'; insert: 'sample' | 'circumcenter' } {
  const r = $<HTMLSelectElement>('t-rule').value;
  return r === 'circumcenter' ? { method: 'lift', insert: 'circumcenter' } : { method: r === 'lift' ? 'lift' : 'flip', insert: 'sample' };
}

async function build(bytes?: ArrayBuffer, name?: string): Promise<void> {
  const maxError = readNumber('t-max-error', 'the max error', 0);
  if (maxError === null) return;
  const maxPoints = readNumber('t-max-points', 'max points', 4, true);
  if (maxPoints === null) return;
  showError('');
  document.body.dataset.state = 'building';
  $('t-status').textContent = 'building…';
  $<HTMLProgressElement>('t-progress').hidden = false;
  let b = bytes;
  if (!b) {
    const res = await fetch(`${import.meta.env.BASE_URL}${$<HTMLSelectElement>('dem').value}`);
    if (!res.ok) return fail(`could not load the sample DEM (${res.status})`);
    b = await res.arrayBuffer();
    fileName = null;
  } else {
    fileName = name ?? 'the file';
  }
  worker.postMessage({ type: 'build', bytes: new Uint8Array(b), name, maxError, maxPoints, ...ruleOptions() });
}

function fail(m: string): void {
  showError(m);
  $('t-status').textContent = 'error';
  document.body.dataset.state = 'error';
  $<HTMLProgressElement>('t-progress').hidden = true;
}

/** Asks for level `k`; while one is out, only the newest wish waits. */
function show(k: number): void {
  const l = levels[k];
  if (!l) return;
  wanted = k;
  lod.value = String(k);
  $('t-points').textContent = l.points.toLocaleString('en-US');
  $('tri-count').textContent = String(l.triangles);
  $('t-err').textContent = l.maxError.toFixed(2);
  $('t-rmse').textContent = l.rmse.toFixed(3);
  $('t-caption').textContent =
    k === 0
      ? `Version 0: the grid's corners, ${l.triangles} triangles, max error ${l.maxError.toFixed(2)}. Each version inserts ${builtRule === 'circumcenter' ? 'the circumcenter of the worst-fitted sample\'s triangle' : 'the worst-fitted sample'}; drag the slider to refine.`
      : `Version ${k}: ${l.points.toLocaleString('en-US')} ${builtRule === 'circumcenter' ? 'points (circumcenters off the grid, heights interpolated, and samples)' : 'of the samples'}, ${l.triangles.toLocaleString('en-US')} triangles (Delaunay${builtRule === 'lift' || builtRule === 'circumcenter' ? ', each step a lifted hull step' : ''}); the worst sample is ${l.maxError.toFixed(2)} off (RMSE ${l.rmse.toFixed(3)}). The next version inserts ${builtRule === 'circumcenter' ? 'the circumcenter of its triangle' : 'that sample'}.`;
  drawErrors(k);
  pump();
  writeUrlSoon();
}

function pump(): void {
  if (inFlight || wanted < 0 || wanted === shown) return;
  inFlight = true;
  meshRequests++;
  worker.postMessage({ type: 'mesh', version: wanted, seq: ++seq, exaggerate: Number($<HTMLInputElement>('exaggerate').value) || 1 });
}

worker.onmessage = (ev: MessageEvent) => {
  const m = ev.data;
  if (m.type === 'ready') {
    $('t-status').textContent = 'ready';
  } else if (m.type === 'progress') {
    const bar = $<HTMLProgressElement>('t-progress');
    bar.max = 1;
    bar.value = m.fraction;
    $('t-status').textContent = `building… ${m.points.toLocaleString('en-US')} points, max error ${m.maxError.toFixed(2)}`;
  } else if (m.type === 'built') {
    $<HTMLProgressElement>('t-progress').hidden = true;
    const f = m.levels as Float64Array;
    levels = [];
    for (let i = 0; i < f.length; i += 4) levels.push({ points: f[i], triangles: f[i + 1], maxError: f[i + 2], rmse: f[i + 3] });
    shown = -1;
    lod.max = String(levels.length - 1);
    builtRule = m.insert === 'circumcenter' ? 'circumcenter' : m.method === 'lift' ? 'lift' : 'flip';
    const centers = builtRule === 'circumcenter' ? `, ${m.circumcenters.toLocaleString('en-US')} circumcenters` : '';
    const on = m.threads > 0 ? `recorded on a pool of ${m.threads} thread${m.threads === 1 ? '' : 's'} while the worker inserts` : 'one thread';
    $('t-build').textContent = m.opened
      ? `${levels.length.toLocaleString('en-US')} versions${centers}, read from a saved history (${m.opened}) in ${(m.ms / 1000).toFixed(2)} s`
      : `${levels.length.toLocaleString('en-US')} versions${centers}, ${(m.ms / 1000).toFixed(2)} s, ${on}`;
    $('t-build').title = m.threads > 0 ? 'the threaded WebAssembly build (the page is cross-origin isolated)' : `the single-threaded WebAssembly build: ${m.oneThreadWhy}`;
    document.body.dataset.threads = String(m.threads);
    $('t-status').textContent = 'ready';
    if (m.warning) say(errorBox, `${m.warning} (the ${levels.length} versions that fit stay scrubbable)`);
    let k = levels.length - 1;
    if (landAt) {
      const want = landAt.points;
      k = Math.max(0, levels.findIndex((l) => l.points >= want));
      if (levels[k].points < want) k = levels.length - 1;
      landAt = null;
    }
    show(k);
  } else if (m.type === 'mesh') {
    inFlight = false;
    if (scene && m.positions) scene.setMesh(m as MeshBuffers);
    shown = m.version;
    document.body.dataset.state = 'ready';
    document.body.dataset.shown = String(m.version);
    pump();
  } else if (m.type === 'saved') {
    download(m.name, m.bytes);
    $('t-history-status').textContent = `saved ${levels.length.toLocaleString('en-US')} versions (${(m.bytes.byteLength / 1048576).toFixed(1)} MB): open it with the file input above`;
    document.body.dataset.saved = m.name;
  } else if (m.type === 'file') {
    download(`terrain-${m.version}.${m.format}`, m.bytes);
    document.body.dataset.exported = `terrain-${m.version}.${m.format}`;
  } else if (m.type === 'error') {
    if (m.during === 'mesh') {
      inFlight = false;
      pump();
    }
    fail(m.message);
  }
};

function drawErrors(k: number): void {
  if (levels.length < 2) return;
  const xs = levels.map((l) => l.points);
  drawChart(
    $<HTMLCanvasElement>('t-chart'),
    [
      { values: levels.map((l) => l.maxError), xs, colour: '#ff9f43', label: 'max error' },
      { values: levels.map((l) => l.rmse), xs, colour: '#54a0ff', label: 'RMSE' },
    ],
    { xLabel: 'points', yLabel: 'error', log: true, marker: levels[k].points },
  );
}

lod.oninput = () => show(Number(lod.value));
$('t-save').onclick = () => {
  $('t-history-status').textContent = 'saving…';
  worker.postMessage({ type: 'save' });
};
$('terrain-build').onclick = () => void build();
$<HTMLInputElement>('dem-file').onchange = async (e) => {
  const input = e.target as HTMLInputElement;
  const f = input.files?.[0];
  input.value = '';
  if (!f) return;
  try {
    await build(await f.arrayBuffer(), f.name);
  } catch (err) {
    fail(`${f.name}: could not be read (${err instanceof Error ? err.message : String(err)})`);
  }
};
$<HTMLSelectElement>('look').onchange = (e) => {
  setLook((e.target as HTMLSelectElement).value);
  writeUrlSoon();
};
$<HTMLInputElement>('exaggerate').onchange = () => {
  if (shown < 0) return;
  const k = shown;
  shown = -1; // the same level again, with the new relief
  show(k);
};
for (const b of document.querySelectorAll<HTMLButtonElement>('.t-export')) {
  b.onclick = () => {
    if (wanted < 0) return;
    worker.postMessage({
      type: 'export',
      version: wanted,
      format: b.dataset.format,
      exaggerate: Number($<HTMLInputElement>('exaggerate').value) || 1,
      skirt: $<HTMLInputElement>('t-skirt').checked,
      base: $<HTMLInputElement>('t-base').checked,
    });
  };
}

// --- the URL: which DEM, the limits, the level, the look --------------------------------------------

let urlTimer = 0;
function writeUrlSoon(): void {
  clearTimeout(urlTimer);
  urlTimer = window.setTimeout(() => {
    const l = levels[wanted];
    writeParams({
      dem: fileName ? undefined : $<HTMLSelectElement>('dem').value,
      file: fileName ?? undefined,
      err: $<HTMLInputElement>('t-max-error').value,
      max: $<HTMLInputElement>('t-max-points').value,
      rule: $<HTMLSelectElement>('t-rule').value === 'flip' ? undefined : $<HTMLSelectElement>('t-rule').value,
      points: l?.points,
      look: $<HTMLSelectElement>('look').value,
      z: $<HTMLInputElement>('exaggerate').value,
    });
  }, 150);
}

function readUrl(): void {
  const p = new URLSearchParams(location.search);
  const set = (id: string, key: string) => {
    if (p.has(key)) $<HTMLInputElement>(id).value = p.get(key)!;
  };
  set('t-max-error', 'err');
  set('t-max-points', 'max');
  set('exaggerate', 'z');
  if (p.has('look') && ['hillshade', 'shaded', 'wireframe'].includes(p.get('look')!)) {
    $<HTMLSelectElement>('look').value = p.get('look')!;
    setLook(p.get('look')!);
  }
  if (p.has('dem')) $<HTMLSelectElement>('dem').value = p.get('dem')!;
  if (p.has('rule')) {
    if (['flip', 'lift', 'circumcenter'].includes(p.get('rule')!)) $<HTMLSelectElement>('t-rule').value = p.get('rule')!;
    else say(errorBox, `This link asks for the rule "${p.get('rule')}", which is not one of flip, lift or circumcenter: built with flips.`, 'notice');
  }
  landAt = p.has('points') ? { points: Number(p.get('points')) } : p.toString() === '' ? { points: 2000 } : null;
  void build().then(() => {
    if (p.has('file')) say(errorBox, `This link was made from the file ${p.get('file')}, which a link cannot carry: open it (above) to see it. Meanwhile, the sample DEM.`, 'notice');
  });
}

if (matchMedia('(max-width: 760px)').matches) $<HTMLDetailsElement>('about').open = false;
document.body.dataset.state = 'idle';
readUrl();

// The Delaunay view: build a persistent Delaunay triangulation in a worker, scrub through its
// versions (one per inserted point), fork futures, check any version exactly, pan and zoom. One
// version request is out at a time; moves meanwhile only update the wish.
import * as THREE from 'three';
import { OrbitControls } from 'three/examples/jsm/controls/OrbitControls.js';
import { $, download, isHistoryFile, say, writeParams } from './ui';

interface Future {
  name: string;
  length: number;
  ms: number;
  memoryBytes: number;
  points: Float64Array;
  /** The threads it was built on (2: its store written on a pool thread; none for a fork or a file), and why one. */
  threads?: number;
  oneThreadWhy?: string;
}

const canvas = $<HTMLCanvasElement>('d-view');
const timeline = $<HTMLInputElement>('d-timeline');
const errorBox = $('d-error');
const worker = new Worker(new URL('./delaunay-worker.ts', import.meta.url), { type: 'module' });
const renderer = new THREE.WebGLRenderer({ canvas, antialias: true, preserveDrawingBuffer: true });
renderer.setPixelRatio(Math.min(window.devicePixelRatio, 2));
const scene = new THREE.Scene();
scene.background = new THREE.Color(0x15171c);
const camera = new THREE.OrthographicCamera(-1, 1, 1, -1, -10, 10);
const controls = new OrbitControls(camera, canvas);
controls.enableRotate = false;
controls.screenSpacePanning = true;
controls.mouseButtons = { LEFT: THREE.MOUSE.PAN, MIDDLE: THREE.MOUSE.DOLLY, RIGHT: THREE.MOUSE.PAN };
controls.touches = { ONE: THREE.TOUCH.PAN, TWO: THREE.TOUCH.DOLLY_PAN };
controls.zoomToCursor = true;
controls.maxZoom = 1e6;
let position = new THREE.BufferAttribute(new Float32Array(3), 3);
const geoms = { edges: new THREE.BufferGeometry(), hull: new THREE.BufferGeometry(), tent: new THREE.BufferGeometry(), pending: new THREE.BufferGeometry(), inserted: new THREE.BufferGeometry() };
const edges = new THREE.LineSegments(geoms.edges, new THREE.LineBasicMaterial({ color: 0x9aa3b2 }));
const hull = new THREE.LineLoop(geoms.hull, new THREE.LineBasicMaterial({ color: 0x54a0ff }));
const tent = new THREE.Mesh(geoms.tent, new THREE.MeshBasicMaterial({ color: 0xff9f43, transparent: true, opacity: 0.45 }));
const pending = new THREE.Points(geoms.pending, new THREE.PointsMaterial({ color: 0x566070, size: 2 }));
const inserted = new THREE.Points(geoms.inserted, new THREE.PointsMaterial({ color: 0xff9f43, size: 7 }));
scene.add(pending, tent, edges, hull, inserted);
for (const o of [edges, hull, tent, pending, inserted]) o.frustumCulled = false;
let dirty = true;
controls.addEventListener('change', () => (dirty = true));

const futures: Future[] = [];
let current = -1;
let shown: { future: number; step: number } | null = null;
let wanted: { future: number; step: number } | null = null;
let inFlight = false;
let seq = 0;
let playing = 0;
let drawnEdges = 0;
let landAt: number | null = null;
let fileName: string | null = null;

(window as unknown as { ptriView: object }).ptriView = { edges: () => drawnEdges, zoom: () => camera.zoom, target: () => controls.target.toArray() };

function resize(): void {
  const { clientWidth: w, clientHeight: h } = canvas;
  if (!w || !h) return;
  renderer.setSize(w, h, false);
  // the points' square fits the shorter side
  const a = w / h;
  const [x, y] = a >= 1 ? [a, 1] : [1, 1 / a];
  Object.assign(camera, { left: -x, right: x, top: y, bottom: -y });
  camera.updateProjectionMatrix();
  dirty = true;
}
new ResizeObserver(resize).observe(canvas);
renderer.setAnimationLoop(() => {
  if (controls.update() || dirty) {
    dirty = false;
    renderer.render(scene, camera);
  }
});

const showError = (m: string) => {
  say(errorBox, m);
  if (m) {
    document.body.dataset.state = 'error';
    $('d-status').textContent = 'error';
  }
};

/** New points: one position buffer (fitted to the view) shared by every drawing of every version. */
function setPoints(p: Float64Array): void {
  let [x0, y0, x1, y1] = [Infinity, Infinity, -Infinity, -Infinity];
  for (let i = 0; i < p.length; i += 2) {
    x0 = Math.min(x0, p[i]);
    x1 = Math.max(x1, p[i]);
    y0 = Math.min(y0, p[i + 1]);
    y1 = Math.max(y1, p[i + 1]);
  }
  const [cx, cy] = [(x0 + x1) / 2, (y0 + y1) / 2];
  const s = 1.9 / Math.max(x1 - x0, y1 - y0, 1e-300);
  const pos = new Float32Array((p.length / 2) * 3);
  for (let i = 0; i < p.length / 2; i++) {
    pos[3 * i] = (p[2 * i] - cx) * s;
    pos[3 * i + 1] = (p[2 * i + 1] - cy) * s;
  }
  position = new THREE.BufferAttribute(pos, 3);
  for (const g of Object.values(geoms)) g.setAttribute('position', position);
}

function fit(): void {
  camera.zoom = 1;
  controls.target.set(0, 0, 0);
  camera.position.set(0, 0, 5);
  camera.updateProjectionMatrix();
  controls.update();
  dirty = true;
}

function want(future: number, step: number): void {
  const f = futures[future];
  if (!f) return;
  step = Math.max(0, Math.min(step, f.length - 1));
  wanted = { future, step };
  timeline.max = String(f.length - 1);
  timeline.value = String(step);
  $('d-step').textContent = String(step);
  pump();
  writeUrlSoon();
}

function pump(): void {
  if (inFlight || !wanted || (shown && shown.future === wanted.future && shown.step === wanted.step)) return;
  inFlight = true;
  worker.postMessage({ type: 'show', future: wanted.future, step: wanted.step, seq: ++seq });
}

interface Version {
  future: number;
  step: number;
  edges: Uint32Array;
  hull: Uint32Array;
  tent: Uint32Array;
  pending: Uint32Array;
  inserted: number;
  triangles: number;
  vertices: number;
}

function draw(v: Version): void {
  if (!shown || shown.future !== v.future) setPoints(futures[v.future].points);
  geoms.edges.setIndex(new THREE.BufferAttribute(v.edges, 1));
  geoms.hull.setIndex(new THREE.BufferAttribute(v.hull, 1));
  geoms.tent.setIndex(new THREE.BufferAttribute(v.tent, 1));
  geoms.pending.setIndex(new THREE.BufferAttribute(v.pending, 1));
  geoms.inserted.setIndex(new THREE.BufferAttribute(Uint32Array.of(v.inserted), 1));
  drawnEdges = v.edges.length / 2;
  shown = { future: v.future, step: v.step };
  $('d-tris').textContent = String(v.triangles);
  $('d-verts').textContent = String(v.vertices);
  $('d-hull').textContent = String(v.hull.length);
  $('d-pending').textContent = String(v.pending.length);
  $('d-inserted').textContent = `point ${v.inserted}`;
  const tentCount = v.tent.length / 3;
  $('d-caption').textContent =
    v.step === 0
      ? `Version 0: the first triangle, of points ${v.inserted} and two others; ${v.pending.length.toLocaleString('en-US')} points wait to be inserted.`
      : `Version ${v.step}: point ${v.inserted} inserted (orange): the triangles whose circumcircle held it went, and its tent of ${tentCount} triangles joins it to their rim. ${v.triangles.toLocaleString('en-US')} triangles, ${v.pending.length.toLocaleString('en-US')} points to go.`;
  $('d-verified').textContent = '';
  document.body.dataset.shown = String(v.step);
  document.body.dataset.state = 'ready';
  dirty = true;
}

function listFutures(): void {
  $('d-futures').replaceChildren(
    ...futures.map((f, i) => {
      const li = document.createElement('li');
      const b = document.createElement('button');
      b.textContent = `${i === current ? '● ' : ''}#${i} ${f.name} (${f.length.toLocaleString('en-US')} versions)`;
      b.dataset.testid = `future-${i}`;
      b.onclick = () => select(i, Math.min(Number(timeline.value), f.length - 1));
      li.append(b);
      return li;
    }),
  );
}

function select(i: number, step: number): void {
  current = i;
  const f = futures[i];
  $('d-build-ms').textContent = `${f.ms.toFixed(0)} ms${f.threads === undefined ? '' : f.threads === 2 ? ' on 2 threads' : ' on one thread'}`;
  $('d-build-ms').title =
    f.threads === 2
      ? 'each insertion planned in the worker and made on the persistent store by a pool thread (the threaded WebAssembly build: the page is cross-origin isolated)'
      : f.threads === 1
        ? `the single-threaded WebAssembly build: ${f.oneThreadWhy ?? ''}`
        : '';
  $('d-mem').textContent = `${(f.memoryBytes / 1e6).toFixed(1)} MB`;
  listFutures();
  want(i, step);
}

function build(text?: string, name?: string): void {
  const raw = $<HTMLInputElement>('d-n').value.trim();
  const n = Number(raw);
  const seedRaw = $<HTMLInputElement>('d-seed').value.trim();
  const seed = Number(seedRaw);
  if (text === undefined && (raw === '' || !Number.isInteger(n) || n < 3 || n > 5_000_000)) {
    return showError(`n must be a whole number from 3 to 5,000,000 (a triangle needs 3 points; got "${raw}")`);
  }
  if (text === undefined && (seedRaw === '' || !Number.isInteger(seed) || seed < 0)) return showError(`the seed must be a whole number of at least 0 (got "${seedRaw}")`);
  showError('');
  fileName = name ?? null;
  document.body.dataset.state = 'building';
  $('d-status').textContent = 'building…';
  $<HTMLProgressElement>('d-progress').hidden = false;
  $<HTMLProgressElement>('d-progress').value = 0;
  worker.postMessage({ type: 'build', family: $<HTMLSelectElement>('d-family').value, n, seed, text, name });
}

worker.onmessage = (ev: MessageEvent) => {
  const m = ev.data;
  switch (m.type) {
    case 'ready':
      $('d-status').textContent = 'ready';
      break;
    case 'progress': {
      const bar = $<HTMLProgressElement>('d-progress');
      bar.max = m.total;
      bar.value = m.done;
      $('d-status').textContent = `building… ${m.done.toLocaleString('en-US')} of ${m.total.toLocaleString('en-US')} inserted`;
      break;
    }
    case 'built': {
      $<HTMLProgressElement>('d-progress').hidden = true;
      $('d-status').textContent = 'ready';
      const f: Future = { name: m.name, length: m.length, ms: m.ms, memoryBytes: m.memoryBytes, points: m.points, threads: m.threads, oneThreadWhy: m.oneThreadWhy };
      if (m.future === 0) document.body.dataset.threads = m.threads === undefined ? '' : String(m.threads);
      if (m.future === 0) {
        futures.length = 0;
        shown = null;
        fit();
      }
      futures[m.future] = f;
      if (m.duplicates) say(errorBox, `${m.duplicates} repeated point${m.duplicates === 1 ? '' : 's'} skipped (equal to one already inserted)`, 'notice');
      const step = m.future === 0 ? (landAt ?? m.length - 1) : m.length - 1;
      landAt = null;
      select(m.future, step);
      break;
    }
    case 'version':
      inFlight = false;
      draw(m as Version);
      pump();
      break;
    case 'saved':
      download(m.name, m.bytes);
      $('d-history-status').textContent = `saved ${futures[current]?.name ?? 'the future'} (${(m.bytes.byteLength / 1048576).toFixed(1)} MB): open it with the file input above`;
      document.body.dataset.saved = m.name;
      break;
    case 'verified':
      $('d-verified').textContent = `version ${m.step}: Delaunay (exact incircle on every edge, one convex boundary, every inserted point a vertex), checked in ${m.ms.toFixed(0)} ms`;
      break;
    case 'error':
      if (m.during === 'show') {
        inFlight = false;
        pump();
      }
      $<HTMLProgressElement>('d-progress').hidden = true;
      showError(m.message);
      break;
  }
};

function fork(): void {
  const f = futures[current];
  if (!f || !wanted) return;
  // 200 new points inside the points' box, deterministic
  let [x0, y0, x1, y1] = [Infinity, Infinity, -Infinity, -Infinity];
  for (let i = 0; i < f.points.length; i += 2) {
    x0 = Math.min(x0, f.points[i]);
    x1 = Math.max(x1, f.points[i]);
    y0 = Math.min(y0, f.points[i + 1]);
    y1 = Math.max(y1, f.points[i + 1]);
  }
  const add = new Float64Array(400);
  let r = 12345 + futures.length;
  const rand = () => (r = (r * 1103515245 + 12345) % 2147483648) / 2147483648;
  for (let i = 0; i < 200; i++) {
    add[2 * i] = x0 + rand() * (x1 - x0);
    add[2 * i + 1] = y0 + rand() * (y1 - y0);
  }
  worker.postMessage({ type: 'fork', future: current, step: wanted.step, add }, [add.buffer]);
}

timeline.oninput = () => want(current, Number(timeline.value));
$('d-save').onclick = () => {
  if (!futures[current]) return;
  $('d-history-status').textContent = 'saving…';
  worker.postMessage({ type: 'save', future: current });
};
$('d-build').onclick = () => build();
$('d-fork').onclick = fork;
$('d-fit').onclick = fit;
$('d-verify').onclick = () => {
  if (!wanted) return;
  $('d-verified').textContent = `checking version ${wanted.step}…`;
  worker.postMessage({ type: 'verify', future: wanted.future, step: wanted.step });
};
$<HTMLInputElement>('d-file').onchange = async (e) => {
  const input = e.target as HTMLInputElement;
  const file = input.files?.[0];
  input.value = '';
  if (!file) return;
  try {
    const bytes = await file.arrayBuffer();
    // a history saved here (its magic word), or a points file
    if (isHistoryFile(bytes)) {
      showError('');
      fileName = file.name;
      document.body.dataset.state = 'building';
      $('d-status').textContent = `reading ${file.name}…`;
      worker.postMessage({ type: 'open', bytes, name: file.name }, [bytes]);
      return;
    }
    build(new TextDecoder().decode(bytes), file.name);
  } catch (err) {
    showError(`${file.name}: could not be read (${err instanceof Error ? err.message : String(err)})`);
  }
};

function setPlaying(on: boolean): void {
  if (playing) cancelAnimationFrame(playing);
  playing = 0;
  $('d-play').textContent = on ? '❚❚' : '▶';
  $('d-play').setAttribute('aria-label', on ? 'pause' : 'play');
  if (!on) return;
  const f = futures[current];
  if (!f || !wanted) return setPlaying(false);
  let k = wanted.step >= f.length - 1 ? 0 : wanted.step;
  const tick = () => {
    if (!inFlight) {
      k = Math.min(k + Math.max(1, Math.floor(f.length / 300)), f.length - 1);
      want(current, k);
    }
    if (k < f.length - 1) playing = requestAnimationFrame(tick);
    else setPlaying(false);
  };
  playing = requestAnimationFrame(tick);
}
$('d-play').onclick = () => setPlaying(!playing);

let urlTimer = 0;
function writeUrlSoon(): void {
  clearTimeout(urlTimer);
  urlTimer = window.setTimeout(() => {
    if (fileName) return writeParams({ file: fileName, step: wanted?.step });
    writeParams({ family: $<HTMLSelectElement>('d-family').value, n: $<HTMLInputElement>('d-n').value, seed: $<HTMLInputElement>('d-seed').value, step: current === 0 ? wanted?.step : undefined });
  }, 150);
}

function readUrl(): void {
  const p = new URLSearchParams(location.search);
  if (p.has('family')) $<HTMLSelectElement>('d-family').value = p.get('family')!;
  if (p.has('n')) $<HTMLInputElement>('d-n').value = p.get('n')!;
  if (p.has('seed')) $<HTMLInputElement>('d-seed').value = p.get('seed')!;
  if (p.has('step')) landAt = Number(p.get('step'));
  build();
  if (p.has('file')) say(errorBox, `This link was made from the file ${p.get('file')}, which a link cannot carry: open it (above) to see it. Meanwhile, the family's points.`, 'notice');
}

if (matchMedia('(max-width: 760px)').matches) $<HTMLDetailsElement>('about').open = false;
document.body.dataset.state = 'idle';
readUrl();

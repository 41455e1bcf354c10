// The Delaunay view: build a persistent Delaunay triangulation, scrub through its versions (one
// per inserted point), fork futures from any version, and check any version exactly.
import * as THREE from 'three';
import { type DelaunayHistory, buildDelaunay, delaunayPoints, init } from '../js/index.js';

const $ = <T extends HTMLElement>(id: string) => document.getElementById(id) as T;
const canvas = $<HTMLCanvasElement>('d-view');
const timeline = $<HTMLInputElement>('d-timeline');
const renderer = new THREE.WebGLRenderer({ canvas, antialias: true, preserveDrawingBuffer: true });
renderer.setPixelRatio(Math.min(window.devicePixelRatio, 2));
const scene = new THREE.Scene();
scene.background = new THREE.Color(0x15171c);
const camera = new THREE.OrthographicCamera(-1, 1, 1, -1, -1, 1);
const edges = new THREE.LineSegments(new THREE.BufferGeometry(), new THREE.LineBasicMaterial({ color: 0x9aa3b2 }));
const hull = new THREE.LineLoop(new THREE.BufferGeometry(), new THREE.LineBasicMaterial({ color: 0x54a0ff }));
const tent = new THREE.Mesh(new THREE.BufferGeometry(), new THREE.MeshBasicMaterial({ color: 0xff9f43, transparent: true, opacity: 0.45 }));
const pending = new THREE.Points(new THREE.BufferGeometry(), new THREE.PointsMaterial({ color: 0x566070, size: 2 }));
scene.add(pending, tent, edges, hull);

interface Future {
  d: DelaunayHistory;
  name: string;
}
const futures: Future[] = [];
let current = -1;
let xy: Float64Array = new Float64Array(0);
let box = { cx: 0, cy: 0, s: 1 };
let drawnEdges = 0;
let playing = 0;

if (import.meta.env.DEV) {
  (window as unknown as { ptriView: object }).ptriView = { edges: () => drawnEdges };
}

function resize(): void {
  renderer.setSize(canvas.clientWidth, canvas.clientHeight, false);
  const a = canvas.clientWidth / Math.max(canvas.clientHeight, 1);
  Object.assign(camera, { left: -a, right: a, top: 1, bottom: -1 });
  camera.updateProjectionMatrix();
}
window.addEventListener('resize', resize);
resize();
renderer.setAnimationLoop(() => renderer.render(scene, camera));

function showError(m: string): void {
  $('d-error').textContent = m;
  if (m) document.body.dataset.state = 'error';
}

function fit(p: Float64Array): void {
  let [x0, y0, x1, y1] = [Infinity, Infinity, -Infinity, -Infinity];
  for (let i = 0; i < p.length; i += 2) {
    x0 = Math.min(x0, p[i]);
    x1 = Math.max(x1, p[i]);
    y0 = Math.min(y0, p[i + 1]);
    y1 = Math.max(y1, p[i + 1]);
  }
  box = { cx: (x0 + x1) / 2, cy: (y0 + y1) / 2, s: 1.9 / Math.max(x1 - x0, y1 - y0, 1e-300) };
}

const at = (i: number, out: Float32Array, o: number) => {
  out[o] = (xy[2 * i] - box.cx) * box.s;
  out[o + 1] = (xy[2 * i + 1] - box.cy) * box.s;
  out[o + 2] = 0;
};

function show(step: number): void {
  const f = futures[current];
  if (!f) return;
  const s = f.d.snapshot(step);
  const t = s.triangles;
  // each edge once: from triangles, (a, b) with a < b or b across the hull
  const seg: number[] = [];
  for (let i = 0; i < t.length; i += 3) {
    for (let k = 0; k < 3; k++) {
      const a = t[i + k];
      const b = t[i + ((k + 1) % 3)];
      if (a < b) seg.push(a, b);
    }
  }
  for (let i = 0; i < s.hull.length; i++) {
    const a = s.hull[i];
    const b = s.hull[(i + 1) % s.hull.length];
    if (a > b) seg.push(a, b); // hull edges with a > b have no twin listed above
  }
  const pos = new Float32Array(seg.length * 3);
  seg.forEach((v, i) => at(v, pos, 3 * i));
  edges.geometry.setAttribute('position', new THREE.BufferAttribute(pos, 3));
  drawnEdges = seg.length / 2;
  const hp = new Float32Array(s.hull.length * 3);
  s.hull.forEach((v, i) => at(v, hp, 3 * i));
  hull.geometry.setAttribute('position', new THREE.BufferAttribute(hp, 3));
  // the tent: the triangles at the inserted point
  const tp: number[] = [];
  for (let i = 0; i < t.length; i += 3) {
    if (t[i] === s.inserted || t[i + 1] === s.inserted || t[i + 2] === s.inserted) tp.push(t[i], t[i + 1], t[i + 2]);
  }
  const tpos = new Float32Array(tp.length * 3);
  tp.forEach((v, i) => at(v, tpos, 3 * i));
  tent.geometry.setAttribute('position', new THREE.BufferAttribute(tpos, 3));
  const pend = f.d.pending(step);
  const pp = new Float32Array(pend.length * 3);
  pend.forEach((v, i) => at(v, pp, 3 * i));
  pending.geometry.setAttribute('position', new THREE.BufferAttribute(pp, 3));
  $('d-step').textContent = String(step);
  $('d-tris').textContent = String(s.triangleCount);
  $('d-verts').textContent = String(s.vertexCount);
  $('d-hull').textContent = String(s.hull.length);
  $('d-inserted').textContent = `point ${s.inserted}`;
  $('d-verified').textContent = '';
  document.body.dataset.shown = String(step);
}

function listFutures(): void {
  const ul = $('d-futures');
  ul.replaceChildren(
    ...futures.map((f, i) => {
      const li = document.createElement('li');
      const b = document.createElement('button');
      b.textContent = `${i === current ? '● ' : ''}${f.name} (${f.d.length} versions)`;
      b.dataset.testid = `future-${i}`;
      b.onclick = () => select(i, Math.min(Number(timeline.value), f.d.length - 1));
      li.append(b);
      return li;
    }),
  );
}

const buildMs = new Map<DelaunayHistory, number>();

function select(i: number, step: number): void {
  current = i;
  const f = futures[i];
  xy = f.d.points;
  timeline.max = String(f.d.length - 1);
  timeline.value = String(step);
  $('d-build-ms').textContent = `${(buildMs.get(f.d) ?? 0).toFixed(0)} ms`;
  $('d-mem').textContent = `${(f.d.memoryBytes / 1e6).toFixed(1)} MB`;
  listFutures();
  show(step);
}

async function build(): Promise<void> {
  showError('');
  document.body.dataset.state = 'building';
  $('d-status').textContent = 'building…';
  await init();
  try {
    const n = Number($<HTMLInputElement>('d-n').value);
    const seed = Number($<HTMLInputElement>('d-seed').value);
    const pts = delaunayPoints($<HTMLSelectElement>('d-family').value as 'uniform', n, seed);
    const t0 = performance.now();
    const d = buildDelaunay(pts);
    buildMs.set(d, performance.now() - t0);
    if (d.dimension !== 2) {
      d.free();
      throw new Error(`these points have no triangle (dimension ${d.dimension})`);
    }
    for (const f of futures) {
      buildMs.delete(f.d);
      f.d.free();
    }
    futures.length = 0;
    futures.push({ d, name: 'root' });
    fit(pts);
    select(0, d.length - 1);
    $('d-status').textContent = 'ready';
    document.body.dataset.state = 'ready';
  } catch (e) {
    $('d-status').textContent = 'error';
    showError(e instanceof Error ? e.message : String(e));
  }
}

function fork(): void {
  const f = futures[current];
  if (!f) return;
  const step = Number(timeline.value);
  try {
    const pend = f.d.pending(step);
    const drop = Array.from(pend.filter((_, i) => i % 2 === 0));
    // 200 new points inside the bounding box, deterministic
    const add = new Float64Array(400);
    let r = 12345 + futures.length;
    const rand = () => ((r = (r * 1103515245 + 12345) % 2147483648) / 2147483648);
    for (let i = 0; i < 200; i++) {
      add[2 * i] = box.cx + (rand() - 0.5) * (1.9 / box.s);
      add[2 * i + 1] = box.cy + (rand() - 0.5) * (1.9 / box.s);
    }
    const t0 = performance.now();
    const g = f.d.fork(step, { addPoints: add, removePoints: drop });
    buildMs.set(g, performance.now() - t0);
    futures.push({ d: g, name: `fork of ${f.name} at ${step}` });
    select(futures.length - 1, g.length - 1);
  } catch (e) {
    showError(e instanceof Error ? e.message : String(e));
  }
}

timeline.oninput = () => show(Number(timeline.value));
$('d-build').onclick = () => void build();
$('d-fork').onclick = fork;
$('d-verify').onclick = () => {
  const f = futures[current];
  if (!f) return;
  try {
    f.d.verify(Number(timeline.value));
    $('d-verified').textContent = `version ${timeline.value}: Delaunay (exact incircle on every edge, convex hull boundary)`;
  } catch (e) {
    showError(e instanceof Error ? e.message : String(e));
  }
};
$('d-play').onclick = () => {
  if (playing) {
    cancelAnimationFrame(playing);
    playing = 0;
    return;
  }
  const f = futures[current];
  if (!f) return;
  let k = Number(timeline.value) >= f.d.length - 1 ? 0 : Number(timeline.value);
  const tick = () => {
    k = Math.min(k + Math.max(1, Math.floor(f.d.length / 300)), f.d.length - 1);
    timeline.value = String(k);
    show(k);
    playing = k < f.d.length - 1 ? requestAnimationFrame(tick) : 0;
  };
  playing = requestAnimationFrame(tick);
};
document.body.dataset.state = 'idle';

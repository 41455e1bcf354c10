// The terrain view: build a TIN of a DEM in a worker, then move across every resolution.
import * as THREE from 'three';
import { OrbitControls } from 'three/examples/jsm/controls/OrbitControls.js';

interface Lv {
  points: number;
  triangles: number;
  maxError: number;
  rmse: number;
}

const $ = <T extends HTMLElement>(id: string) => document.getElementById(id) as T;
const canvas = $<HTMLCanvasElement>('t-view');
const lod = $<HTMLInputElement>('lod');
const worker = new Worker(new URL('./terrain-worker.ts', import.meta.url), { type: 'module' });
let levels: Lv[] = [];
let seq = 0;
let grid = { width: 1, height: 1, cellSize: 1 };

const renderer = new THREE.WebGLRenderer({ canvas, antialias: true, preserveDrawingBuffer: true });
renderer.setPixelRatio(Math.min(window.devicePixelRatio, 2));
const scene = new THREE.Scene();
scene.background = new THREE.Color(0x15171c);
const camera = new THREE.PerspectiveCamera(40, 1, 0.01, 100);
camera.position.set(0, 1.1, 1.3);
const controls = new OrbitControls(camera, canvas);
controls.enableDamping = true;
scene.add(new THREE.HemisphereLight(0xffffff, 0x404050, 1.0));
const sun = new THREE.DirectionalLight(0xffffff, 2.0);
sun.position.set(-1, 2, 1);
scene.add(sun);
const geometry = new THREE.BufferGeometry();
const materials = {
  shaded: new THREE.MeshStandardMaterial({ color: 0x9db37a, flatShading: true }),
  wireframe: new THREE.MeshBasicMaterial({ color: 0xdde6f0, wireframe: true }),
  hillshade: new THREE.MeshLambertMaterial({ vertexColors: true }),
};
const mesh = new THREE.Mesh<THREE.BufferGeometry, THREE.Material>(geometry, materials.shaded);
mesh.rotation.x = -Math.PI / 2;
scene.add(mesh);

function onWindowResize(): void {
  renderer.setSize(canvas.clientWidth, canvas.clientHeight, false);
  camera.aspect = canvas.clientWidth / Math.max(canvas.clientHeight, 1);
  camera.updateProjectionMatrix();
}
window.addEventListener('resize', onWindowResize);
onWindowResize();
renderer.setAnimationLoop(() => {
  controls.update();
  renderer.render(scene, camera);
});

function showError(m: string): void {
  $('t-error').textContent = m;
}

async function build(bytes?: ArrayBuffer): Promise<void> {
  showError('');
  document.body.dataset.state = 'building';
  $('t-status').textContent = 'building…';
  const b = bytes ?? (await (await fetch(`/${$<HTMLSelectElement>('dem').value}`)).arrayBuffer());
  const maxError = Number($<HTMLInputElement>('t-max-error').value);
  const maxPoints = Number($<HTMLInputElement>('t-max-points').value);
  worker.postMessage({ type: 'build', bytes: new Uint8Array(b), maxError, maxPoints });
}

function show(version: number): void {
  const l = levels[version];
  if (!l) return;
  $('t-points').textContent = String(l.points);
  $('tri-count').textContent = String(l.triangles);
  $('t-err').textContent = l.maxError.toFixed(2);
  $('t-rmse').textContent = l.rmse.toFixed(3);
  worker.postMessage({ type: 'mesh', version, seq: ++seq });
  drawChart(version);
}

worker.onmessage = (ev: MessageEvent) => {
  const m = ev.data;
  if (m.type === 'progress') {
    const bar = $<HTMLProgressElement>('t-progress');
    if (m.fraction !== undefined) {
      bar.max = 1;
      bar.value = m.fraction;
      $('t-status').textContent = `building… ${m.points} points, max error ${m.maxError.toFixed(2)}`;
    }
  } else if (m.type === 'built') {
    $<HTMLProgressElement>('t-progress').value = 1;
    levels = m.levels;
    grid = { width: m.width, height: m.height, cellSize: 1 }; // meshes come in sample units
    lod.max = String(levels.length - 1);
    lod.value = String(levels.length - 1);
    $('t-build').textContent = `${levels.length} versions, ${m.ms.toFixed(0)} ms`;
    $('t-status').textContent = 'ready';
    if (m.warning) showError(`${m.warning} (the ${levels.length} versions that fit stay scrubbable)`);
    show(levels.length - 1);
  } else if (m.type === 'mesh') {
    if (m.seq !== seq) return;
    setMesh(m.mesh.positions, m.mesh.indices);
    document.body.dataset.state = 'ready';
    document.body.dataset.shown = String(m.mesh.version);
  } else if (m.type === 'file') {
    const a = document.createElement('a');
    a.href = URL.createObjectURL(new Blob([m.bytes]));
    a.download = `terrain-${lod.value}.${m.format}`;
    a.click();
  } else if (m.type === 'error') {
    showError(m.message);
    $('t-status').textContent = 'error';
    document.body.dataset.state = 'error';
  }
};

function setMesh(positions: Float64Array, indices: Uint32Array): void {
  const ex = Number($<HTMLInputElement>('exaggerate').value) || 1;
  const span = Math.max(grid.width, grid.height) * grid.cellSize;
  const p = new Float32Array(positions.length);
  let zlo = Infinity;
  let zhi = -Infinity;
  for (let i = 2; i < positions.length; i += 3) {
    zlo = Math.min(zlo, positions[i]);
    zhi = Math.max(zhi, positions[i]);
  }
  // relief drawn relative to the extent (cell sizes may be degrees while heights are metres)
  const relief = (0.08 * ex) / Math.max(zhi - zlo, 1e-9);
  const colors = new Float32Array(positions.length);
  const c = new THREE.Color();
  for (let i = 0; i < positions.length; i += 3) {
    p[i] = positions[i] / span - (grid.width * grid.cellSize) / span / 2;
    p[i + 1] = positions[i + 1] / span - (grid.height * grid.cellSize) / span / 2;
    p[i + 2] = (positions[i + 2] - zlo) * relief;
    const t = (positions[i + 2] - zlo) / Math.max(zhi - zlo, 1e-9);
    c.setHSL(0.33 - 0.3 * t, 0.45, 0.3 + 0.45 * t);
    colors.set([c.r, c.g, c.b], i);
  }
  geometry.setAttribute('position', new THREE.BufferAttribute(p, 3));
  geometry.setAttribute('color', new THREE.BufferAttribute(colors, 3));
  geometry.setIndex(new THREE.BufferAttribute(indices, 1));
  geometry.computeVertexNormals();
  geometry.computeBoundingSphere();
}

function drawChart(version: number): void {
  const cv = $<HTMLCanvasElement>('t-chart');
  const g = cv.getContext('2d')!;
  g.fillStyle = '#1b1e25';
  g.fillRect(0, 0, cv.width, cv.height);
  if (levels.length < 2) return;
  const maxP = levels[levels.length - 1].points;
  let vmin = Infinity;
  let vmax = 0;
  for (const l of levels) {
    for (const v of [l.maxError, l.rmse]) {
      if (v > 0) {
        vmin = Math.min(vmin, v);
        vmax = Math.max(vmax, v);
      }
    }
  }
  const lo = Math.log10(vmin);
  const hi = Math.log10(vmax);
  const x = (p: number) => 5 + (p / maxP) * (cv.width - 10);
  const y = (v: number) => cv.height - 5 - ((Math.log10(Math.max(v, 10 ** lo)) - lo) / Math.max(hi - lo, 1e-9)) * (cv.height - 10);
  for (const [key, color] of [['maxError', '#ff9f43'], ['rmse', '#54a0ff']] as const) {
    g.strokeStyle = color;
    g.beginPath();
    const stride = Math.max(1, Math.floor(levels.length / cv.width));
    for (let i = 0; i < levels.length; i += stride) {
      const l = levels[i];
      if (i === 0) g.moveTo(x(l.points), y(l[key]));
      else g.lineTo(x(l.points), y(l[key]));
    }
    g.stroke();
  }
  g.strokeStyle = '#fff';
  g.beginPath();
  g.moveTo(x(levels[version].points), 0);
  g.lineTo(x(levels[version].points), cv.height);
  g.stroke();
}

lod.oninput = () => show(Number(lod.value));
$('terrain-build').onclick = () => void build();
$<HTMLInputElement>('dem-file').onchange = async (e) => {
  const f = (e.target as HTMLInputElement).files?.[0];
  if (f) await build(await f.arrayBuffer());
};
$<HTMLSelectElement>('look').onchange = (e) => {
  mesh.material = materials[(e.target as HTMLSelectElement).value as keyof typeof materials];
};
$<HTMLInputElement>('exaggerate').onchange = () => show(Number(lod.value));
for (const b of document.querySelectorAll<HTMLButtonElement>('.t-export')) {
  b.onclick = () =>
    worker.postMessage({
      type: 'export',
      version: Number(lod.value),
      format: b.dataset.format,
      exaggerate: Number($<HTMLInputElement>('exaggerate').value) || 1,
      skirt: $<HTMLInputElement>('t-skirt').checked,
      base: $<HTMLInputElement>('t-base').checked,
    });
}
document.body.dataset.state = 'idle';

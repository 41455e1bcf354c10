// The hull explorer: build in a worker, watch and scrub the steps already made, fork futures at any
// step, switch between them. State that fits goes in the URL, so a link reproduces the view.
import { Vector3 } from 'three';
import { HullScene, type StepView } from './scene';
import type { Reply, Request } from './protocol';
import { exportHull, init, parsePoints, type Edit, type HullFormatName } from '../js/index.js';

interface Future {
  local: number;
  id: number | null;
  parent: number | null;
  forkStep: number;
  summary: string;
  points: Float64Array;
  base: Uint32Array;
  steps: StepView[]; // step forkStep + 1 + i
  done: boolean;
  pending: number;
  total: number;
  counters: { tests: Float64Array; keys: Float64Array } | null;
  stats: Record<string, number> | null;
  faces: number | null;
  /** How it was forked, for the URL (null for the root or an edit too large to share). */
  spec: ForkSpec | null;
}

/** A fork's edit, small enough for a link: regenerated points, removed and moved pending points. */
interface ForkSpec {
  step: number;
  n: number;
  dist: string;
  scale: number;
  gen: number;
  reseed?: number;
  rm?: number[];
  mv?: [number, number, number, number][];
}

interface View {
  scene: HullScene;
  at: { local: number; step: number } | null;
}

const $ = <T extends HTMLElement>(id: string) => document.getElementById(id) as T;
const canvas = $<HTMLCanvasElement>('view');
const errorBox = $('error');
const timeline = $<HTMLInputElement>('timeline');
const futuresList = $('futures');
const scene = new HullScene(canvas);
// what the view draws, for the browser tests (development server only)
if (import.meta.env.DEV) {
  (window as unknown as { ptriView: object }).ptriView = { faces: () => Array.from(scene.currentFaces()), drawn: () => scene.drawnIndexCount() };
}
const primary: View = { scene, at: null };
let secondary: View | null = null;
// edits of the pending points at the shown step, applied by "Fork here"
const marked = new Set<number>();
const moved = new Map<number, Vector3>();
let shownStates: { local: number; step: number; states: Uint8Array } | null = null;
let specQueue: ForkSpec[] = [];
const specOf = new Map<number, ForkSpec>(); // by request order: next started fork gets it
let nextSpec: ForkSpec | null = null;
const worker = new Worker(new URL('./worker.ts', import.meta.url), { type: 'module' });
const futures = new Map<number, Future>();
let current: { local: number; step: number } | null = null;
let playing = false;
let statesWanted: { local: number; step: number } | null = null;
let statesInFlight = false;
let pendingJump: number | null = null;

function send(r: Request, transfer: Transferable[] = []): void {
  worker.postMessage(r, transfer);
}

function showError(m: string): void {
  errorBox.textContent = m;
}

// --- versions -------------------------------------------------------------------------------------

function lengthOf(f: Future): number {
  return f.forkStep + f.steps.length + 1;
}

function record(f: Future, k: number): StepView {
  if (k > f.forkStep || f.parent === null) return f.steps[k - f.forkStep - 1];
  return record(futures.get(f.parent)!, k);
}

function chain(f: Future): Future[] {
  const out = [f];
  while (out[out.length - 1].parent !== null) out.push(futures.get(out[out.length - 1].parent!)!);
  return out;
}

/** The last step whose version two futures share. */
function shared(a: Future, b: Future): number {
  if (a === b) return Infinity;
  const ca = chain(a);
  const cb = chain(b);
  const lca = ca.find((x) => cb.includes(x))!;
  const side = (c: Future[]) => {
    const i = c.indexOf(lca);
    return i === 0 ? Infinity : c[i - 1].forkStep;
  };
  return Math.min(side(ca), side(cb));
}

/** Moves a view to version `step` of future `local` by diffs from what it shows. */
function move(view: View, local: number, step: number): number {
  const f = futures.get(local)!;
  step = Math.max(0, Math.min(step, lengthOf(f) - 1));
  const was = view.at && futures.get(view.at.local);
  if (!view.at || !was || was.points !== f.points) {
    // another point set: new buffers, from the first version
    const root = chain(f)[chain(f).length - 1];
    view.scene.reset(f.points, root.base);
    view.at = { local: root.local, step: 0 };
  }
  const from = futures.get(view.at.local)!;
  const m = Math.min(view.at.step, step, shared(from, f));
  for (let k = view.at.step; k > m; k--) view.scene.apply(record(from, k), -1);
  for (let k = m + 1; k <= step; k++) view.scene.apply(record(f, k), 1);
  view.at = { local, step };
  view.scene.highlight(step > 0 ? record(f, step) : null);
  return step;
}

/** Moves the main view (and the split view, to the same step) and updates the panels. */
function goto(local: number, step: number): void {
  const f = futures.get(local)!;
  const changed = !current || current.local !== local || current.step !== step;
  step = move(primary, local, step);
  current = { local, step };
  if (changed && (marked.size || moved.size)) clearEdits();
  if (secondary?.at) move(secondary, secondary.at.local, step);
  timeline.max = String(lengthOf(f) - 1);
  timeline.value = String(step);
  $('step').textContent = String(step);
  $('last-step').textContent = String(lengthOf(f) - 1);
  $('face-count').textContent = String(scene.faces);
  $('vertex-count').textContent = String(scene.faces / 2 + 2);
  $('light').textContent = step > 0 ? `point ${record(f, step).light}` : '–';
  const c = f.counters;
  const own = step - f.forkStep - 1;
  $('tests').textContent = c && own >= 0 && own < c.tests.length ? String(c.tests[own]) : '–';
  $('keys').textContent = c && own >= 0 && own < c.keys.length ? String(c.keys[own]) : '–';
  ($('fork') as HTMLButtonElement).disabled = !f.done;
  renderFutures();
  drawChart();
  requestStates();
  writeUrl();
  $('split-label').textContent = secondary?.at ? `right: #${futures.get(secondary.at.local)!.id ?? '…'} at step ${secondary.at.step}` : '';
}

function clearEdits(): void {
  marked.clear();
  moved.clear();
  scene.showEdits([], moved);
  $('edits').textContent = 'none';
}

function showEdits(): void {
  scene.showEdits([...marked], moved);
  $('edits').textContent = marked.size || moved.size ? `${marked.size} to delete, ${moved.size} moved` : 'none';
}

function requestStates(): void {
  if (!current) return;
  const f = futures.get(current.local)!;
  if (!f.done) return;
  statesWanted = { ...current };
  if (!statesInFlight) {
    statesInFlight = true;
    send({ type: 'states', local: statesWanted.local, step: statesWanted.step });
    statesWanted = null;
  }
}

// --- worker replies -------------------------------------------------------------------------------

worker.onmessage = (ev: MessageEvent<Reply>) => {
  const m = ev.data;
  switch (m.type) {
    case 'started': {
      const f: Future = {
        local: m.local,
        id: null,
        parent: m.parent,
        forkStep: m.forkStep,
        summary: m.summary,
        points: m.points,
        base: m.base,
        steps: [],
        done: false,
        pending: 0,
        total: m.points.length / 3,
        counters: null,
        stats: null,
        faces: null,
        spec: m.parent === null ? null : nextSpec,
      };
      nextSpec = null;
      futures.set(m.local, f);
      if (m.parent === null) {
        current = null;
        goto(m.local, 0);
      } else {
        goto(m.local, m.forkStep);
      }
      break;
    }
    case 'steps': {
      const f = futures.get(m.local)!;
      f.steps.push(...m.steps);
      f.pending = m.pending;
      const prog = $<HTMLProgressElement>('progress');
      prog.max = m.total;
      prog.value = m.total - m.pending;
      $('pending').textContent = String(m.pending);
      if (current?.local === m.local) {
        timeline.max = String(lengthOf(f) - 1);
        $('last-step').textContent = String(lengthOf(f) - 1);
        if (pendingJump !== null && specQueue.length === 0 && nextSpec === null && pendingJump < lengthOf(f)) {
          goto(m.local, pendingJump);
          pendingJump = null;
        }
      }
      break;
    }
    case 'done': {
      const f = futures.get(m.local)!;
      f.done = true;
      f.id = m.id;
      f.stats = m.stats;
      f.faces = m.faces;
      $('build-info').textContent = `${m.length} versions, ${(m.memoryBytes / 2 ** 20).toFixed(1)} MiB`;
      if (m.warning) showError(`${m.warning} (the ${m.length} versions that fit stay scrubbable)`);
      send({ type: 'counters', local: m.local });
      if (current?.local === m.local) {
        if (pendingJump !== null && specQueue.length === 0) {
          goto(m.local, pendingJump);
          pendingJump = null;
        } else {
          goto(m.local, current.step);
        }
      }
      document.body.dataset.state = 'ready';
      const spec = specQueue.shift();
      if (spec) forkWith(spec);
      break;
    }
    case 'states': {
      statesInFlight = false;
      if (current && m.local === current.local && m.step === current.step) {
        scene.colorPoints(m.states, m.pendingFaces);
        shownStates = { local: m.local, step: m.step, states: m.states };
        let pending = 0;
        for (const s of m.states) if (s === 0) pending++;
        $('pending').textContent = String(pending);
      }
      if (statesWanted) requestStates();
      break;
    }
    case 'counters': {
      const f = futures.get(m.local)!;
      f.counters = { tests: m.planeSideTests, keys: m.keyComparisons };
      if (current?.local === m.local) goto(m.local, current.step);
      break;
    }
    case 'error':
      showError(m.message);
      document.body.dataset.state = 'error';
      break;
  }
};

// --- the futures tree and the chart -----------------------------------------------------------------

function renderFutures(): void {
  futuresList.replaceChildren();
  const depth = (f: Future) => chain(f).length - 1;
  const order: Future[] = [];
  const visit = (parent: number | null) => {
    for (const f of futures.values()) {
      if (f.parent === parent) {
        order.push(f);
        visit(f.local);
      }
    }
  };
  visit(null);
  for (const f of order) {
    const li = document.createElement('li');
    li.dataset.local = String(f.local);
    li.style.paddingLeft = `${0.3 + depth(f)}rem`;
    const label = f.parent === null ? 'root' : `fork @${f.forkStep}: ${f.summary}`;
    const end = f.done ? `${f.faces} faces` : 'building';
    li.textContent = `#${f.id ?? '…'} ${label} — ${lengthOf(f) - 1} steps, ${end}`;
    if (current?.local === f.local) li.classList.add('current');
    li.onclick = (e) => {
      if (secondary && e.altKey) {
        move(secondary, f.local, current ? current.step : 0);
        if (current) goto(current.local, current.step);
      } else {
        goto(f.local, current ? current.step : 0);
      }
    };
    futuresList.append(li);
  }
}

function drawChart(): void {
  const c = $<HTMLCanvasElement>('chart');
  const g = c.getContext('2d')!;
  g.fillStyle = '#1b1e25';
  g.fillRect(0, 0, c.width, c.height);
  if (!current) return;
  const f = futures.get(current.local)!;
  if (!f.counters || f.counters.tests.length === 0) return;
  const { tests, keys } = f.counters;
  const max = Math.max(tests[tests.length - 1], keys[keys.length - 1], 1);
  const line = (a: Float64Array, color: string) => {
    g.strokeStyle = color;
    g.beginPath();
    const stride = Math.max(1, Math.floor(a.length / c.width));
    for (let i = 0; i < a.length; i += stride) {
      const x = (i / (a.length - 1 || 1)) * (c.width - 10) + 5;
      const y = c.height - 5 - (a[i] / max) * (c.height - 10);
      if (i === 0) g.moveTo(x, y);
      else g.lineTo(x, y);
    }
    g.stroke();
  };
  line(tests, '#ff9f43');
  line(keys, '#54a0ff');
  const own = current.step - f.forkStep - 1;
  const x = (Math.max(own, 0) / (tests.length - 1 || 1)) * (c.width - 10) + 5;
  g.strokeStyle = '#fff';
  g.beginPath();
  g.moveTo(x, 0);
  g.lineTo(x, c.height);
  g.stroke();
}

// --- controls ---------------------------------------------------------------------------------------

function build(points?: Float64Array): void {
  showError('');
  document.body.dataset.state = 'building';
  futures.clear();
  current = null;
  const dist = $<HTMLSelectElement>('dist').value;
  const n = Number($<HTMLInputElement>('n').value);
  const seed = Number($<HTMLInputElement>('seed').value);
  if (!points && (!Number.isInteger(n) || n < 4 || n > 2_000_000)) {
    showError(`n must be an integer from 4 to 2,000,000 (got ${$<HTMLInputElement>('n').value})`);
    return;
  }
  if (!Number.isInteger(seed) || seed < 0) {
    showError(`the seed must be a non-negative integer (got ${$<HTMLInputElement>('seed').value})`);
    return;
  }
  send({ type: 'build', dist, n, seed, points });
}

$('build').onclick = () => build();

$('fork').onclick = () => {
  if (!current) return;
  const n = Number($<HTMLInputElement>('fork-n').value);
  const scale = Number($<HTMLInputElement>('fork-scale').value);
  if (!Number.isInteger(n) || n < 0) return showError('the number of points to add must be a non-negative integer');
  if (!Number.isFinite(scale) || scale <= 0) return showError('the scale must be a positive number');
  const spec: ForkSpec = { step: current.step, n, dist: $<HTMLSelectElement>('fork-dist').value, scale, gen: futures.size * 7919 + current.step };
  if ($<HTMLInputElement>('fork-reseed').checked) spec.reseed = futures.size * 104729 + current.step;
  if (marked.size) spec.rm = [...marked].sort((a, b) => a - b);
  if (moved.size) spec.mv = [...moved].map(([i, p]) => [i, p.x, p.y, p.z]);
  forkWith(spec, current.local);
  clearEdits();
};

/** Forks `local` (the shown future by default) with a spec. */
function forkWith(spec: ForkSpec, local = current?.local): void {
  if (local === undefined) return;
  const edit: Edit = {};
  if (spec.n > 0) edit.addPoints = randomPoints(spec.dist, spec.n, spec.gen, spec.scale);
  if (spec.reseed !== undefined) edit.reseed = spec.reseed;
  if (spec.rm) edit.removePoints = spec.rm;
  if (spec.mv) edit.movePoints = { indices: spec.mv.map((m) => m[0]), positions: Float64Array.from(spec.mv.flatMap((m) => m.slice(1))) };
  nextSpec = spec;
  send({ type: 'fork', local, step: spec.step, edit });
}
void specOf;

/** Points for a fork's edit (a simple seeded generator; the library's distributions are in the worker). */
function randomPoints(dist: string, n: number, seed: number, scale: number): Float64Array {
  let s = (seed * 2654435761) >>> 0 || 1;
  const rnd = () => {
    s ^= s << 13;
    s ^= s >>> 17;
    s ^= s << 5;
    return (s >>> 0) / 4294967296;
  };
  const out = new Float64Array(3 * n);
  for (let i = 0; i < n; i++) {
    let x: number, y: number, z: number, r2: number;
    do {
      x = 2 * rnd() - 1;
      y = 2 * rnd() - 1;
      z = 2 * rnd() - 1;
      r2 = x * x + y * y + z * z;
    } while (r2 > 1 || r2 < 1e-9);
    // the paper's shapes (crates/ptri-hull/src/dist.rs), at the explorer's scale
    if (dist === 'bord-heavy') {
      out.set([x * scale, y * scale, r2 * scale], 3 * i);
      continue;
    }
    if (dist === 'eq-heavy' || dist === 'pol-heavy') {
      const r = Math.sqrt(r2);
      [x, y, z] = [x / r, y / r, z / r];
      if (dist === 'eq-heavy') [x, y] = [100 * x, 100 * y];
      else z = 100 * z;
    }
    const r = Math.sqrt(x * x + y * y + z * z);
    const k = dist === 'in-ball' ? scale : scale / r;
    out.set([x * k, y * k, z * k], 3 * i);
  }
  return out;
}

timeline.oninput = () => current && goto(current.local, Number(timeline.value));
$('back').onclick = () => current && goto(current.local, current.step - 1);
$('fwd').onclick = () => current && goto(current.local, current.step + 1);
$('play').onclick = () => togglePlay();

function togglePlay(): void {
  playing = !playing;
  $('play').textContent = playing ? '❚❚' : '▶';
  if (playing) requestAnimationFrame(tick);
}

function tick(): void {
  if (!playing || !current) return;
  const f = futures.get(current.local)!;
  const next = Math.min(current.step + Number($<HTMLSelectElement>('speed').value), lengthOf(f) - 1);
  goto(current.local, next);
  if (next >= lengthOf(f) - 1 && f.done) togglePlay();
  else requestAnimationFrame(tick);
}

window.addEventListener('keydown', (e) => {
  if ((e.target as HTMLElement).tagName === 'INPUT' && (e.target as HTMLInputElement).type !== 'range') return;
  if (e.key === ' ') {
    e.preventDefault();
    togglePlay();
  } else if (e.key === 'ArrowLeft' && current) {
    e.preventDefault();
    goto(current.local, current.step - 1);
  } else if (e.key === 'ArrowRight' && current) {
    e.preventDefault();
    goto(current.local, current.step + 1);
  }
});

async function loadFile(file: File): Promise<void> {
  try {
    await init();
    const pts = parsePoints(await file.text());
    if (pts.length < 3) throw new Error('the file has no points');
    build(pts);
  } catch (e) {
    showError(`${file.name}: ${e instanceof Error ? e.message : String(e)}`);
    document.body.dataset.state = 'error';
  }
}

$<HTMLInputElement>('file-input').onchange = (e) => {
  const f = (e.target as HTMLInputElement).files?.[0];
  if (f) void loadFile(f);
};
canvas.addEventListener('dragover', (e) => e.preventDefault());
canvas.addEventListener('drop', (e) => {
  e.preventDefault();
  const f = e.dataTransfer?.files[0];
  if (f) void loadFile(f);
});

function download(name: string, text: string): void {
  const a = document.createElement('a');
  a.href = URL.createObjectURL(new Blob([text], { type: 'text/plain' }));
  a.download = name;
  a.click();
  URL.revokeObjectURL(a.href);
}
const exportAs = (format: HullFormatName) => {
  if (!current) return;
  try {
    download(`hull-${current.step}.${format}`, exportHull(futures.get(current.local)!.points, scene.currentFaces(), format));
  } catch (e) {
    showError(e instanceof Error ? e.message : String(e));
  }
};
$('export-obj').onclick = () => exportAs('obj');
$('export-ply').onclick = () => exportAs('ply');
$('export-stl').onclick = () => exportAs('stl');

// --- editing pending points with the pointer ---------------------------------------------------------
// click: mark / unmark a pending point for deletion; shift-drag: mark every pending point in a box;
// alt-drag a pending point: move it. "Fork here" applies the edits.

const isPending = (i: number) =>
  !!current && !!shownStates && shownStates.local === current.local && shownStates.step === current.step && shownStates.states[i] === 0;
const box = $('select-box');
let drag: { x: number; y: number; mode: 'click' | 'box' | 'move'; index: number | null; moved: boolean } | null = null;

canvas.addEventListener('pointerdown', (e) => {
  const r = canvas.getBoundingClientRect();
  const [x, y] = [e.clientX - r.left, e.clientY - r.top];
  if (e.shiftKey) {
    drag = { x, y, mode: 'box', index: null, moved: false };
    scene.controls.enabled = false;
  } else if (e.altKey) {
    const i = scene.pick(x, y);
    if (i !== null && isPending(i)) {
      drag = { x, y, mode: 'move', index: i, moved: false };
      scene.controls.enabled = false;
    }
  } else {
    drag = { x, y, mode: 'click', index: null, moved: false };
  }
});
canvas.addEventListener('pointermove', (e) => {
  if (!drag) return;
  const r = canvas.getBoundingClientRect();
  const [x, y] = [e.clientX - r.left, e.clientY - r.top];
  if (Math.hypot(x - drag.x, y - drag.y) > 3) drag.moved = true;
  if (drag.mode === 'box') {
    Object.assign(box.style, { display: 'block', left: `${Math.min(x, drag.x)}px`, top: `${Math.min(y, drag.y)}px`, width: `${Math.abs(x - drag.x)}px`, height: `${Math.abs(y - drag.y)}px` });
  } else if (drag.mode === 'move' && drag.index !== null) {
    moved.set(drag.index, scene.dragTo(x, y, moved.get(drag.index) ?? scene.point(drag.index)));
    showEdits();
  }
});
canvas.addEventListener('pointerup', (e) => {
  if (!drag) return;
  const r = canvas.getBoundingClientRect();
  const [x, y] = [e.clientX - r.left, e.clientY - r.top];
  if (drag.mode === 'box') {
    for (const i of scene.inRect(drag.x, drag.y, x, y, isPending)) marked.add(i);
    box.style.display = 'none';
  } else if (drag.mode === 'click' && !drag.moved) {
    const i = scene.pick(x, y);
    if (i !== null && isPending(i)) {
      if (marked.has(i)) marked.delete(i);
      else marked.add(i);
    }
  }
  showEdits();
  drag = null;
  scene.controls.enabled = true;
});
$('clear-edits').onclick = () => clearEdits();

// --- the split view: a second future side by side, its camera following the first ---------------------

$<HTMLInputElement>('split').onchange = (e) => {
  const on = (e.target as HTMLInputElement).checked;
  document.body.classList.toggle('split', on);
  if (on) {
    const c2 = $<HTMLCanvasElement>('view2');
    secondary = { scene: new HullScene(c2), at: null };
    secondary.scene.controls.enabled = false;
    scene.follower = secondary.scene;
    if (current) {
      const other = [...futures.values()].find((f) => f.local !== current!.local) ?? futures.get(current.local)!;
      move(secondary, other.local, current.step);
      goto(current.local, current.step);
    }
  } else if (secondary) {
    scene.follower = null;
    secondary.scene.renderer.setAnimationLoop(null);
    secondary.scene.renderer.dispose();
    secondary = null;
    $('split-label').textContent = '';
  }
  scene.onWindowResize();
};

// --- the URL ----------------------------------------------------------------------------------------

function writeUrl(): void {
  if (!current) return;
  const p = new URLSearchParams({
    dist: $<HTMLSelectElement>('dist').value,
    n: $<HTMLInputElement>('n').value,
    seed: $<HTMLInputElement>('seed').value,
    step: String(current.step),
  });
  const specs = chain(futures.get(current.local)!)
    .reverse()
    .slice(1)
    .map((f) => f.spec);
  if (specs.length && specs.every((x) => x !== null)) {
    const text = JSON.stringify(specs);
    if (text.length < 8000) p.set("forks", text);
  }
  history.replaceState(null, '', `?${p}`);
}

function readUrl(): void {
  const p = new URLSearchParams(location.search);
  if (!p.has('n')) return;
  const dist = p.get('dist');
  if (dist) $<HTMLSelectElement>('dist').value = dist;
  $<HTMLInputElement>('n').value = p.get('n')!;
  if (p.has('seed')) $<HTMLInputElement>('seed').value = p.get('seed')!;
  if (p.has('step')) pendingJump = Number(p.get('step'));
  if (p.has('forks')) {
    try {
      specQueue = JSON.parse(p.get('forks')!) as ForkSpec[];
    } catch {
      showError('the link\'s forks are not readable; showing the root future');
    }
  }
  build();
}

$('wasm-status').textContent = 'ready';
document.body.dataset.state = 'idle';
(window as unknown as { ptriScene: HullScene }).ptriScene = scene;
readUrl();

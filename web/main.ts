// The hull explorer: build in a worker and watch it, jump to any step at once, see each step in
// two halves (its lit faces, then its tent), fork futures anywhere, compare two side by side.
// The worker holds every history; the page asks for one version per view at a time and applies
// the patch from the version it shows. What fits goes in the URL, so a link rebuilds the view.
import { Vector3 } from 'three';
import type { Edit, HullFormatName } from '../js/index.js';
import type { Phase, Reply, Request } from './protocol';
import { renderHost, type RenderReply, type RenderRequest } from './render';
import { canOffscreen } from './offscreen';
import { $, download, drawChart, fromBase64, isHistoryFile, say, toBase64, words, writeParams } from './ui';

import type { ForkSpec, Future, ViewState, Wish } from './explorer-types';
import { randomPoints } from './fork-points';
import { applyPatch, caption, exposeProbes, newView, same } from './explorer-view';

const canvas = $<HTMLCanvasElement>('view');
const errorBox = $('error');
const timeline = $<HTMLInputElement>('timeline');
const futuresList = $('futures');
const hint = $('hint');
const worker = new Worker(new URL('./worker.ts', import.meta.url), { type: 'module' });
const futures = new Map<number, Future>();

// --- drawing: in a worker of its own when the browser can hand it the canvas ------------------------
const offscreen = canOffscreen();
let draw: (m: RenderRequest, transfer?: Transferable[]) => void;
if (offscreen) {
  const r = new Worker(new URL('./render-worker.ts', import.meta.url), { type: 'module' });
  r.onmessage = (e: MessageEvent<RenderReply>) => onRender(e.data);
  draw = (m, transfer = []) => r.postMessage(m, transfer);
} else {
  const host = renderHost((m) => onRender(m));
  draw = (m) => host(m);
}
const mirrored = import.meta.env.DEV;

function onRender(m: RenderReply): void {
  const vs = views[m.view];
  if (!vs) return;
  if (m.type === 'camera') vs.picker.setCamera(m.world, m.projection);
  else if (m.type === 'drawn') vs.drawn = m.seq;
  else {
    vs.frameTimes.push(...m.times);
    if (vs.frameTimes.length > 2000) vs.frameTimes.splice(0, vs.frameTimes.length - 2000);
  }
}

const views: (ViewState | null)[] = [newView(canvas, $('label0'), 0, true, { draw, offscreen, mirrored }), null];
const main = views[0]!;
/** What the main view is asked to show (the controls follow it at once; the view when it arrives). */
let cur: Wish | null = null;
/** The future on the right of the split view. */
let splitLocal: number | null = null;
/** Follow the build: show its newest step as it comes (until the user moves). */
let follow = false;
/** Where to land when the root build is done: 'last', an early step in two halves, or a link's step. */
let landing: { kind: 'last' } | { kind: 'early' } | { kind: 'step'; step: number; phase: Phase } = { kind: 'last' };
let playing = false;
let lastHalf = 0;
let specQueue: ForkSpec[] = [];
let nextSpec: ForkSpec | null = null;
/** The input of the shown root: a distribution (as built, not as the fields say now), or a file. */
let source: { file: string | null; dist?: string; n?: number; seed?: number; history?: string } = { file: null };
let forkClick: { at: number; local: number | null } | null = null;
// edits of the pending points at the shown step, applied by "Fork here"
const marked = new Set<number>();
const moved = new Map<number, Vector3>();
/** Click-to-drawn times (ms) of far jumps and forks, for the probes. */
const timings = { jumps: [] as number[], forks: [] as number[], apply: [] as number[] };
let jumpAt: { wish: Wish; t: number } | null = null;

exposeProbes({ views, futures, timings, timeline, canvas, cur: () => cur });

function send(r: Request, transfer: Transferable[] = []): void {
  worker.postMessage(r, transfer);
}

const showError = (m: string) => say(errorBox, m);
const lengthOf = (f: Future) => f.length;

// --- versions ---------------------------------------------------------------------------------------

/** Asks view `v` for a version; only the newest wish waits while one is out. */
function want(v: number, w: Wish): void {
  const vs = views[v];
  if (!vs) return;
  vs.wanted = w;
  pump(v);
}

function pump(v: number): void {
  const vs = views[v];
  if (!vs || vs.inFlight || !vs.wanted || same(vs.wanted, vs.shown)) return;
  vs.inFlight = true;
  vs.seq++;
  send({ type: 'show', view: v, local: vs.wanted.local, step: vs.wanted.step, phase: vs.wanted.phase, seq: vs.seq });
}

/** Moves the main view (and the split view, to the same step) to version `step` of `local`. */
function go(local: number, step: number, phase: Phase = 'tent', opts: { user?: boolean } = {}): void {
  const f = futures.get(local);
  if (!f) return;
  if (opts.user) {
    follow = false;
    hint.hidden = true;
  }
  step = Math.max(0, Math.min(step, lengthOf(f) - 1));
  if (step === 0) phase = 'tent';
  const moving = !cur || cur.local !== local || cur.step !== step;
  if (moving && (marked.size || moved.size)) clearEdits();
  const far = cur && cur.local === local && Math.abs(cur.step - step) > 1000;
  cur = { local, step, phase };
  if (far) jumpAt = { wish: cur, t: performance.now() };
  want(0, cur);
  if (views[1] && splitLocal !== null) {
    const g = futures.get(splitLocal) ?? f;
    want(1, { local: g.local, step: Math.min(step, g.length - 1), phase });
  }
  timeline.max = String(lengthOf(f) - 1);
  timeline.value = String(step);
  $('step').textContent = String(step);
  $('last-step').textContent = String(lengthOf(f) - 1);
  ($('fork') as HTMLButtonElement).disabled = !f.done;
  renderFutures();
  writeUrlSoon();
}

function onShown(m: Extract<Reply, { type: 'shown' }>): void {
  const vs = views[m.view];
  if (!vs) return;
  vs.inFlight = false;
  const f = futures.get(m.local);
  if (f) {
    const t0 = performance.now();
    applyPatch(vs, m.patch, draw);
    vs.info = m.info;
    vs.pending = m.pending;
    vs.shown = { local: m.local, step: m.step, phase: m.phase };
    draw({ type: 'step', view: m.view, info: m.info, phase: m.phase });
    if (m.view === 0) {
      document.body.dataset.shown = `${m.local}:${m.step}:${m.phase}`;
      if (jumpAt && same(jumpAt.wish, vs.shown)) {
        timings.jumps.push(performance.now() - jumpAt.t);
        jumpAt = null;
      }
      if (forkClick && forkClick.local === m.local && m.step > f.forkStep) {
        timings.forks.push(performance.now() - forkClick.at);
        forkClick = null;
      }
      if (landing.kind === 'early' && f.done && m.info && m.step <= 40) {
        draw({ type: 'look', view: 0, point: m.info.light });
        landing = { kind: 'last' };
      }
      updatePanels();
      timings.apply.push(performance.now() - t0);
      if (timings.apply.length > 5000) timings.apply.shift();
    }
    label(m.view);
  }
  pump(m.view);
}

/** `dst[3 at[j] + k] = src[3 j + k]`: a patch's triples written to their places. */
function label(v: number): void {
  const vs = views[v];
  if (!vs?.shown) return;
  const f = futures.get(vs.shown.local);
  if (!f) return;
  const name = f.parent === null ? 'root' : `fork @${f.forkStep}`;
  const half = vs.shown.step === 0 ? '' : vs.shown.phase === 'lit' ? ', before (lit)' : ', after (tent)';
  vs.label.textContent = `${v === 0 ? 'main' : 'right'}: #${f.id ?? '…'} ${name} · step ${vs.shown.step}${half}`;
}

/** The chain's counters at `step`: this future's own, or an ancestor's for a shared step. */
function counterAt(f: Future, step: number, which: 'tests' | 'dict'): number | null {
  if (step <= f.forkStep && f.parent !== null) {
    const p = futures.get(f.parent);
    return p ? counterAt(p, step, which) : null;
  }
  const a = f[which];
  const i = step - f.forkStep - 1;
  return a && i >= 0 && i < a.length ? a[i] : step === 0 ? 0 : null;
}

const fmtInt = (x: number) => x.toLocaleString('en-US');

function updatePanels(): void {
  const s = main.shown;
  if (!s) return;
  const f = futures.get(s.local);
  if (!f) return;
  const faces = main.faces;
  $('face-count').textContent = String(faces);
  $('vertex-count').textContent = String(faces / 2 + 2);
  $('pending').textContent = fmtInt(main.pending);
  $('light').textContent = main.info ? `point ${main.info.light}` : '–';
  const t = counterAt(f, s.step, 'tests');
  const d = counterAt(f, s.step, 'dict');
  $('tests').textContent = t === null ? '–' : fmtInt(t);
  $('dict').textContent = d === null ? '–' : fmtInt(d);
  $('build-info').textContent = f.done
    ? `#${f.id}: ${fmtInt(f.length)} versions, ${(f.memoryBytes / 2 ** 20).toFixed(1)} MiB, ${Number.isNaN(f.buildMs) ? 'read from a saved history' : `built in ${(f.buildMs / 1000).toFixed(2)} s on ${f.threads === 2 ? '2 threads' : 'one thread'}`}`
    : `building… ${fmtInt(f.total - f.pending)} of ${fmtInt(f.total)} points considered`;
  $('build-info').title = f.done && f.threads !== undefined
    ? f.threads === 2
      ? 'the threaded WebAssembly build: this worker plans each step while a pool thread writes the persistent store (the same versions as one thread)'
      : `one thread: ${f.oneThreadWhy ?? ''}`
    : '';
  document.body.dataset.threads = f.done && f.threads !== undefined ? String(f.threads) : '';
  $('caption').textContent = caption(s, main.info);
  drawCounters();
}

/** The steps of a future's own counters (made once per future). */
const stepsOf = new WeakMap<Float64Array, Float64Array>();

function drawCounters(): void {
  const c = $<HTMLCanvasElement>('chart');
  const f = main.shown ? futures.get(main.shown.local) : undefined;
  const xs = (a: Float64Array) => {
    let out = stepsOf.get(a);
    if (!out) {
      out = new Float64Array(a.length);
      for (let i = 0; i < a.length; i++) out[i] = f!.forkStep + 1 + i;
      stepsOf.set(a, out);
    }
    return out;
  };
  const series = f?.tests && f.dict ? [
    { values: f.tests, xs: xs(f.tests), colour: '#ff9f43', label: 'plane-side tests' },
    { values: f.dict, xs: xs(f.dict), colour: '#54a0ff', label: 'dictionary operations' },
  ] : [];
  drawChart(c, series, { xLabel: 'step', yLabel: 'so far', marker: main.shown?.step });
}

// --- worker replies -----------------------------------------------------------------------------------

worker.onmessage = (ev: MessageEvent<Reply>) => {
  const m = ev.data;
  switch (m.type) {
    case 'ready':
      $('wasm-status').textContent = 'ready';
      document.body.dataset.wasm = 'ready';
      break;
    case 'started': {
      if (m.parent === null) {
        futures.clear();
        clearEdits();
        forkClick = null;
        showError('');
        source = pendingSource;
      }
      const f: Future = {
        local: m.local,
        id: null,
        parent: m.parent,
        forkStep: m.forkStep,
        summary: m.summary,
        positions: m.positions,
        input: m.input,
        length: m.forkStep + 1,
        done: false,
        pending: 0,
        total: m.positions.length / 3,
        faces: null,
        memoryBytes: 0,
        buildMs: 0,
        tests: null,
        dict: null,
        spec: m.parent === null ? null : nextSpec,
      };
      nextSpec = null;
      futures.set(m.local, f);
      if (forkClick && forkClick.local === null && m.parent !== null) forkClick.local = m.local;
      $<HTMLProgressElement>('progress').hidden = false;
      document.body.dataset.state = 'building';
      if (m.parent === null) follow = true;
      // a fork the user asked for shows its first own step as soon as it is made (the step before
      // is the version on screen already)
      if (forkClick?.local === m.local) renderFutures();
      else go(m.local, m.forkStep);
      break;
    }
    case 'progress': {
      const f = futures.get(m.local);
      if (!f) break;
      f.length = m.length;
      f.pending = m.pending;
      f.total = m.total;
      const prog = $<HTMLProgressElement>('progress');
      prog.max = m.total;
      prog.value = m.total - m.pending;
      if (cur?.local === m.local) {
        timeline.max = String(f.length - 1);
        $('last-step').textContent = String(f.length - 1);
        if (follow) go(m.local, f.length - 1);
      }
      if (forkClick?.local === m.local && f.length > f.forkStep + 1 && cur?.local !== m.local) go(m.local, f.forkStep + 1, 'lit');
      renderFutures();
      break;
    }
    case 'done': {
      const f = futures.get(m.local);
      if (!f) break;
      Object.assign(f, { done: true, id: m.id, length: m.length, faces: m.faces, memoryBytes: m.memoryBytes, buildMs: m.buildMs, threads: m.threads, oneThreadWhy: m.oneThreadWhy, warning: m.warning, tests: m.planeSideTests, dict: m.dictOps });
      $<HTMLProgressElement>('progress').hidden = true;
      if (m.warning) showError(`${m.warning} (the ${m.length} versions that fit stay scrubbable)`);
      if ([...futures.values()].every((g) => g.done)) document.body.dataset.state = 'ready';
      const more = specQueue.length > 0;
      if (cur?.local === m.local && !more) land(f);
      else if (cur?.local === m.local) go(m.local, f.length - 1);
      // the version shown may be the last already (no new 'shown' comes): its panel says done now
      updatePanels();
      follow = false;
      renderFutures();
      if (more) forkWith(specQueue.shift()!);
      break;
    }
    case 'degenerate':
      showError(m.message);
      document.body.dataset.state = 'error';
      $<HTMLProgressElement>('progress').hidden = true;
      break;
    case 'shown':
      onShown(m);
      break;
    case 'file':
      download(m.name, m.text);
      document.body.dataset.exported = m.name;
      break;
    case 'saved':
      download(m.name, m.bytes);
      historyStatus.textContent = m.compact
        ? `saved the root build compactly (${(m.bytes.byteLength / 1048576).toFixed(1)} MB)${m.left > 0 ? `; its ${m.left === 1 ? 'future is' : `${m.left} futures are`} kept only by Save history` : ''}`
        : `saved ${m.futures === 1 ? 'the history' : `${m.futures} futures`} (${(m.bytes.byteLength / 1048576).toFixed(1)} MB)`;
      document.body.dataset.saved = m.name;
      break;
    case 'opened': {
      const root = [...futures.values()].find((g) => g.parent === null);
      historyStatus.textContent = `opened ${m.name}: ${m.futures === 1 ? 'one future' : `${m.futures} futures`}, ${m.versions} versions, ${m.compact ? 'replayed' : 'read'} in ${Math.round(m.ms)} ms`;
      document.body.dataset.opened = m.name;
      const l = openLanding;
      openLanding = { kind: 'last' };
      if (root) go(root.local, l.kind === 'step' ? Math.min(l.step, root.length - 1) : root.length - 1, l.kind === 'step' ? l.phase : 'tent');
      renderFutures();
      break;
    }
    case 'error':
      if (m.during === 'show') {
        const vs = views[m.view ?? 0];
        if (vs) {
          vs.inFlight = false;
          pump(m.view ?? 0);
        }
        break;
      }
      showError(m.message);
      // a refused file: its "reading…" goes (the futures shown stay)
      if (m.during === 'open' || m.during === 'save') historyStatus.textContent = '';
      document.body.dataset.state = 'error';
      $<HTMLProgressElement>('progress').hidden = true;
      specQueue = [];
      break;
  }
};

/** Where a finished build lands: an early step in two halves (a first visit), a link's step, the
 * last version (a build), or a fork's first step. */
function land(f: Future): void {
  const l = landing;
  landing = l.kind === 'early' ? l : { kind: 'last' };
  if (l.kind === 'early' && f.parent === null) {
    go(f.local, Math.min(12, f.length - 1), 'lit');
    hint.hidden = false;
    hint.textContent = matchMedia('(pointer: coarse)').matches
      ? 'Tap ▶ to watch the bulldozer build this hull, ▶| to see each step in two halves.'
      : 'Press ▶ (space) to watch the bulldozer build this hull, → to see each step in two halves.';
  } else if (l.kind === 'step') {
    go(f.local, l.step, l.phase);
  } else if (f.parent === null) {
    go(f.local, f.length - 1);
  } else if (cur && cur.step === f.forkStep && f.length > f.forkStep + 1) {
    go(f.local, f.forkStep + 1, 'lit');
  } else if (cur) {
    go(f.local, cur.step, cur.phase);
  }
}

// --- the futures tree -----------------------------------------------------------------------------------

function renderFutures(): void {
  futuresList.replaceChildren();
  const depth = (f: Future): number => (f.parent === null ? 0 : 1 + depth(futures.get(f.parent) ?? f));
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
    li.style.paddingLeft = `${0.3 + Math.min(depth(f), 8)}rem`;
    const name = f.parent === null ? (source.file ? `root (${source.file})` : 'root') : `fork @${f.forkStep}: ${f.summary}`;
    const end = f.done ? `${f.faces} faces` : 'building';
    const text = document.createElement('span');
    text.textContent = `#${f.id ?? '…'} ${name} — ${f.length - 1} steps, ${end}`;
    li.append(text);
    if (cur?.local === f.local) li.classList.add('current');
    if (splitLocal === f.local && views[1]) li.classList.add('right');
    li.onclick = (e) => {
      if (e.altKey && views[1]) return showRight(f.local);
      go(f.local, cur ? cur.step : 0, cur?.phase ?? 'tent', { user: true });
    };
    const right = document.createElement('button');
    right.textContent = '⇆';
    right.title = 'show on the right of the split view';
    right.className = 'to-right';
    right.dataset.testid = `right-${f.local}`;
    right.onclick = (e) => {
      e.stopPropagation();
      showRight(f.local);
    };
    li.append(right);
    futuresList.append(li);
  }
}

// --- controls -------------------------------------------------------------------------------------------

/** The input a build was asked for, the page's `source` once it has started. */
let pendingSource: typeof source = { file: null };

function readInt(id: string, what: string, lo: number, hi: number): number | null {
  const raw = $<HTMLInputElement>(id).value.trim();
  const v = Number(raw);
  if (raw === '' || !Number.isInteger(v) || v < lo || v > hi) {
    showError(`${what} must be a whole number from ${fmtInt(lo)} to ${fmtInt(hi)} (got "${raw}")`);
    // nothing else changes; a page with nothing built says so
    if (futures.size === 0) document.body.dataset.state = 'error';
    return null;
  }
  return v;
}

function build(): void {
  // checked before anything changes: a refused input leaves the page as it was
  const n = readInt('n', 'n', 4, 2_000_000);
  if (n === null) return;
  const seed = readInt('seed', 'the seed', 0, 2 ** 53);
  if (seed === null) return;
  showError('');
  const dist = $<HTMLSelectElement>('dist').value;
  pendingSource = { file: null, dist, n, seed };
  document.body.dataset.state = 'building';
  send({ type: 'build', dist, n, seed });
}

$('build').onclick = () => {
  landing = { kind: 'last' };
  specQueue = [];
  build();
};

$('fork').onclick = () => {
  if (!cur) return;
  const f = futures.get(cur.local);
  if (!f?.done) return showError('this future is still being built: fork it when it is done');
  const n = readInt('fork-n', 'the number of points to add', 0, 1_000_000);
  if (n === null) return;
  const scale = Number($<HTMLInputElement>('fork-scale').value);
  if (!Number.isFinite(scale) || scale <= 0) return showError('the scale must be a positive number');
  showError('');
  const spec: ForkSpec = { step: cur.step, n, dist: $<HTMLSelectElement>('fork-dist').value, scale, gen: futures.size * 7919 + cur.step };
  if ($<HTMLInputElement>('fork-reseed').checked) spec.reseed = futures.size * 104729 + cur.step;
  if (marked.size) spec.rm = [...marked].sort((a, b) => a - b);
  if (moved.size) spec.mv = [...moved].map(([i, p]) => [i, p.x, p.y, p.z]);
  forkClick = { at: performance.now(), local: null };
  forkWith(spec, cur.local);
  clearEdits();
};

/** Forks `local` (the shown future by default) with a spec. */
function forkWith(spec: ForkSpec, local = cur?.local): void {
  if (local === undefined) return;
  const edit: Edit = {};
  if (spec.n > 0) edit.addPoints = randomPoints(spec.dist, spec.n, spec.gen, spec.scale, source.file ? (futures.get(local)?.positions ?? null) : null);
  if (spec.reseed !== undefined) edit.reseed = spec.reseed;
  if (spec.rm) edit.removePoints = spec.rm;
  if (spec.mv) edit.movePoints = { indices: spec.mv.map((m) => m[0]), positions: Float64Array.from(spec.mv.flatMap((m) => m.slice(1))) };
  nextSpec = spec;
  send({ type: 'fork', local, step: spec.step, edit });
}

/** Points for a fork's edit (a simple seeded generator), the shape of a distribution around the points' middle. */
timeline.oninput = () => cur && go(cur.local, Number(timeline.value), 'tent', { user: true });
$('back').onclick = () => halfStep(-1);
$('fwd').onclick = () => halfStep(1);
$('play').onclick = () => togglePlay();

/** Half a step: from after step k to before step k+1 and on (back: the other way). */
function halfStep(dir: 1 | -1): void {
  if (!cur) return;
  const f = futures.get(cur.local);
  if (!f) return;
  const last = f.length - 1;
  const { step, phase } = cur;
  if (dir > 0) {
    if (phase === 'lit') go(cur.local, step, 'tent', { user: true });
    else if (step < last) go(cur.local, step + 1, 'lit', { user: true });
  } else if (phase === 'tent' && step > 0) {
    go(cur.local, step, 'lit', { user: true });
  } else if (step > 0) {
    go(cur.local, step - 1, 'tent', { user: true });
  }
}

function togglePlay(): void {
  playing = !playing;
  $('play').textContent = playing ? '❚❚' : '▶';
  $('play').setAttribute('aria-label', playing ? 'pause' : 'play');
  hint.hidden = true;
  follow = false;
  if (playing && cur) {
    const f = futures.get(cur.local);
    if (f?.done && cur.step >= f.length - 1) go(cur.local, 0);
    requestAnimationFrame(tick);
  }
}

function tick(t: number): void {
  if (!playing || !cur) return;
  const f = futures.get(cur.local);
  if (!f) return;
  const speed = Number($<HTMLSelectElement>('speed').value);
  const last = f.length - 1;
  // a frame whose version has not arrived yet skips: the next asks further on
  if (!main.inFlight) {
    if (speed === 0) {
      if (t - lastHalf > 450) {
        lastHalf = t;
        if (cur.phase === 'lit') go(cur.local, cur.step, 'tent');
        else if (cur.step < last) go(cur.local, cur.step + 1, 'lit');
      }
    } else if (cur.step < last) {
      go(cur.local, Math.min(cur.step + speed, last));
    }
  }
  if (f.done && cur.step >= last && (speed !== 0 || cur.phase === 'tent')) togglePlay();
  else requestAnimationFrame(tick);
}

window.addEventListener('keydown', (e) => {
  const t = e.target as HTMLElement;
  if ((t.tagName === 'INPUT' && (t as HTMLInputElement).type !== 'range') || t.tagName === 'SELECT' || t.tagName === 'TEXTAREA') return;
  if (e.key === ' ') {
    e.preventDefault();
    togglePlay();
  } else if (e.key === 'ArrowLeft' || e.key === 'ArrowRight') {
    e.preventDefault();
    if (e.shiftKey && cur) go(cur.local, cur.step + (e.key === 'ArrowLeft' ? -10 : 10), 'tent', { user: true });
    else halfStep(e.key === 'ArrowLeft' ? -1 : 1);
  } else if ((e.key === 'Home' || e.key === 'End') && cur) {
    e.preventDefault();
    go(cur.local, e.key === 'Home' ? 0 : Infinity, 'tent', { user: true });
  }
});

/** Where an opened history lands: its root's last version, or a link's step. */
let openLanding: { kind: 'last' } | { kind: 'step'; step: number; phase: Phase } = { kind: 'last' };
const historyStatus = $('history-status');

/** A history file's bytes to the worker: its futures replace the ones shown (a refused file leaves them). */
function openHistory(bytes: ArrayBuffer, name: string, from: typeof source): void {
  showError('');
  specQueue = [];
  landing = { kind: 'last' };
  pendingSource = from;
  historyStatus.textContent = `reading ${name}…`;
  send({ type: 'open', bytes, name }, [bytes]);
}

$('save-history').onclick = () => {
  historyStatus.textContent = 'saving…';
  send({ type: 'save' });
};
$('save-compact').onclick = () => {
  historyStatus.textContent = 'saving compactly (the build\'s tests run once more)…';
  send({ type: 'save', compact: true });
};

async function loadFile(file: File): Promise<void> {
  let text: string;
  try {
    if (isHistoryFile(await file.slice(0, 8).arrayBuffer())) return openHistory(await file.arrayBuffer(), file.name, { file: null });
    text = await file.text();
  } catch (e) {
    return showError(`${file.name}: could not be read (${e instanceof Error ? e.message : String(e)})`);
  }
  showError('');
  landing = { kind: 'last' };
  specQueue = [];
  const seed = Number($<HTMLInputElement>('seed').value);
  pendingSource = { file: file.name, seed: Number.isInteger(seed) && seed >= 0 ? seed : 1 };
  document.body.dataset.state = 'building';
  send({ type: 'build', dist: 'file', n: 0, seed: pendingSource.seed!, text, name: file.name });
}

$<HTMLInputElement>('file-input').onchange = (e) => {
  const f = (e.target as HTMLInputElement).files?.[0];
  if (f) void loadFile(f);
  (e.target as HTMLInputElement).value = '';
};
const views0 = $('views');
views0.addEventListener('dragover', (e) => e.preventDefault());
views0.addEventListener('drop', (e) => {
  e.preventDefault();
  const f = e.dataTransfer?.files[0];
  if (f) void loadFile(f);
});

const exportAs = (format: HullFormatName) => {
  if (!cur) return;
  send({ type: 'export', local: cur.local, step: cur.step, format });
};
$('export-obj').onclick = () => exportAs('obj');
$('export-ply').onclick = () => exportAs('ply');
$('export-stl').onclick = () => exportAs('stl');

// --- editing pending points with the pointer ---------------------------------------------------------
// click: mark / unmark a pending point for deletion; shift-drag: mark every pending point in a box
// (on the side facing you); alt-drag a pending point: move it. "Fork here" applies the edits.

function sendEdits(): void {
  const m = Float32Array.from([...marked].flatMap((i) => main.picker.point(i).toArray()));
  const v = Float32Array.from([...moved.values()].flatMap((p) => p.toArray()));
  draw({ type: 'edits', view: 0, marked: m, moved: v }, [m.buffer, v.buffer]);
}

function clearEdits(): void {
  marked.clear();
  moved.clear();
  sendEdits();
  $('edits').textContent = 'none';
}

function showEdits(): void {
  sendEdits();
  $('edits').textContent = marked.size || moved.size ? `${marked.size} to delete, ${moved.size} moved` : 'none';
}

const isPending = (i: number) => same(main.shown, cur) && main.states[i] === 0;
const box = $('select-box');
let drag: { x: number; y: number; mode: 'click' | 'box' | 'move'; index: number | null; moved: boolean } | null = null;

canvas.addEventListener('pointerdown', (e) => {
  hint.hidden = true;
  const r = canvas.getBoundingClientRect();
  const [x, y] = [e.clientX - r.left, e.clientY - r.top];
  if (e.shiftKey) {
    drag = { x, y, mode: 'box', index: null, moved: false };
    draw({ type: 'controls', view: 0, enabled: false });
  } else if (e.altKey) {
    const i = main.picker.pick(x, y, isPending);
    if (i !== null) {
      drag = { x, y, mode: 'move', index: i, moved: false };
      draw({ type: 'controls', view: 0, enabled: false });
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
    moved.set(drag.index, main.picker.dragTo(x, y, moved.get(drag.index) ?? main.picker.point(drag.index)));
    showEdits();
  }
});
canvas.addEventListener('pointerup', (e) => {
  if (!drag) return;
  const r = canvas.getBoundingClientRect();
  const [x, y] = [e.clientX - r.left, e.clientY - r.top];
  if (drag.mode === 'box') {
    for (const i of main.picker.inRect(drag.x, drag.y, x, y, isPending)) marked.add(i);
    box.style.display = 'none';
  } else if (drag.mode === 'click' && !drag.moved) {
    const i = main.picker.pick(x, y, isPending);
    if (i !== null) {
      if (marked.has(i)) marked.delete(i);
      else marked.add(i);
    }
  }
  showEdits();
  drag = null;
  draw({ type: 'controls', view: 0, enabled: true });
});
$('clear-edits').onclick = () => clearEdits();

// --- the split view: a second future side by side, its camera following the first ---------------------

function setSplit(on: boolean): void {
  $<HTMLInputElement>('split').checked = on;
  document.body.classList.toggle('split', on);
  if (on && !views[1]) {
    // a canvas hands its drawing to a worker once: a fresh one each time the split opens
    const old = $<HTMLCanvasElement>('view2');
    const c2 = document.createElement('canvas');
    c2.id = 'view2';
    c2.dataset.testid = 'view2';
    old.replaceWith(c2);
    views[1] = newView(c2, $('label1'), 1, false, { draw, offscreen, mirrored });
    draw({ type: 'follow', on: true });
    if (cur) {
      const other = [...futures.values()].find((f) => f.local !== cur!.local) ?? futures.get(cur.local)!;
      splitLocal ??= other.local;
      if (!futures.has(splitLocal)) splitLocal = other.local;
      go(cur.local, cur.step, cur.phase);
    }
  } else if (!on && views[1]) {
    draw({ type: 'follow', on: false });
    draw({ type: 'dispose', view: 1 });
    views[1].observer.disconnect();
    views[1] = null;
    send({ type: 'forget', view: 1 });
    $('label1').textContent = '';
  }
  renderFutures();
}

function showRight(local: number): void {
  splitLocal = local;
  if (!views[1]) setSplit(true);
  else if (cur) go(cur.local, cur.step, cur.phase);
  renderFutures();
}

$<HTMLInputElement>('split').onchange = (e) => setSplit((e.target as HTMLInputElement).checked);

// --- the URL ----------------------------------------------------------------------------------------

let urlTimer = 0;
function writeUrlSoon(): void {
  clearTimeout(urlTimer);
  urlTimer = window.setTimeout(writeUrl, 150);
}

/** Points of a file small enough to travel in a link (in its #fragment, exactly). */
const LINK_POINTS = 1000;

function writeUrl(): void {
  if (!cur) return;
  const f = futures.get(cur.local);
  if (!f) return;
  const chain: Future[] = [];
  for (let g: Future | undefined = f; g && g.parent !== null; g = futures.get(g.parent)) chain.unshift(g);
  const root = [...futures.values()].find((g) => g.parent === null);
  const specs = chain.map((g) => g.spec);
  const forks = specs.length && specs.every((x) => x !== null) ? JSON.stringify(specs) : undefined;
  const common = { step: cur.step, half: cur.phase === 'lit' ? 'lit' : undefined, forks: forks && forks.length < 8000 ? forks : undefined };
  if (source.history) {
    writeParams({ history: source.history, step: cur.step, half: common.half });
  } else if (source.file) {
    const small = root?.input && root.input.length / 3 <= LINK_POINTS;
    const hash = small ? `pts=${toBase64(new Uint8Array(root!.input!.buffer, root!.input!.byteOffset, root!.input!.byteLength))}` : '';
    writeParams({ file: source.file, seed: source.seed, ...common }, hash);
  } else {
    writeParams({ dist: source.dist, n: source.n, seed: source.seed, ...common });
  }
}

function readUrl(): void {
  const p = new URLSearchParams(location.search);
  const step = Number(p.get('step') ?? NaN);
  const phase: Phase = p.get('half') === 'lit' ? 'lit' : 'tent';
  if (p.has('forks')) {
    try {
      specQueue = JSON.parse(p.get('forks')!) as ForkSpec[];
    } catch {
      showError("the link's forks are not readable; showing the root future");
    }
  }
  if (Number.isInteger(step)) landing = { kind: 'step', step, phase };
  if (p.has('seed')) $<HTMLInputElement>('seed').value = p.get('seed')!;
  if (p.has('history')) {
    // a served history file: every version read, nothing rebuilt
    const url = p.get('history')!;
    openLanding = landing.kind === 'step' ? landing : { kind: 'last' };
    document.body.dataset.state = 'building';
    historyStatus.textContent = `fetching ${url}…`;
    fetch(url)
      .then((r) => (r.ok ? r.arrayBuffer() : Promise.reject(new Error(`HTTP ${r.status} ${r.statusText}`))))
      .then((b) => {
        if (!isHistoryFile(b)) throw new Error('not a ptri history file (a .ptrih saved by this page or ptri hull --save)');
        const keep = openLanding;
        openHistory(b, url, { file: null, history: url });
        openLanding = keep;
      })
      .catch((e: unknown) => {
        historyStatus.textContent = '';
        showError(`the link's history ${url} could not be opened: ${words(e)}`);
        document.body.dataset.state = 'error';
      });
    return;
  }
  if (p.has('file')) {
    const name = p.get('file')!;
    const m = /(?:^|&)pts=([A-Za-z0-9_-]+)/.exec(location.hash.slice(1));
    if (!m) {
      landing = { kind: 'last' };
      specQueue = [];
      say(errorBox, `This link was made from the file ${name}, which a link carries only up to ${LINK_POINTS} points: open the file (above) to see it.`, 'notice');
      document.body.dataset.state = 'idle';
      return;
    }
    const bytes = fromBase64(m[1]);
    const pts = new Float64Array(bytes.buffer, 0, Math.floor(bytes.length / 8));
    pendingSource = { file: name, seed: Number(p.get('seed')) || 1 };
    document.body.dataset.state = 'building';
    send({ type: 'build', dist: 'file', n: pts.length / 3, seed: pendingSource.seed!, points: pts, name });
    return;
  }
  if (p.has('n')) {
    const dist = p.get('dist');
    if (dist) $<HTMLSelectElement>('dist').value = dist;
    $<HTMLInputElement>('n').value = p.get('n')!;
    build();
    return;
  }
  // a first visit: a small build, landing on an early step shown in two halves
  landing = { kind: 'early' };
  build();
}

// on a phone the explanation starts folded (the caption under the view explains each step)
if (matchMedia('(max-width: 760px)').matches) $<HTMLDetailsElement>('about').open = false;
document.body.dataset.state = 'idle';
readUrl();

// The hull page's worker: it builds and forks (a time slice at a time, so that requests get in),
// keeps every history, and answers each view's "show step k" with the patch from the version that
// view shows (the library's HullView: what differs, read off the persistent record). Colours of the
// points are made here, so the page only copies bytes.
import { History, HullView, exportHull, loadHistories, parsePoints, points, saveHistories, startHull, type Construction, type DistributionName, type Threads } from '../js/index.js';
import type { Patch, Phase, Reply, Request, StepView } from './protocol';
import { loadWithPool, post as send, serve, words } from './serve';
import { historyVariant } from './ui';

interface Entry {
  local: number;
  history: History | null;
  build: Construction | null;
  /** A newer build replaced this one while it ran: stop and free it. */
  dropped: boolean;
  /** Built on two threads (its store written on a pool thread). */
  threaded?: boolean;
}

const futures = new Map<number, Entry>();
const views: (HullView | null)[] = [null, null];
/** Each view's point states (what it shows), to count the pending points as patches come. */
const shownStates: (Uint8Array | null)[] = [null, null];
const shownPending = [0, 0];
let nextLocal = 1;
let generation = 0;

const post = (r: Reply, transfer: Transferable[] = []) => send(r, transfer);

// the threaded build where the page is isolated (said with each build), else the single-threaded one
const load = loadWithPool;
let threads: Threads = { threads: 0, threaded: false, reason: 'not loaded yet' };
const message = words;

// a yield that lets queued messages in without the clamp of nested timers
const channel = new MessageChannel();
const waiting: (() => void)[] = [];
channel.port1.onmessage = () => waiting.shift()?.();
const yieldToMessages = () =>
  new Promise<void>((r) => {
    waiting.push(r);
    channel.port2.postMessage(0);
  });

// pending points tinted by the face they wait on: 64 hues
const palette = new Uint8Array(64 * 3);
for (let i = 0; i < 64; i++) {
  const h = i / 64;
  const s = 0.72;
  const l = 0.6;
  const f = (n: number) => {
    const k = (n + h * 12) % 12;
    return Math.round(255 * (l - s * Math.min(l, 1 - l) * Math.max(-1, Math.min(k - 3, 9 - k, 1))));
  };
  palette.set([f(0), f(8), f(4)], 3 * i);
}
const STATE_RGB = [
  [0, 0, 0],
  [255, 255, 255], // on the hull
  [70, 74, 86], // discarded: inside
  [34, 34, 38], // removed by a fork's edit
];

function colours(states: Uint8Array, keys: Uint32Array): Uint8Array {
  const out = new Uint8Array(3 * states.length);
  for (let i = 0; i < states.length; i++) {
    const s = states[i];
    if (s === 0) {
      const k = 3 * ((keys[i] >>> 3) % 64);
      out[3 * i] = palette[k];
      out[3 * i + 1] = palette[k + 1];
      out[3 * i + 2] = palette[k + 2];
    } else {
      const c = STATE_RGB[s] ?? STATE_RGB[3];
      out[3 * i] = c[0];
      out[3 * i + 1] = c[1];
      out[3 * i + 2] = c[2];
    }
  }
  return out;
}

/** What a step of `src` did, as the page draws and captions it. */
function stepView(src: History | Construction, step: number): StepView | null {
  if (step <= 0) return null;
  const i = src.stepInfo(step);
  return i.light === null || !i.summary ? null : (i as StepView);
}

/** Plain words for a lower-dimensional input. */
function degenerate(h: History, n: number): string {
  const corners = h.degenerateVertices.length;
  switch (h.dimension) {
    case 2:
      return `these ${n} points are coplanar: their hull is a flat polygon with ${corners} corners, not a solid (a 3D hull needs 4 points off one plane)`;
    case 1:
      return `these ${n} points are collinear: their hull is a segment, not a solid (a 3D hull needs 4 points off one plane)`;
    case 0:
      return n === 1 ? 'a single point has no hull to build (a 3D hull needs 4 points off one plane)' : `these ${n} points are all the same point: there is no hull to build`;
    default:
      return 'there are no points to build a hull of';
  }
}

/** Runs a construction to the end a time slice at a time, posting progress; keeps its history. */
async function run(e: Entry, c: Construction, parent: number | null): Promise<void> {
  const pts = c.points;
  const total = pts.length / 3;
  post(
    { type: 'started', local: e.local, parent, forkStep: c.parent?.step ?? 0, summary: c.editSummary, positions: Float32Array.from(pts), input: parent === null ? pts : null },
    parent === null ? [pts.buffer] : [],
  );
  const t0 = performance.now();
  let chunk = 64;
  let lastPost = 0;
  let warning: string | undefined;
  while (!c.done && !e.dropped) {
    const slice = performance.now();
    try {
      while (!c.done && performance.now() - slice < 12) {
        const a = performance.now();
        const taken = c.advance(chunk);
        const ms = performance.now() - a;
        // about 2 ms a call: the slice ends on time however long a step takes
        chunk = Math.max(1, Math.min(65536, Math.round(ms > 0 ? (chunk * 2) / ms : chunk * 2)));
        if (taken === 0) break;
      }
    } catch (err) {
      // the memory budget: keep the steps that fit, scrubbable, and say why it stopped
      if (!(err instanceof RangeError)) throw err;
      warning = message(err);
      break;
    }
    const now = performance.now();
    if (now - lastPost > 80 || c.done) {
      post({ type: 'progress', local: e.local, length: c.length, pending: c.pendingCount, total });
      lastPost = now;
    }
    await yieldToMessages();
  }
  if (e.dropped) {
    c.free();
    return;
  }
  const buildMs = performance.now() - t0;
  const h = warning === undefined ? c.finish() : c.finishHere();
  e.history = h;
  e.build = null;
  finished(e, h, buildMs, warning);
}

/** A future's history is done (built, or read from a file): its figures for the page. */
function finished(e: Entry, h: History, buildMs: number, warning?: string): void {
  const counters = h.stepCounters;
  post(
    {
      type: 'done',
      local: e.local,
      id: h.id,
      length: h.length,
      faces: h.stepInfo(h.length - 1).faceCount,
      stats: { ...h.stats },
      memoryBytes: h.memoryBytes,
      buildMs,
      threads: threads.threaded && e.threaded ? 2 : 1,
      oneThreadWhy: Number.isNaN(buildMs)
        ? 'read from a saved history: nothing built'
        : threads.threaded
          ? ''
          : threads.reason,
      planeSideTests: counters.planeSideTests,
      dictOps: counters.dictOps,
      warning,
    },
    [counters.planeSideTests.buffer, counters.dictOps.buffer],
  );
}

function dropAll(): void {
  for (const e of futures.values()) {
    e.dropped = true;
    e.history?.free();
  }
  futures.clear();
  for (let v = 0; v < views.length; v++) {
    views[v]?.reset();
    shownStates[v] = null;
  }
}

async function build(m: Extract<Request, { type: 'build' }>): Promise<void> {
  // everything is checked before the old futures go: a refused input leaves them as they were
  const named = <T>(f: () => T): T => {
    try {
      return f();
    } catch (e) {
      throw new Error(m.name ? `${m.name}: ${message(e)}` : message(e));
    }
  };
  const pts = named(() => (m.text !== undefined ? parsePoints(m.text) : (m.points ?? points(m.dist as DistributionName, m.n, m.seed))));
  if (m.text !== undefined && pts.length === 0) throw new Error(`${m.name ?? 'the file'}: no points in it (qhull/rbox files, or one "x y z" per line)`);
  const c = named(() => startHull(pts, { seed: m.seed, history: 'full', threads: threads.threaded ? 2 : 1 }));
  if (c.done) {
    // a lower-dimensional input (a polytope's construction is never done before its first step)
    const h = c.finish();
    const text = degenerate(h, pts.length / 3);
    h.free();
    post({ type: 'degenerate', message: m.name ? `${m.name}: ${text}` : text, name: m.name });
    return;
  }
  dropAll();
  generation++;
  const e: Entry = { local: nextLocal++, history: null, build: c, dropped: false, threaded: threads.threaded };
  futures.set(e.local, e);
  await run(e, c, null);
}

async function fork(m: Extract<Request, { type: 'fork' }>): Promise<void> {
  const parent = futures.get(m.local);
  if (!parent?.history) throw new Error('this future is still being built: fork it when it is done');
  const gen = generation;
  const c = parent.history.forkStart(m.step, m.edit, { threads: threads.threaded ? 2 : 1 });
  if (gen !== generation) {
    c.free();
    return;
  }
  const e: Entry = { local: nextLocal++, history: null, build: c, dropped: false, threaded: threads.threaded };
  futures.set(e.local, e);
  await run(e, c, m.local);
}

function show(m: Extract<Request, { type: 'show' }>): void {
  const e = futures.get(m.local);
  const src = e?.history ?? e?.build;
  if (!src) throw new Error('that future is gone (a new build replaced it)');
  const view = (views[m.view] ??= new HullView());
  const last = src.length - 1;
  const step = Math.min(m.step, last);
  const phase: Phase = step === 0 ? 'tent' : m.phase;
  const p = view.show(src, phase === 'lit' ? step - 1 : step);
  // the view's point states, for the count of pending points
  let states = shownStates[m.view];
  if (p.pointsFull) {
    states = Uint8Array.from(p.states);
    let n = 0;
    for (const s of states) if (s === 0) n++;
    shownPending[m.view] = n;
    shownStates[m.view] = states;
  } else if (states) {
    if (p.edited && p.points && p.points.length / 3 > states.length) {
      // an edit's new points: their states follow in the patch
      const grown = new Uint8Array(p.points.length / 3).fill(3);
      grown.set(states);
      states = shownStates[m.view] = grown;
    }
    for (let j = 0; j < p.indices.length; j++) {
      const i = p.indices[j];
      if (states[i] === 0) shownPending[m.view]--;
      if (p.states[j] === 0) shownPending[m.view]++;
      states[i] = p.states[j];
    }
  }
  const patch: Patch = {
    faceCount: p.faceCount,
    full: p.full,
    faces: p.faces,
    slots: p.slots,
    pointsFull: p.pointsFull,
    indices: p.indices,
    states: p.states,
    colors: colours(p.states, p.keys),
    newPoints: p.newPoints,
    edited: p.edited,
    positions: p.points ? Float32Array.from(p.points) : null,
  };
  const info = stepView(src, step);
  const transfer: Transferable[] = [patch.faces.buffer, patch.slots.buffer, patch.indices.buffer, patch.states.buffer, patch.colors.buffer];
  if (patch.positions) transfer.push(patch.positions.buffer);
  if (info) transfer.push(info.removed.buffer, info.added.buffer, info.horizon.buffer);
  post({ type: 'shown', view: m.view, seq: m.seq, local: m.local, step, phase, patch, info, pending: shownPending[m.view] }, transfer);
}

function save(compact: boolean): void {
  const held = [...futures.values()].filter((e) => e.history).map((e) => e.history!);
  if (held.length === 0 || held.length < futures.size) throw new Error('a future is still being built: save when every future is done');
  const root = held[0];
  if (compact) {
    // the root build alone: its input, options and one bit per plane-side test (its futures are
    // kept only by the full file)
    const bytes = root.saveCompact() as Uint8Array<ArrayBuffer>;
    post({ type: 'saved', name: `hull-${root.points.length / 3}-points-compact.ptrih`, bytes, futures: 1, compact: true, left: held.length - 1 }, [bytes.buffer]);
    return;
  }
  const bytes = saveHistories(held) as Uint8Array<ArrayBuffer>;
  post({ type: 'saved', name: `hull-${root.points.length / 3}-points-${held.length}-futures.ptrih`, bytes, futures: held.length, compact: false, left: 0 }, [bytes.buffer]);
}

function open(m: Extract<Request, { type: 'open' }>): void {
  const t0 = performance.now();
  // the header's variant word: 1 is the compact file (replayed), 0 the store itself (read)
  const compact = historyVariant(m.bytes) === 1;
  // read (and checked) before the old futures go: a refused file leaves them as they were
  let loaded: History[];
  try {
    loaded = loadHistories(new Uint8Array(m.bytes));
  } catch (e) {
    throw new Error(`${m.name}: ${message(e)}`);
  }
  const ms = performance.now() - t0;
  dropAll();
  generation++;
  // the file's first future is the root; a future whose parent is not in the file is its own
  // root only if it comes first (the page shows one tree)
  const byId = new Map<number, number>();
  let versions = 0;
  let kept = 0;
  for (const h of loaded) {
    const parent = h.parent ? byId.get(h.parent.id) : undefined;
    if (kept > 0 && parent === undefined) {
      h.free();
      continue;
    }
    const e: Entry = { local: nextLocal++, history: h, build: null, dropped: false };
    futures.set(e.local, e);
    byId.set(h.id, e.local);
    const pts = h.points;
    const root = parent === undefined;
    post(
      {
        type: 'started',
        local: e.local,
        parent: parent ?? null,
        forkStep: root ? 0 : h.parent!.step,
        summary: h.editSummary,
        positions: Float32Array.from(pts),
        input: root ? pts : null,
      },
      root ? [pts.buffer] : [],
    );
    // no build here (and a WASM build's own clock reads 0): the page says it was read
    finished(e, h, Number.NaN);
    versions += h.length;
    kept++;
  }
  post({ type: 'opened', name: m.name, futures: kept, versions, ms, seed: loaded[0]?.seed ?? 1, compact });
}

function exportVersion(m: Extract<Request, { type: 'export' }>): void {
  const e = futures.get(m.local);
  if (!e?.history) throw new Error('this future is still being built: export it when it is done');
  const h = e.history;
  const s = h.snapshot(Math.min(m.step, h.length - 1));
  const text = exportHull(h.points, s.indices, m.format);
  post({ type: 'file', name: `hull-${h.id}-step-${s.stepNumber}.${m.format}`, text });
}

async function handle(m: Request): Promise<void> {
  threads = await load();
  switch (m.type) {
    case 'build':
      return build(m);
    case 'fork':
      return fork(m);
    case 'show':
      return show(m);
    case 'export':
      return exportVersion(m);
    case 'save':
      return save(m.compact === true);
    case 'open':
      return open(m);
    case 'forget':
      views[m.view]?.reset();
      shownStates[m.view] = null;
      return;
  }
}

serve<Request>(handle, (m, message) => ({
  type: 'error',
  message,
  during: m.type === 'forget' ? 'show' : m.type,
  ...(m.type === 'show' ? { view: m.view, seq: m.seq } : {}),
}), load);

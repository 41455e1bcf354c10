// The explorer's view helpers: a patch applied to a view, the caption of a half step, the probes
// the browser tests read.
import type { Patch, StepView } from './protocol';
import type { RenderRequest } from './render';
import type { Future, ViewState, Wish } from './explorer-types';
import { $ } from './ui';
import { Picker } from './picker';
import { forwardEvents } from './offscreen';

/** Whether two wishes are the same half step of the same future. */
export const same = (a: Wish | null, b: Wish | null) => !!a && !!b && a.local === b.local && a.step === b.step && a.phase === b.phase;

function scatter3(dst: Uint32Array | Uint8Array, at: Uint32Array, src: Uint32Array | Uint8Array): void {
  for (let j = 0; j < at.length; j++) dst.set(src.subarray(3 * j, 3 * j + 3), 3 * at[j]);
}

/** Applies the worker's patch to a view: its points, states and (for the tests) its mirror, then hands it to the drawing. */
export function applyPatch(vs: ViewState, p: Patch, draw: (m: RenderRequest, transfer?: Transferable[]) => void): void {
  if ((p.newPoints || p.edited) && p.positions) {
    // the shown version's points (a fork's versions before its own steps are its parent's); an
    // edited set (a fork's) keeps what is shown, grown, for the patch to move on
    vs.picker.setPoints(p.positions);
    const copy = p.positions.slice();
    draw({ type: 'points', view: vs.index, positions: copy, edited: !p.newPoints }, [copy.buffer]);
    const n = p.positions.length / 3;
    if (p.newPoints) {
      if (vs.mirror) vs.mirror = { faces: new Uint32Array(3 * Math.max(2 * n - 4, 4)), colours: new Uint8Array(3 * n) };
    } else {
      if (vs.states.length < n) {
        const grown = new Uint8Array(n).fill(3);
        grown.set(vs.states);
        vs.states = grown;
      }
      if (vs.mirror && vs.mirror.colours.length < 3 * n) {
        const c = new Uint8Array(3 * n).fill(140);
        c.set(vs.mirror.colours);
        vs.mirror.colours = c;
      }
    }
  }
  if (p.pointsFull) vs.states = p.states.slice();
  else for (let j = 0; j < p.indices.length; j++) vs.states[p.indices[j]] = p.states[j];
  vs.faces = p.faceCount;
  const m = vs.mirror;
  if (m) {
    // what the view draws, for the tests: the same patch applied to a copy
    if (m.faces.length < 3 * p.faceCount) {
      const grown = new Uint32Array(3 * p.faceCount);
      grown.set(m.faces);
      m.faces = grown;
    }
    if (p.full) m.faces.set(p.faces);
    else scatter3(m.faces, p.slots, p.faces);
    if (p.pointsFull) m.colours.set(p.colors);
    else scatter3(m.colours, p.indices, p.colors);
  }
  draw({ type: 'patch', view: vs.index, patch: p, seq: vs.seq }, [p.faces.buffer, p.slots.buffer, p.indices.buffer, p.states.buffer, p.colors.buffer]);
}

/** The words under the view for the shown half step. */
export function caption(s: Wish, info: StepView | null): string {
  if (s.step === 0 || !info) {
    return 'Version 0: the first tetrahedron. Every other point waits on the face its ray from the centre passes through. → shows step 1, in two halves.';
  }
  const m = info.summary;
  const moving = m.reassigned + m.discarded + 1;
  if (s.phase === 'lit') {
    return `Step ${s.step}, before: the light source, point ${info.light} (yellow), sees ${m.lit} face${m.lit === 1 ? '' : 's'} (red), rimmed by a horizon of ${m.horizon} edges (cyan). ${moving} point${moving === 1 ? ' waits' : 's wait'} on the lit faces, the light source among them.`;
  }
  const buried = m.buried ? `, ${m.buried} vertex${m.buried === 1 ? '' : 'es'} buried` : '';
  return `Step ${s.step}, after: the ${m.lit} lit face${m.lit === 1 ? ' is' : 's are'} replaced by a tent of ${m.tent} faces (green) from the horizon to point ${info.light}. ${m.reassigned} point${m.reassigned === 1 ? '' : 's'} moved onto the tent, ${m.discarded} found inside${buried}.`;
}

/** What the view draws, for the browser tests and the probes (`window.ptriView`, `window.ptriScene`). */
export function exposeProbes(o: {
  views: (ViewState | null)[];
  futures: Map<number, Future>;
  timings: { jumps: number[]; forks: number[]; apply: number[] };
  timeline: HTMLInputElement;
  canvas: HTMLCanvasElement;
  cur: () => Wish | null;
}): void {
  const { views, futures, timings, timeline, canvas } = o;
  const main = views[0]!;
(window as unknown as { ptriView: object }).ptriView = {
  faces: () => Array.from(main.mirror?.faces.subarray(0, 3 * main.faces) ?? []),
  drawn: () => 3 * main.faces,
  colours: (v = 0) => Array.from(views[v]?.mirror?.colours ?? []),
  states: (v = 0) => Array.from(views[v]?.states ?? []),
  shown: (v = 0) => views[v]?.shown ?? null,
  /** Whether the drawing has put the newest shown version on screen. */
  onScreen: (v = 0) => !!views[v] && views[v]!.drawn === views[v]!.seq,
  timings,
  /** The views' requests, for a test's failure message. */
  debug: () => ({ state: document.body.dataset.state, cur: o.cur(), views: views.map((vs) => vs && { wanted: vs.wanted, shown: vs.shown, inFlight: vs.inFlight }), futures: [...futures.values()].map((f) => ({ local: f.local, length: f.length, done: f.done })) }),
  /** Nothing being built and every view showing what it was asked for. */
  settled: () => document.body.dataset.state !== 'building' && views.every((vs) => !vs || (!vs.inFlight && (!vs.wanted || same(vs.wanted, vs.shown)))),
  /** What the page shows that does not agree with itself (empty when consistent). */
  check: () => {
    const out: string[] = [];
    const cur = o.cur();
    if (!cur) return out;
    const f = futures.get(cur.local);
    if (!f) return [`the shown future ${cur.local} is unknown`];
    if (timeline.value !== String(cur.step)) out.push(`timeline at ${timeline.value}, step ${cur.step}`);
    if ($('step').textContent !== String(cur.step)) out.push(`step label ${$('step').textContent}, step ${cur.step}`);
    if (timeline.max !== String(f.length - 1)) out.push(`timeline max ${timeline.max}, ${f.length} versions`);
    if (same(main.shown, cur)) {
      if ($('face-count').textContent !== String(main.faces)) out.push(`face count ${$('face-count').textContent}, drawn ${main.faces}`);
      if (main.mirror && main.mirror.faces.length < 3 * main.faces) out.push(`${main.mirror.faces.length / 3} faces held for ${main.faces} drawn`);
      if (main.states.length !== main.picker.positions.length / 3) out.push(`${main.states.length} point states for ${main.picker.positions.length / 3} points`);
    }
    if (!!views[1] !== document.body.classList.contains('split')) out.push('split view state');
    if (views[1] && $('view2').clientWidth === 0) out.push('split on, right view 0 px wide');
    const r = canvas.getBoundingClientRect();
    if (r.width < 50 || r.height < 50) out.push(`main view ${r.width}x${r.height}`);
    return out;
  },
};
// for the frame probe and the tests: the main view's camera, points and frame times
(window as unknown as { ptriScene: object }).ptriScene = {
  get camera() {
    return main.picker.camera;
  },
  get positions() {
    return main.picker.positions;
  },
  get frameTimes() {
    return main.frameTimes;
  },
  set frameTimes(t: number[]) {
    main.frameTimes = t;
  },
};
}

/** A view on `canvas`: its drawing set up (in the render worker or here), sized as the page lays it out. */
export function newView(
  c: HTMLCanvasElement,
  label: HTMLElement,
  index: number,
  controls: boolean,
  how: { draw: (m: RenderRequest, transfer?: Transferable[]) => void; offscreen: boolean; mirrored: boolean },
): ViewState {
  const { draw, offscreen, mirrored } = how;
  const picker = new Picker();
  const r = c.getBoundingClientRect();
  const dpr = window.devicePixelRatio || 1;
  const target = offscreen ? c.transferControlToOffscreen() : c;
  // `?probe`: "drawn" waits for the frame's pixels (scripts/frame-probe.mjs)
  const sync = new URLSearchParams(location.search).has('probe');
  draw({ type: 'init', view: index, canvas: target, width: r.width, height: r.height, dpr, controls, sync }, offscreen ? [target as OffscreenCanvas] : []);
  const observer = new ResizeObserver(() => {
    const b = c.getBoundingClientRect();
    picker.width = b.width;
    picker.height = b.height;
    draw({ type: 'resize', view: index, width: b.width, height: b.height, dpr: window.devicePixelRatio || 1, left: b.left, top: b.top });
  });
  observer.observe(c);
  picker.width = r.width;
  picker.height = r.height;
  // the camera controls read these; they come to the worker as messages (an edit of points with
  // shift or alt is the page's own)
  if (offscreen && controls) forwardEvents(c, (event) => draw({ type: 'event', view: index, event }), (e) => e.shiftKey || e.altKey);
  return {
    index,
    canvas: c,
    picker,
    observer,
    faces: 0,
    mirror: mirrored ? { faces: new Uint32Array(0), colours: new Uint8Array(0) } : null,
    frameTimes: [],
    drawn: 0,
    label,
    shown: null,
    wanted: null,
    inFlight: false,
    seq: 0,
    states: new Uint8Array(0),
    info: null,
    pending: 0,
  };
}


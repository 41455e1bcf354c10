// The hull page's drawing, where it runs: in a worker of its own when the browser can hand it the
// canvases (OffscreenCanvas), so that however long a frame takes the GPU (software GL draws a
// million triangles in about a second) the page never waits for it; else in the page. The page
// sends what to draw and the pointer events the camera controls read; it gets back each view's
// camera, for picking points.
import { ElementProxy } from './offscreen';
import { HullScene } from './scene';
import type { Patch, Phase, StepView } from './protocol';

export type RenderRequest =
  | { type: 'init'; view: number; canvas: OffscreenCanvas | HTMLCanvasElement; width: number; height: number; dpr: number; controls: boolean; sync: boolean }
  | { type: 'resize'; view: number; width: number; height: number; dpr: number; left: number; top: number }
  | { type: 'event'; view: number; event: Record<string, unknown> }
  | { type: 'points'; view: number; positions: Float32Array; edited: boolean }
  | { type: 'patch'; view: number; patch: Patch; seq: number }
  | { type: 'step'; view: number; info: StepView | null; phase: Phase }
  | { type: 'edits'; view: number; marked: Float32Array; moved: Float32Array }
  | { type: 'look'; view: number; point: number | null }
  | { type: 'follow'; on: boolean }
  | { type: 'controls'; view: number; enabled: boolean }
  | { type: 'dispose'; view: number };

export type RenderReply =
  | { type: 'camera'; view: number; world: number[]; projection: number[] }
  /** Intervals between the frames drawn since the last such message (ms). */
  | { type: 'frames'; view: number; times: number[] }
  /** The frame with patch `seq` in it has been drawn. */
  | { type: 'drawn'; view: number; seq: number };

interface Slot {
  scene: HullScene;
  proxy: ElementProxy | null;
  /** The newest patch not drawn yet. */
  undrawn: number | null;
}

/** A drawing host: handles requests, answers with `reply`. */
export function renderHost(reply: (m: RenderReply) => void) {
  const slots: (Slot | null)[] = [null, null];
  let follow = false;
  const link = () => {
    if (slots[0]) slots[0].scene.follower = follow && slots[1] ? slots[1].scene : null;
  };
  return (m: RenderRequest): void => {
    if (m.type === 'follow') {
      follow = m.on;
      return link();
    }
    if (m.type === 'init') {
      // in the page the controls listen to the canvas itself; in the worker, to a proxy fed by messages
      const inPage = typeof HTMLCanvasElement !== 'undefined' && m.canvas instanceof HTMLCanvasElement;
      const proxy = inPage ? null : new ElementProxy();
      const element = (proxy ?? m.canvas) as unknown as HTMLElement;
      const scene = new HullScene(m.canvas, element);
      scene.controls.enabled = m.controls;
      scene.syncFrames = m.sync;
      scene.setSize(m.width, m.height, m.dpr);
      scene.onCamera = (world, projection) => reply({ type: 'camera', view: m.view, world, projection });
      scene.onFrame = () => {
        const s = slots[m.view];
        if (s && s.undrawn !== null) {
          reply({ type: 'drawn', view: m.view, seq: s.undrawn });
          s.undrawn = null;
        }
        // the new frame times, for the probe (the page keeps the last ones)
        if (scene.frameTimes.length) reply({ type: 'frames', view: m.view, times: scene.frameTimes.splice(0) });
      };
      slots[m.view]?.scene.dispose();
      slots[m.view] = { scene, proxy, undrawn: null };
      return link();
    }
    const s = slots[m.view];
    if (!s) return;
    switch (m.type) {
      case 'resize':
        s.proxy?.place(m);
        s.scene.setSize(m.width, m.height, m.dpr);
        break;
      case 'event':
        s.proxy?.deliver(m.event);
        break;
      case 'points':
        s.scene.setPoints(m.positions, m.edited);
        break;
      case 'patch':
        s.scene.applyPatch(m.patch);
        s.undrawn = m.seq;
        break;
      case 'step':
        s.scene.setStep(m.info, m.phase);
        break;
      case 'edits':
        s.scene.showEdits(m.marked, m.moved);
        break;
      case 'look':
        if (m.point === null) s.scene.frame();
        else s.scene.lookAtPoint(m.point);
        break;
      case 'controls':
        s.scene.controls.enabled = m.enabled;
        break;
      case 'dispose':
        s.scene.dispose();
        slots[m.view] = null;
        link();
        break;
    }
  };
}

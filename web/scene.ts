// The three.js scene of one hull view: the hull (flat-shaded; edges while the point set is small),
// the pending points coloured by the face they wait on, and the shown step's light source, lit
// faces, horizon and tent. Buffers are made once per point set and patched in place (HullView's
// patches); a frame is drawn only when something changed. It runs where its canvas is: in the
// render worker (an OffscreenCanvas, so that a slow GPU never holds up the page) or in the page.
// init / animate / render / resize.
import * as THREE from 'three';
import { OrbitControls } from 'three/examples/jsm/controls/OrbitControls.js';
import type { Patch, Phase, StepView } from './protocol';

export const COLOURS = { hull: 0x4f8fd6, lit: 0xff4d4d, tent: 0x44dd66, horizon: 0x33d6ff, light: 0xffd23f, marked: 0xff3b3b, moved: 0xffa02b };
/** Point sets up to this size draw the hull's edges too (three.js rebuilds them per change). */
const EDGES_UP_TO = 30_000;
/** At most about this many pending points are drawn (an even sample of a bigger set). */
export const POINTS_DRAWN = 100_000;

const v3 = new THREE.Vector3();

export class HullScene {
  readonly renderer: THREE.WebGLRenderer;
  readonly scene = new THREE.Scene();
  readonly camera = new THREE.PerspectiveCamera(40, 1, 0.001, 1000);
  readonly controls: OrbitControls;
  /** Another scene whose camera follows this one (the split view). */
  follower: HullScene | null = null;
  /** Intervals between drawn frames (ms), for the frame probe. */
  frameTimes: number[] = [];
  /** Called after a frame whose camera moved: its world matrix and projection, for picking. */
  onCamera: ((world: number[], projection: number[]) => void) | null = null;
  /** Called after each frame drawn. */
  onFrame: (() => void) | null = null;
  /** Wait for each frame to be rasterized before `onFrame` (a one-pixel read): for the frame
   * probe, whose "drawn" then means on screen, not just sent to the GPU. */
  syncFrames = false;
  private geometry = new THREE.BufferGeometry();
  /** The same positions and colours, no index: every point. */
  private cloudGeometry = new THREE.BufferGeometry();
  private readonly hull: THREE.Mesh;
  private readonly edges: THREE.Mesh;
  private readonly cloud: THREE.Points;
  private readonly lit: THREE.Mesh;
  private readonly tent: THREE.Mesh;
  private readonly horizon: THREE.LineSegments;
  private readonly light: THREE.Mesh;
  private readonly marked: THREE.Points;
  private readonly moved: THREE.Points;
  private positions: Float32Array = new Float32Array(0);
  private index = new THREE.BufferAttribute(new Uint32Array(3), 1);
  private colours = new THREE.BufferAttribute(new Uint8Array(3), 3, true);
  /** The points the cloud draws (pending ones; on the hull too for a small set), and where. */
  private drawnPoints = new THREE.BufferAttribute(new Uint32Array(1), 1);
  private pointSlot = new Int32Array(0);
  /** Pending points drawn: one in `sample` of a big set (software GL pays ~0.5 µs a point a frame;
   * the colours of all are kept, the counts say how many there are). */
  private sample = 1;
  private pointCount = 0;
  private count = 0;
  private centre = new THREE.Vector3();
  private radius = 1;
  private dirty = true;
  private last = 0;
  private width = 1;
  private height = 1;
  private dpr = 1;
  private cameraSent = '';

  /** `element` receives the pointer events the controls read (the canvas, or a proxy of it). */
  constructor(canvas: HTMLCanvasElement | OffscreenCanvas, element: HTMLElement) {
    // no multisampling: software GL pays for it on every triangle; small sets render supersampled
    this.renderer = new THREE.WebGLRenderer({ canvas, antialias: false });
    this.scene.background = new THREE.Color(0x15171c);
    this.camera.position.set(2.4, 1.7, 3.0);
    this.controls = new OrbitControls(this.camera, element);
    this.controls.enableDamping = true;
    this.controls.addEventListener('change', () => this.invalidate());
    this.scene.add(new THREE.HemisphereLight(0xffffff, 0x303040, 1.3));
    const sun = new THREE.DirectionalLight(0xffffff, 1.6);
    sun.position.set(3, 4, 2);
    this.camera.add(sun); // lit from the viewer's side, whichever way the view turns
    this.scene.add(this.camera);
    const mat = new THREE.MeshStandardMaterial({ color: COLOURS.hull, flatShading: true, polygonOffset: true, polygonOffsetFactor: 1, polygonOffsetUnits: 1 });
    this.hull = new THREE.Mesh(this.geometry, mat);
    this.edges = new THREE.Mesh(this.geometry, new THREE.MeshBasicMaterial({ color: 0xdde6f0, wireframe: true, transparent: true, opacity: 0.3 }));
    this.cloud = new THREE.Points(this.cloudGeometry, new THREE.PointsMaterial({ size: 0.012, vertexColors: true }));
    const overlay = (color: number, opacity: number) =>
      new THREE.Mesh(
        new THREE.BufferGeometry(),
        new THREE.MeshBasicMaterial({ color, transparent: true, opacity, side: THREE.DoubleSide, polygonOffset: true, polygonOffsetFactor: -2, polygonOffsetUnits: -4 }),
      );
    this.lit = overlay(COLOURS.lit, 0.85);
    this.tent = overlay(COLOURS.tent, 0.7);
    this.horizon = new THREE.LineSegments(new THREE.BufferGeometry(), new THREE.LineBasicMaterial({ color: COLOURS.horizon, depthTest: false, transparent: true }));
    this.horizon.renderOrder = 2;
    this.light = new THREE.Mesh(new THREE.SphereGeometry(0.025, 16, 10), new THREE.MeshBasicMaterial({ color: COLOURS.light, depthTest: false, transparent: true }));
    this.light.renderOrder = 3;
    this.light.visible = false;
    this.marked = new THREE.Points(new THREE.BufferGeometry(), new THREE.PointsMaterial({ size: 0.03, color: COLOURS.marked }));
    this.moved = new THREE.Points(new THREE.BufferGeometry(), new THREE.PointsMaterial({ size: 0.03, color: COLOURS.moved }));
    this.scene.add(this.hull, this.edges, this.cloud, this.lit, this.tent, this.horizon, this.light, this.marked, this.moved);
    this.renderer.setAnimationLoop((t) => this.animate(t));
  }

  /** Something changed: draw a frame. */
  invalidate(): void {
    this.dirty = true;
  }

  /** The canvas's CSS size and the screen's pixel ratio. */
  setSize(w: number, h: number, dpr: number): void {
    if (w === 0 || h === 0) return;
    [this.width, this.height, this.dpr] = [w, h, dpr];
    this.applyPixelRatio();
    this.renderer.setSize(w, h, false);
    this.camera.aspect = w / h;
    this.camera.updateProjectionMatrix();
    this.invalidate();
  }

  /** Supersampled while the point set is small (what multisampling would give, cheaply). */
  private applyPixelRatio(): void {
    const small = this.positions.length / 3 <= EDGES_UP_TO;
    this.renderer.setPixelRatio(Math.min(small ? Math.max(this.dpr, 1.5) : this.dpr, 2));
    this.renderer.setSize(this.width, this.height, false);
  }

  private animate(t: number): void {
    const moving = this.controls.update();
    if (!moving && !this.dirty) return;
    this.dirty = false;
    if (this.last) {
      this.frameTimes.push(t - this.last);
      if (this.frameTimes.length > 2000) this.frameTimes.shift();
    }
    this.last = t;
    this.renderer.render(this.scene, this.camera);
    if (this.syncFrames) {
      const gl = this.renderer.getContext();
      gl.readPixels(0, 0, 1, 1, gl.RGBA, gl.UNSIGNED_BYTE, new Uint8Array(4));
    }
    this.onFrame?.();
    if (this.onCamera) {
      const key = `${this.camera.matrixWorld.elements.join(',')}|${this.camera.projectionMatrix.elements.join(',')}`;
      if (key !== this.cameraSent) {
        this.cameraSent = key;
        this.onCamera(Array.from(this.camera.matrixWorld.elements), Array.from(this.camera.projectionMatrix.elements));
      }
    }
    if (this.follower) {
      this.follower.camera.position.copy(this.camera.position);
      this.follower.camera.quaternion.copy(this.camera.quaternion);
      this.follower.controls.target.copy(this.controls.target);
      this.follower.invalidate();
    }
  }

  dispose(): void {
    this.renderer.setAnimationLoop(null);
    this.controls.dispose();
    this.renderer.dispose();
  }

  /**
   * A new point set: buffers for it (room for the most faces a hull of it can have), framed. With
   * `edited`, the set shown before with points added or moved (a fork's edit): the faces, colours
   * and drawn points stay (grown to the new size) for the patch that follows, and the camera stays.
   */
  setPoints(positions: Float32Array, edited = false): void {
    const n = positions.length / 3;
    const before = edited
      ? { index: this.index.array as Uint32Array, colours: this.colours.array as Uint8Array, drawn: this.drawnPoints.array as Uint32Array, slot: this.pointSlot, count: this.count, points: this.pointCount }
      : null;
    this.positions = positions;
    this.geometry.dispose();
    this.cloudGeometry.dispose();
    this.geometry = new THREE.BufferGeometry();
    this.cloudGeometry = new THREE.BufferGeometry();
    const position = new THREE.BufferAttribute(positions, 3);
    this.colours = new THREE.BufferAttribute(new Uint8Array(3 * n).fill(140), 3, true);
    this.geometry.setAttribute('position', position);
    this.cloudGeometry.setAttribute('position', position);
    this.cloudGeometry.setAttribute('color', this.colours);
    this.drawnPoints = new THREE.BufferAttribute(new Uint32Array(Math.max(n, 1)), 1);
    this.cloudGeometry.setIndex(this.drawnPoints);
    this.cloudGeometry.setDrawRange(0, 0);
    this.pointSlot = new Int32Array(n).fill(-1);
    // (an edited set keeps its sample: the drawn list kept is of it)
    if (!before) this.sample = Math.max(1, Math.ceil(n / POINTS_DRAWN));
    this.pointCount = 0;
    this.index = new THREE.BufferAttribute(new Uint32Array(3 * Math.max(2 * n - 4, 4)), 1);
    this.geometry.setIndex(this.index);
    this.geometry.setDrawRange(0, 0);
    this.count = 0;
    // the bounding sphere once, from the points (not per patch)
    const box = new THREE.Box3().setFromBufferAttribute(this.geometry.getAttribute('position') as THREE.BufferAttribute);
    box.getCenter(this.centre);
    let r = 0;
    for (let i = 0; i < positions.length; i += 3) r = Math.max(r, v3.set(positions[i], positions[i + 1], positions[i + 2]).distanceToSquared(this.centre));
    this.radius = Math.sqrt(r) || 1;
    this.geometry.boundingSphere = new THREE.Sphere(this.centre.clone(), this.radius);
    this.cloudGeometry.boundingSphere = this.geometry.boundingSphere;
    if (before) {
      // what was shown, kept: the patch after this one moves it on
      const fit = <T extends Uint32Array | Uint8Array | Int32Array>(to: T, from: T) => to.set(from.length > to.length ? from.subarray(0, to.length) : from);
      fit(this.index.array as Uint32Array, before.index);
      fit(this.colours.array as Uint8Array, before.colours);
      fit(this.drawnPoints.array as Uint32Array, before.drawn);
      fit(this.pointSlot, before.slot);
      this.count = before.count;
      this.pointCount = before.points;
      this.geometry.setDrawRange(0, 3 * this.count);
      this.cloudGeometry.setDrawRange(0, this.pointCount);
    }
    this.hull.geometry = this.geometry;
    this.edges.geometry = this.geometry;
    this.edges.visible = n <= EDGES_UP_TO;
    this.applyPixelRatio();
    this.cloud.geometry = this.cloudGeometry;
    (this.cloud.material as THREE.PointsMaterial).size = this.radius * (n > 100_000 ? 0.006 : 0.012);
    for (const p of [this.marked, this.moved]) (p.material as THREE.PointsMaterial).size = this.radius * 0.03;
    this.light.scale.setScalar(this.radius);
    if (!before) this.frame();
    this.invalidate();
  }

  /** Frames the points: the whole bounding sphere in view whatever the canvas's shape. */
  frame(direction = new THREE.Vector3(1.4, 1.0, 1.75)): void {
    const vfov = THREE.MathUtils.degToRad(this.camera.fov);
    const hfov = 2 * Math.atan(Math.tan(vfov / 2) * this.camera.aspect);
    const d = (1.15 * this.radius) / Math.sin(Math.min(vfov, hfov) / 2);
    this.controls.target.copy(this.centre);
    this.camera.position.copy(this.centre).add(direction.clone().normalize().multiplyScalar(d));
    this.camera.near = d / 100;
    this.camera.far = d * 10;
    this.camera.updateProjectionMatrix();
    this.controls.update();
    this.invalidate();
  }

  /** Turns the view to look at point `i` from outside (the light source of a step). */
  lookAtPoint(i: number): void {
    const p = this.point(i).sub(this.centre);
    if (p.lengthSq() > 0) this.frame(p.add(new THREE.Vector3(0.25, 0.35, 0).multiplyScalar(p.length())));
  }

  /** Writes a HullView patch into the buffers. */
  applyPatch(p: Patch): void {
    const idx = this.index.array as Uint32Array;
    this.index.clearUpdateRanges();
    if (p.full) {
      idx.set(p.faces, 0);
      this.index.addUpdateRange(0, p.faces.length);
    } else if (p.slots.length) {
      // runs of consecutive slots, one upload range each (past 32, one range over them all)
      const runs: [number, number][] = [];
      for (let j = 0; j < p.slots.length; j++) {
        const s = p.slots[j];
        idx[3 * s] = p.faces[3 * j];
        idx[3 * s + 1] = p.faces[3 * j + 1];
        idx[3 * s + 2] = p.faces[3 * j + 2];
        const r = runs[runs.length - 1];
        if (r && r[1] === s) r[1] = s + 1;
        else runs.push([s, s + 1]);
      }
      if (runs.length > 32) this.index.addUpdateRange(3 * runs[0][0], 3 * (runs[runs.length - 1][1] - runs[0][0]));
      else for (const [a, b] of runs) this.index.addUpdateRange(3 * a, 3 * (b - a));
    }
    this.index.needsUpdate = true;
    this.count = p.faceCount;
    this.geometry.setDrawRange(0, 3 * p.faceCount);
    // the points: every colour, or the changed ones; and which are drawn
    const c = this.colours.array as Uint8Array;
    this.colours.clearUpdateRanges();
    const small = this.positions.length / 3 <= EDGES_UP_TO;
    if (p.pointsFull) {
      c.set(p.colors);
      this.pointSlot.fill(-1);
      this.pointCount = 0;
      for (let i = 0; i < p.states.length; i++) this.showPoint(i, p.states[i] === 0 || (small && p.states[i] === 1));
      this.drawnPoints.clearUpdateRanges();
      this.drawnPoints.addUpdateRange(0, this.pointCount);
    } else {
      let lo = Infinity;
      let hi = -1;
      const before = this.pointCount;
      for (let j = 0; j < p.indices.length; j++) {
        const i = p.indices[j];
        c[3 * i] = p.colors[3 * j];
        c[3 * i + 1] = p.colors[3 * j + 1];
        c[3 * i + 2] = p.colors[3 * j + 2];
        if (i < lo) lo = i;
        if (i > hi) hi = i;
        this.showPoint(i, p.states[j] === 0 || (small && p.states[j] === 1));
      }
      if (hi >= 0) this.colours.addUpdateRange(3 * lo, 3 * (hi - lo + 1));
      this.drawnPoints.clearUpdateRanges();
      this.drawnPoints.addUpdateRange(0, Math.max(before, this.pointCount));
    }
    this.colours.needsUpdate = true;
    this.drawnPoints.needsUpdate = true;
    this.cloudGeometry.setDrawRange(0, this.pointCount);
    this.invalidate();
  }

  /** Puts point `i` in the cloud's draw list or takes it out (the last one fills its place). */
  private showPoint(i: number, on: boolean): void {
    if (i % this.sample !== 0) return;
    const at = this.pointSlot[i];
    const list = this.drawnPoints.array as Uint32Array;
    if (on && at < 0) {
      list[this.pointCount] = i;
      this.pointSlot[i] = this.pointCount++;
    } else if (!on && at >= 0) {
      const last = list[--this.pointCount];
      list[at] = last;
      this.pointSlot[last] = at;
      this.pointSlot[i] = -1;
    }
  }

  /** The overlays of a step: before it (`lit`: its lit faces) or after it (`tent`). */
  setStep(step: StepView | null, phase: Phase): void {
    const tri = (f: Uint32Array) => {
      const g = new THREE.BufferGeometry();
      const p = new Float32Array(3 * f.length);
      for (let i = 0; i < f.length; i++) for (let k = 0; k < 3; k++) p[3 * i + k] = this.positions[3 * f[i] + k];
      g.setAttribute('position', new THREE.BufferAttribute(p, 3));
      return g;
    };
    for (const o of [this.lit, this.tent, this.horizon]) o.geometry.dispose();
    const none = new Uint32Array(0);
    this.lit.geometry = tri(step && phase === 'lit' ? step.removed : none);
    this.tent.geometry = tri(step && phase === 'tent' ? step.added : none);
    this.horizon.geometry = tri(step ? step.horizon : none);
    this.light.visible = !!step;
    if (step) this.light.position.copy(this.point(step.light));
    this.invalidate();
  }

  point(i: number): THREE.Vector3 {
    return new THREE.Vector3(this.positions[3 * i], this.positions[3 * i + 1], this.positions[3 * i + 2]);
  }

  /** Shows the points marked for deletion and the moved points (at their new places), xyz. */
  showEdits(marked: Float32Array, moved: Float32Array): void {
    const g = (p: Float32Array) => new THREE.BufferGeometry().setAttribute('position', new THREE.BufferAttribute(p, 3));
    this.marked.geometry.dispose();
    this.marked.geometry = g(marked);
    this.moved.geometry.dispose();
    this.moved.geometry = g(moved);
    this.invalidate();
  }

  get faces(): number {
    return this.count;
  }

  /** The faces drawn, three indices each. */
  currentFaces(): Uint32Array {
    return (this.index.array as Uint32Array).slice(0, 3 * this.count);
  }

  /** Indices the hull mesh draws (its draw range), for tests of what is on screen. */
  drawnIndexCount(): number {
    return Math.min(this.geometry.drawRange.count, this.index.count);
  }

  /** The point colours drawn (RGB bytes), for tests. */
  pointColours(): Uint8Array {
    return (this.colours.array as Uint8Array).slice();
  }
}

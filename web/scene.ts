// The three.js scene: the hull (flat-shaded, edges), the input points coloured by state, and the
// current step's light source, lit faces, horizon and tent. init / animate / render / resize.
import * as THREE from 'three';
import { OrbitControls } from 'three/examples/jsm/controls/OrbitControls.js';
import { applyDiff, geometryFaces, snapshotGeometry } from '../js/three.js';

export interface StepView {
  light: number;
  removed: Uint32Array;
  added: Uint32Array;
}

const tmp = new THREE.Color();

export class HullScene {
  readonly renderer: THREE.WebGLRenderer;
  readonly scene = new THREE.Scene();
  readonly camera = new THREE.PerspectiveCamera(45, 1, 0.01, 100);
  readonly controls: OrbitControls;
  private geometry = new THREE.BufferGeometry();
  private readonly hull: THREE.Mesh;
  private readonly edges: THREE.Mesh;
  private readonly cloud: THREE.Points;
  private readonly lit: THREE.Mesh;
  private readonly tent: THREE.Mesh;
  private readonly horizon: THREE.LineSegments;
  private readonly light: THREE.Mesh;
  private readonly marked: THREE.Points;
  private readonly moved: THREE.Points;
  /** Another scene whose camera follows this one (the split view). */
  follower: HullScene | null = null;
  private positions: Float64Array = new Float64Array(0);
  private faceCount = 0;
  private readonly canvas: HTMLCanvasElement;
  frameTimes: number[] = [];
  private last = 0;

  constructor(canvas: HTMLCanvasElement) {
    this.canvas = canvas;
    this.renderer = new THREE.WebGLRenderer({ canvas, antialias: true, preserveDrawingBuffer: true });
    this.renderer.setPixelRatio(Math.min(window.devicePixelRatio, 2));
    this.scene.background = new THREE.Color(0x15171c);
    this.camera.position.set(2.4, 1.7, 3.0);
    this.controls = new OrbitControls(this.camera, canvas);
    this.controls.enableDamping = true;
    this.scene.add(new THREE.HemisphereLight(0xffffff, 0x303040, 1.3));
    const sun = new THREE.DirectionalLight(0xffffff, 1.6);
    sun.position.set(3, 4, 2);
    this.scene.add(sun);
    const mat = new THREE.MeshStandardMaterial({ color: 0x4f8fd6, flatShading: true, polygonOffset: true, polygonOffsetFactor: 1, polygonOffsetUnits: 1 });
    this.hull = new THREE.Mesh(this.geometry, mat);
    this.edges = new THREE.Mesh(this.geometry, new THREE.MeshBasicMaterial({ color: 0xdde6f0, wireframe: true, transparent: true, opacity: 0.35 }));
    this.cloud = new THREE.Points(new THREE.BufferGeometry(), new THREE.PointsMaterial({ size: 0.012, vertexColors: true }));
    const overlay = (color: number, opacity: number) =>
      new THREE.Mesh(new THREE.BufferGeometry(), new THREE.MeshBasicMaterial({ color, transparent: true, opacity, side: THREE.DoubleSide, depthTest: false }));
    this.lit = overlay(0xff5544, 0.35);
    this.tent = overlay(0x44dd66, 0.45);
    this.horizon = new THREE.LineSegments(new THREE.BufferGeometry(), new THREE.LineBasicMaterial({ color: 0xffd23f, depthTest: false }));
    this.light = new THREE.Mesh(new THREE.SphereGeometry(0.025, 12, 8), new THREE.MeshBasicMaterial({ color: 0xffd23f }));
    this.light.visible = false;
    this.marked = new THREE.Points(new THREE.BufferGeometry(), new THREE.PointsMaterial({ size: 0.03, color: 0xff3b3b, depthTest: false }));
    this.moved = new THREE.Points(new THREE.BufferGeometry(), new THREE.PointsMaterial({ size: 0.03, color: 0xffa02b, depthTest: false }));
    this.scene.add(this.marked, this.moved);
    this.scene.add(this.hull, this.edges, this.cloud, this.lit, this.tent, this.horizon, this.light);
    window.addEventListener('resize', () => this.onWindowResize());
    this.onWindowResize();
    this.renderer.setAnimationLoop((t) => this.animate(t));
  }

  onWindowResize(): void {
    const { clientWidth: w, clientHeight: h } = this.canvas;
    this.renderer.setSize(w, h, false);
    this.camera.aspect = w / Math.max(h, 1);
    this.camera.updateProjectionMatrix();
  }

  private animate(t: number): void {
    if (this.last) {
      this.frameTimes.push(t - this.last);
      if (this.frameTimes.length > 2000) this.frameTimes.shift();
    }
    this.last = t;
    this.controls.update();
    this.renderer.render(this.scene, this.camera);
    if (this.follower) {
      this.follower.camera.position.copy(this.camera.position);
      this.follower.camera.quaternion.copy(this.camera.quaternion);
      this.follower.controls.target.copy(this.controls.target);
    }
  }

  /** The input point under the pointer (canvas pixel coordinates), if any. */
  pick(x: number, y: number): number | null {
    const ray = new THREE.Raycaster();
    const r = this.cloud.geometry.boundingSphere?.radius ?? 1;
    ray.params.Points = { threshold: r * 0.015 };
    ray.setFromCamera(new THREE.Vector2((x / this.canvas.clientWidth) * 2 - 1, -(y / this.canvas.clientHeight) * 2 + 1), this.camera);
    const hit = ray.intersectObject(this.cloud)[0];
    return hit?.index ?? null;
  }

  /** Input points whose screen position is inside the rectangle (canvas pixels). */
  inRect(x0: number, y0: number, x1: number, y1: number, which: (i: number) => boolean): number[] {
    const v = new THREE.Vector3();
    const out: number[] = [];
    const [ax, bx, ay, by] = [Math.min(x0, x1), Math.max(x0, x1), Math.min(y0, y1), Math.max(y0, y1)];
    for (let i = 0; i < this.positions.length / 3; i++) {
      if (!which(i)) continue;
      v.set(this.positions[3 * i], this.positions[3 * i + 1], this.positions[3 * i + 2]).project(this.camera);
      const sx = ((v.x + 1) / 2) * this.canvas.clientWidth;
      const sy = ((1 - v.y) / 2) * this.canvas.clientHeight;
      if (sx >= ax && sx <= bx && sy >= ay && sy <= by && v.z < 1) out.push(i);
    }
    return out;
  }

  /** The point where the pointer's ray meets the plane through `p` facing the camera. */
  dragTo(x: number, y: number, p: THREE.Vector3): THREE.Vector3 {
    const ray = new THREE.Raycaster();
    ray.setFromCamera(new THREE.Vector2((x / this.canvas.clientWidth) * 2 - 1, -(y / this.canvas.clientHeight) * 2 + 1), this.camera);
    const n = this.camera.getWorldDirection(new THREE.Vector3());
    const plane = new THREE.Plane().setFromNormalAndCoplanarPoint(n, p);
    return ray.ray.intersectPlane(plane, new THREE.Vector3()) ?? p.clone();
  }

  point(i: number): THREE.Vector3 {
    return new THREE.Vector3(this.positions[3 * i], this.positions[3 * i + 1], this.positions[3 * i + 2]);
  }

  /** Shows the points marked for deletion and the moved points (at their new places). */
  showEdits(marked: number[], moved: Map<number, THREE.Vector3>): void {
    const g = (pts: THREE.Vector3[]) => new THREE.BufferGeometry().setFromPoints(pts);
    this.marked.geometry.dispose();
    this.marked.geometry = g(marked.map((i) => this.point(i)));
    this.moved.geometry.dispose();
    this.moved.geometry = g([...moved.values()]);
    const r = this.cloud.geometry.boundingSphere?.radius ?? 1;
    (this.marked.material as THREE.PointsMaterial).size = r * 0.03;
    (this.moved.material as THREE.PointsMaterial).size = r * 0.03;
  }

  /** Shows a new point set and version `faces` of its hull (buffers made once per point set). */
  reset(positions: Float64Array, faces: Uint32Array): void {
    this.positions = positions;
    this.geometry.dispose();
    this.geometry = snapshotGeometry({ indices: faces, faceCount: faces.length / 3 } as never, positions);
    this.hull.geometry = this.geometry;
    this.edges.geometry = this.geometry;
    this.faceCount = faces.length / 3;
    const cloud = new THREE.BufferGeometry();
    cloud.setAttribute('position', new THREE.BufferAttribute(Float32Array.from(positions), 3));
    const colors = new Float32Array(positions.length).fill(0.55);
    cloud.setAttribute('color', new THREE.BufferAttribute(colors, 3));
    this.cloud.geometry.dispose();
    this.cloud.geometry = cloud;
    // frame the points
    cloud.computeBoundingSphere();
    const s = cloud.boundingSphere!;
    this.controls.target.copy(s.center);
    this.camera.position.copy(s.center).add(new THREE.Vector3(1.4, 1.0, 1.75).multiplyScalar(s.radius * 1.6));
    (this.cloud.material as THREE.PointsMaterial).size = s.radius * 0.012;
    (this.light.geometry as THREE.SphereGeometry).dispose();
    this.light.geometry = new THREE.SphereGeometry(s.radius * 0.025, 12, 8);
  }

  /** Applies one step forward (`dir` 1) or undoes it (`dir` -1). */
  apply(step: StepView, dir: 1 | -1): void {
    const d = dir > 0 ? { added: step.added, removed: step.removed } : { added: step.removed, removed: step.added };
    applyDiff(this.geometry, d);
    this.faceCount += (d.added.length - d.removed.length) / 3;
  }

  get faces(): number {
    return this.faceCount;
  }

  currentFaces(): Uint32Array {
    return geometryFaces(this.geometry);
  }

  /** Indices the hull mesh draws (its geometry's draw range), for tests of what is on screen. */
  drawnIndexCount(): number {
    const g = this.hull.geometry;
    return Math.min(g.drawRange.count, g.getIndex()?.count ?? 0);
  }

  /** Highlights what the step that made the shown version did (null: version 0). */
  highlight(step: StepView | null): void {
    const tri = (f: Uint32Array) => {
      const g = new THREE.BufferGeometry();
      const p = new Float32Array(3 * f.length);
      for (let i = 0; i < f.length; i++) for (let k = 0; k < 3; k++) p[3 * i + k] = this.positions[3 * f[i] + k];
      g.setAttribute('position', new THREE.BufferAttribute(p, 3));
      return g;
    };
    this.lit.geometry.dispose();
    this.tent.geometry.dispose();
    this.horizon.geometry.dispose();
    if (!step) {
      this.lit.geometry = new THREE.BufferGeometry();
      this.tent.geometry = new THREE.BufferGeometry();
      this.horizon.geometry = new THREE.BufferGeometry();
      this.light.visible = false;
      return;
    }
    this.lit.geometry = tri(step.removed);
    this.tent.geometry = tri(step.added);
    const edges: number[] = [];
    for (let i = 0; i < step.added.length; i += 3) edges.push(step.added[i], step.added[i + 1]);
    this.horizon.geometry = tri(Uint32Array.from(edges));
    this.light.position.set(this.positions[3 * step.light], this.positions[3 * step.light + 1], this.positions[3 * step.light + 2]);
    this.light.visible = true;
  }

  /** Colours the points: pending tinted by their face, on the hull white, discarded dark. */
  colorPoints(states: Uint8Array, pendingFaces: Uint32Array): void {
    const attr = this.cloud.geometry.getAttribute('color') as THREE.BufferAttribute;
    const c = attr.array as Float32Array;
    let p = 0;
    for (let i = 0; i < states.length && 3 * i < c.length; i++) {
      switch (states[i]) {
        case 0: {
          const h = (pendingFaces[3 * p] * 73856093) ^ (pendingFaces[3 * p + 1] * 19349663) ^ (pendingFaces[3 * p + 2] * 83492791);
          tmp.setHSL(((h >>> 0) % 360) / 360, 0.75, 0.6);
          p++;
          break;
        }
        case 1:
          tmp.setRGB(1, 1, 1);
          break;
        case 2:
          tmp.setRGB(0.25, 0.26, 0.3);
          break;
        default:
          tmp.setRGB(0.1, 0.1, 0.1);
      }
      c[3 * i] = tmp.r;
      c[3 * i + 1] = tmp.g;
      c[3 * i + 2] = tmp.b;
    }
    attr.needsUpdate = true;
  }
}

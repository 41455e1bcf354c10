// Picking points in the page, from the shown future's positions and a copy of the view's camera
// (the drawing may run in a worker): the point under the pointer, the points in a box on the side
// facing the viewer, a point dragged across the plane facing the camera.
import * as THREE from 'three';

const v3 = new THREE.Vector3();

export class Picker {
  readonly camera = new THREE.PerspectiveCamera();
  positions: Float32Array = new Float32Array(0);
  private centre = new THREE.Vector3();
  private radius = 1;
  width = 1;
  height = 1;

  setPoints(positions: Float32Array): void {
    this.positions = positions;
    const box = new THREE.Box3();
    for (let i = 0; i < positions.length; i += 3) box.expandByPoint(v3.set(positions[i], positions[i + 1], positions[i + 2]));
    box.getCenter(this.centre);
    let r = 0;
    for (let i = 0; i < positions.length; i += 3) r = Math.max(r, v3.set(positions[i], positions[i + 1], positions[i + 2]).distanceToSquared(this.centre));
    this.radius = Math.sqrt(r) || 1;
  }

  /** The camera as the view last drew with it. */
  setCamera(world: number[], projection: number[]): void {
    const c = this.camera;
    c.matrixWorld.fromArray(world);
    c.matrixWorldInverse.copy(c.matrixWorld).invert();
    c.projectionMatrix.fromArray(projection);
    c.projectionMatrixInverse.copy(c.projectionMatrix).invert();
    c.position.setFromMatrixPosition(c.matrixWorld);
    c.quaternion.setFromRotationMatrix(c.matrixWorld);
  }

  private ray(x: number, y: number): THREE.Ray {
    const r = new THREE.Raycaster();
    r.setFromCamera(new THREE.Vector2((x / this.width) * 2 - 1, -(y / this.height) * 2 + 1), this.camera);
    return r.ray;
  }

  point(i: number): THREE.Vector3 {
    return new THREE.Vector3(this.positions[3 * i], this.positions[3 * i + 1], this.positions[3 * i + 2]);
  }

  /** Whether point `i` is on the side of the points that faces the camera (not behind them). */
  private facing(i: number): boolean {
    const p = this.point(i);
    return p.clone().sub(this.centre).dot(this.camera.position.clone().sub(p)) > 0;
  }

  /** The chosen point nearest the pointer's ray (within 1.5% of the points' size), facing the viewer. */
  pick(x: number, y: number, which: (i: number) => boolean): number | null {
    const ray = this.ray(x, y);
    const limit = (this.radius * 0.015) ** 2;
    let best: number | null = null;
    let bestT = Infinity;
    for (let i = 0; i < this.positions.length / 3; i++) {
      if (!which(i)) continue;
      v3.set(this.positions[3 * i], this.positions[3 * i + 1], this.positions[3 * i + 2]);
      if (ray.distanceSqToPoint(v3) > limit) continue;
      const t = v3.sub(ray.origin).dot(ray.direction);
      if (t > 0 && t < bestT && this.facing(i)) {
        bestT = t;
        best = i;
      }
    }
    return best;
  }

  /** The chosen points whose screen position is inside the rectangle and that face the camera. */
  inRect(x0: number, y0: number, x1: number, y1: number, which: (i: number) => boolean): number[] {
    const out: number[] = [];
    const [ax, bx, ay, by] = [Math.min(x0, x1), Math.max(x0, x1), Math.min(y0, y1), Math.max(y0, y1)];
    const cam = this.camera.position;
    const c = this.centre;
    const p = this.positions;
    for (let i = 0; i < p.length / 3; i++) {
      if (!which(i)) continue;
      const [x, y, z] = [p[3 * i], p[3 * i + 1], p[3 * i + 2]];
      // front side only: (p - centre) · (camera - p) > 0
      if ((x - c.x) * (cam.x - x) + (y - c.y) * (cam.y - y) + (z - c.z) * (cam.z - z) <= 0) continue;
      v3.set(x, y, z).project(this.camera);
      const sx = ((v3.x + 1) / 2) * this.width;
      const sy = ((1 - v3.y) / 2) * this.height;
      if (sx >= ax && sx <= bx && sy >= ay && sy <= by && v3.z < 1) out.push(i);
    }
    return out;
  }

  /** The point where the pointer's ray meets the plane through `p` facing the camera. */
  dragTo(x: number, y: number, p: THREE.Vector3): THREE.Vector3 {
    const n = new THREE.Vector3(0, 0, -1).applyQuaternion(this.camera.quaternion);
    const plane = new THREE.Plane().setFromNormalAndCoplanarPoint(n, p);
    return this.ray(x, y).intersectPlane(plane, new THREE.Vector3()) ?? p.clone();
  }
}

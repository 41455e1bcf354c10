// An independent checker of convex hulls, for the tests: its own exact arithmetic (BigInt on the
// doubles' exact values, behind a floating-point filter with its own error bound), nothing imported
// from the library, so a bug in its predicates or its verifier cannot hide a bug in the builder.
//
// `checkHull(xyz, faces, inside)` throws an Error saying what is wrong unless `faces` (three point
// indices each, counter-clockwise seen from outside) is the boundary of a convex polytope holding
// every point of `inside`, with no vertex that is not extreme:
//   1. every face spans a plane (its corners not collinear);
//   2. a closed oriented surface: each directed edge once, and its twin there; V - E + F = 2;
//   3. convex and holding the points: no point of `inside` (nor a vertex) strictly above any face;
//   4. every vertex extreme: its faces not all in one plane, and it is not between two of its
//      neighbours on a line (the two ways a boundary point can fail to be a corner).
import { integers, sign } from './exact';

/** Point `p` strictly above the plane of face (a, b, c) (counter-clockwise from above), exactly. */
export function above(xyz: Float64Array, face: ArrayLike<number>, p: number): boolean {
  const idx = [face[0], face[1], face[2], p];
  const X = integers(Float64Array.from(idx.flatMap((i) => [xyz[3 * i], xyz[3 * i + 1], xyz[3 * i + 2]])));
  const d = (i: number, k: number) => X[3 * i + k] - X[9 + k];
  const det = d(0, 0) * (d(1, 1) * d(2, 2) - d(1, 2) * d(2, 1)) - d(0, 1) * (d(1, 0) * d(2, 2) - d(1, 2) * d(2, 0)) + d(0, 2) * (d(1, 0) * d(2, 1) - d(1, 1) * d(2, 0));
  return det < 0n;
}

export function checkHull(xyz: Float64Array, faces: Uint32Array, inside: Iterable<number>): void {
  const n = xyz.length / 3;
  const X = integers(xyz);
  const c = (i: number, k: number) => X[3 * i + k];
  const f = (i: number, k: number) => xyz[3 * i + k];
  // orient(a, b, c, d) > 0: d above the plane of a, b, c (counter-clockwise seen from above)
  const exact = (a: number, b: number, cc: number, d: number) => {
    const [ax, ay, az] = [c(a, 0) - c(d, 0), c(a, 1) - c(d, 1), c(a, 2) - c(d, 2)];
    const [bx, by, bz] = [c(b, 0) - c(d, 0), c(b, 1) - c(d, 1), c(b, 2) - c(d, 2)];
    const [cx, cy, cz] = [c(cc, 0) - c(d, 0), c(cc, 1) - c(d, 1), c(cc, 2) - c(d, 2)];
    return -sign(ax * (by * cz - bz * cy) - ay * (bx * cz - bz * cx) + az * (bx * cy - by * cx));
  };
  const orient = (a: number, b: number, cc: number, d: number) => {
    const [ax, ay, az] = [f(a, 0) - f(d, 0), f(a, 1) - f(d, 1), f(a, 2) - f(d, 2)];
    const [bx, by, bz] = [f(b, 0) - f(d, 0), f(b, 1) - f(d, 1), f(b, 2) - f(d, 2)];
    const [cx, cy, cz] = [f(cc, 0) - f(d, 0), f(cc, 1) - f(d, 1), f(cc, 2) - f(d, 2)];
    const det = ax * (by * cz - bz * cy) - ay * (bx * cz - bz * cx) + az * (bx * cy - by * cx);
    const perm = Math.abs(ax) * (Math.abs(by * cz) + Math.abs(bz * cy)) + Math.abs(ay) * (Math.abs(bx * cz) + Math.abs(bz * cx)) + Math.abs(az) * (Math.abs(bx * cy) + Math.abs(by * cx));
    // differences and products in doubles: a relative error well under 1e-14 of the permanent,
    // unless something under- or overflowed (then the exact answer)
    if (Number.isFinite(perm) && perm > 1e-280 && Math.abs(det) > 1e-14 * perm) return det > 0 ? -1 : 1;
    return exact(a, b, cc, d);
  };
  const collinear = (a: number, b: number, d: number) => {
    const u = [0, 1, 2].map((k) => c(b, k) - c(a, k));
    const v = [0, 1, 2].map((k) => c(d, k) - c(a, k));
    return u[1] * v[2] - u[2] * v[1] === 0n && u[2] * v[0] - u[0] * v[2] === 0n && u[0] * v[1] - u[1] * v[0] === 0n;
  };
  if (faces.length === 0 || faces.length % 3 !== 0) throw new Error(`checkHull: ${faces.length} face indices`);
  const F = faces.length / 3;
  const edge = new Map<number, number>();
  const key = (a: number, b: number) => a * n + b;
  const verts = new Set<number>();
  for (let t = 0; t < F; t++) {
    const [a, b, d] = [faces[3 * t], faces[3 * t + 1], faces[3 * t + 2]];
    for (const v of [a, b, d]) {
      if (!(v < n)) throw new Error(`face ${t}: index ${v} is not a point`);
      verts.add(v);
    }
    if (collinear(a, b, d)) throw new Error(`face ${t} (${a}, ${b}, ${d}) spans no plane`);
    for (const [p, q] of [
      [a, b],
      [b, d],
      [d, a],
    ]) {
      if (edge.has(key(p, q))) throw new Error(`edge ${p}→${q} is in two faces`);
      edge.set(key(p, q), t);
    }
  }
  for (const k of edge.keys()) {
    const [a, b] = [Math.floor(k / n), k % n];
    if (!edge.has(key(b, a))) throw new Error(`edge ${a}→${b} has no twin: the surface is not closed`);
  }
  const E = edge.size / 2;
  if (verts.size - E + F !== 2) throw new Error(`V - E + F = ${verts.size} - ${E} + ${F}, not 2: not a sphere`);
  // 3: nothing above any face
  const points = new Set([...inside, ...verts]);
  for (let t = 0; t < F; t++) {
    const [a, b, d] = [faces[3 * t], faces[3 * t + 1], faces[3 * t + 2]];
    for (const p of points) if (orient(a, b, d, p) > 0) throw new Error(`point ${p} is above face ${t} (${a}, ${b}, ${d}): not convex, or a point outside`);
  }
  // 4: every vertex a corner
  const around = new Map<number, number[]>();
  const neighbours = new Map<number, Set<number>>();
  for (let t = 0; t < F; t++) {
    for (let j = 0; j < 3; j++) {
      const v = faces[3 * t + j];
      (around.get(v) ?? around.set(v, []).get(v)!).push(t);
      const s = neighbours.get(v) ?? neighbours.set(v, new Set()).get(v)!;
      s.add(faces[3 * t + ((j + 1) % 3)]);
      s.add(faces[3 * t + ((j + 2) % 3)]);
    }
  }
  for (const [v, ts] of around) {
    const [a, b, d] = [faces[3 * ts[0]], faces[3 * ts[0] + 1], faces[3 * ts[0] + 2]];
    const nb = [...neighbours.get(v)!];
    if (nb.every((u) => exact(a, b, d, u) === 0)) throw new Error(`vertex ${v} is not a corner: its faces lie in one plane`);
    for (let i = 0; i < nb.length; i++) {
      for (let j = i + 1; j < nb.length; j++) {
        const [p, q] = [nb[i], nb[j]];
        if (!collinear(p, v, q)) continue;
        // v strictly between p and q
        const dot = [0, 1, 2].reduce((s, k) => s + (c(p, k) - c(v, k)) * (c(q, k) - c(v, k)), 0n);
        if (dot < 0n) throw new Error(`vertex ${v} is not a corner: it lies between ${p} and ${q} on an edge`);
      }
    }
  }
}

// An independent checker of Delaunay triangulations, for the tests: its own exact arithmetic
// (BigInt on the doubles' exact values), nothing imported from the builder (Rust or JS), so a bug
// in the library's predicates or its verifier cannot hide a bug in the builder.
//
// `checkDelaunay(xy, triangles, expected)` throws an Error saying what is wrong unless `triangles`
// (counter-clockwise, three point indices each) is a Delaunay triangulation of exactly the points
// `expected` (indices into `xy`; points with equal coordinates count once, by any of their indices):
//   1. every triangle turns left, strictly;
//   2. no directed edge twice (an oriented surface with boundary);
//   3. the edges without a twin form one closed cycle that turns left or goes straight at each
//      vertex and winds once (one lowest point in (y, x) order along it): a convex polygon, and,
//      the triangles all turning left, each point inside it is covered exactly once (the winding
//      number of the boundary) and none outside;
//   4. every interior edge is locally Delaunay (the far point of its second triangle not strictly
//      inside the circle of its first), which on a triangulation of a convex polygon makes the
//      whole triangulation Delaunay;
//   5. the vertices are exactly the expected points: each vertex expected, no two vertices at one
//      place, and each expected point at a vertex's place.

import { integers, sign } from './exact';

export function checkDelaunay(xy: Float64Array, triangles: Uint32Array, expected: Iterable<number>): void {
  const n = xy.length / 2;
  const X = integers(xy);
  const x = (i: number) => X[2 * i];
  const y = (i: number) => X[2 * i + 1];
  const orient = (a: number, b: number, c: number) => sign((x(b) - x(a)) * (y(c) - y(a)) - (y(b) - y(a)) * (x(c) - x(a)));
  const inCircle = (a: number, b: number, c: number, d: number) => {
    const [adx, ady, bdx, bdy, cdx, cdy] = [x(a) - x(d), y(a) - y(d), x(b) - x(d), y(b) - y(d), x(c) - x(d), y(c) - y(d)];
    return sign((adx * adx + ady * ady) * (bdx * cdy - bdy * cdx) + (bdx * bdx + bdy * bdy) * (cdx * ady - cdy * adx) + (cdx * cdx + cdy * cdy) * (adx * bdy - ady * bdx));
  };
  if (triangles.length === 0 || triangles.length % 3 !== 0) throw new Error(`checkDelaunay: ${triangles.length} triangle indices`);
  // 1, 2: orientation, and the directed edges (a, b) → the third point
  const third = new Map<number, number>();
  const key = (a: number, b: number) => a * n + b;
  for (let t = 0; t < triangles.length; t += 3) {
    const [a, b, c] = [triangles[t], triangles[t + 1], triangles[t + 2]];
    for (const v of [a, b, c]) if (!(v < n)) throw new Error(`triangle ${t / 3}: index ${v} is not a point`);
    if (orient(a, b, c) <= 0) throw new Error(`triangle ${t / 3} (${a}, ${b}, ${c}) does not turn left`);
    for (const [p, q, r] of [
      [a, b, c],
      [b, c, a],
      [c, a, b],
    ]) {
      if (third.has(key(p, q))) throw new Error(`edge ${p}→${q} is in two triangles`);
      third.set(key(p, q), r);
    }
  }
  // 3: the boundary, one convex cycle winding once
  const next = new Map<number, number>();
  for (const k of third.keys()) {
    const [a, b] = [Math.floor(k / n), k % n];
    if (third.has(key(b, a))) continue;
    if (next.has(a)) throw new Error(`the boundary passes point ${a} twice`);
    next.set(a, b);
  }
  const start = next.keys().next().value as number;
  const cycle = [start];
  for (let v = next.get(start)!; v !== start; v = next.get(v)!) {
    if (v === undefined || cycle.length > next.size) throw new Error('the boundary is not a closed cycle');
    cycle.push(v);
  }
  if (cycle.length !== next.size) throw new Error(`the boundary is ${next.size} edges in more than one cycle (a hole, or two pieces)`);
  const h = cycle.length;
  const below = (a: number, b: number) => xy[2 * a + 1] < xy[2 * b + 1] || (xy[2 * a + 1] === xy[2 * b + 1] && xy[2 * a] < xy[2 * b]);
  let lowest = 0;
  for (let i = 0; i < h; i++) {
    const [p, v, q] = [cycle[(i + h - 1) % h], cycle[i], cycle[(i + 1) % h]];
    if (orient(p, v, q) < 0) throw new Error(`the boundary turns right at point ${v}: not convex`);
    if (below(v, p) && below(v, q)) lowest++;
  }
  if (lowest !== 1) throw new Error(`the boundary winds ${lowest} times, not once`);
  // 4: locally Delaunay
  for (const [k, c] of third) {
    const [a, b] = [Math.floor(k / n), k % n];
    if (a > b) continue;
    const d = third.get(key(b, a));
    if (d !== undefined && inCircle(a, b, c, d) > 0) throw new Error(`edge ${a}–${b} is not Delaunay: point ${d} is inside the circle of (${a}, ${b}, ${c})`);
  }
  // 5: the vertices are the expected points
  const want = new Set(expected);
  const place = (i: number) => `${xy[2 * i]},${xy[2 * i + 1]}`;
  const at = new Map<string, number>();
  for (const v of new Set(triangles)) {
    if (!want.has(v)) throw new Error(`vertex ${v} was not expected (not inserted by then, or removed)`);
    const p = place(v);
    if (at.has(p)) throw new Error(`vertices ${at.get(p)} and ${v} are one point (${p})`);
    at.set(p, v);
  }
  for (const i of want) if (!at.has(place(i))) throw new Error(`point ${i} (${place(i)}) is expected but is no vertex's place`);
}

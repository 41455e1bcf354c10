// The points a fork adds: generated from a seed, so a link can carry them.

/**
 * `n` points of a fork's edit, reproducible from `seed`: on the unit sphere (`on-sphere` and the
 * others), in the ball (`in-ball`), or lifted (`bord-heavy`), times `scale`; around `around` (a
 * user's file's points: their centre and radius) when given, so added points sit with them
 * whatever their units.
 */
export function randomPoints(dist: string, n: number, seed: number, scale: number, around: Float32Array | null): Float64Array {
  let s = (seed * 2654435761) >>> 0 || 1;
  const rnd = () => {
    s ^= s << 13;
    s ^= s >>> 17;
    s ^= s << 5;
    return (s >>> 0) / 4294967296;
  };
  let [cx, cy, cz, r] = [0, 0, 0, 1];
  if (around) {
    const p = around;
    let [lo, hi] = [[Infinity, Infinity, Infinity], [-Infinity, -Infinity, -Infinity]];
    for (let i = 0; i < p.length; i++) {
      lo[i % 3] = Math.min(lo[i % 3], p[i]);
      hi[i % 3] = Math.max(hi[i % 3], p[i]);
    }
    [cx, cy, cz] = [0, 1, 2].map((k) => (lo[k] + hi[k]) / 2);
    r = Math.max(hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]) / 2 || 1;
    [lo, hi] = [[], []];
  }
  const out = new Float64Array(3 * n);
  for (let i = 0; i < n; i++) {
    let x: number, y: number, z: number, r2: number;
    do {
      x = 2 * rnd() - 1;
      y = 2 * rnd() - 1;
      z = 2 * rnd() - 1;
      r2 = x * x + y * y + z * z;
    } while (r2 > 1 || r2 < 1e-9);
    let p: [number, number, number];
    if (dist === 'bord-heavy') {
      p = [x * scale, y * scale, r2 * scale];
    } else if (dist === 'in-ball') {
      p = [x * scale, y * scale, z * scale];
    } else {
      const k = scale / Math.sqrt(r2);
      p = [x * k, y * k, z * k];
    }
    out.set([cx + r * p[0], cy + r * p[1], cz + r * p[2]], 3 * i);
  }
  return out;
}

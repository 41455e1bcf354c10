// Exact arithmetic on doubles for the tests' independent checkers: every finite double is an
// integer times 2^-1074, so a set of them, all scaled by one power of two, is a set of BigInts, and
// any polynomial predicate on them is exact. Nothing here comes from the library.

const view = new DataView(new ArrayBuffer(8));

/** `x` exactly as m · 2^e (m an integer). */
function split(x: number): [bigint, number] {
  view.setFloat64(0, x);
  const hi = view.getUint32(0);
  const lo = view.getUint32(4);
  const exp = (hi >>> 20) & 0x7ff;
  let m = (BigInt(hi & 0xfffff) << 32n) | BigInt(lo);
  let e = -1074;
  if (exp !== 0) {
    m |= 1n << 52n;
    e = exp - 1075;
  }
  return [hi >>> 31 ? -m : m, e];
}

/** Every coordinate as an integer, all scaled by one power of two (exact). */
export function integers(xy: Float64Array): bigint[] {
  const parts = Array.from(xy, (x) => {
    if (!Number.isFinite(x)) throw new Error(`coordinate ${x} is not finite`);
    return split(x);
  });
  let low = Infinity;
  for (const [m, e] of parts) if (m !== 0n && e < low) low = e;
  return parts.map(([m, e]) => (m === 0n ? 0n : m << BigInt(e - low)));
}

/** The sign of a BigInt: -1, 0 or 1. */
export const sign = (x: bigint) => (x > 0n ? 1 : x < 0n ? -1 : 0);

// What the tests share: a small deterministic generator (mulberry32: the same cases every run) and
// the native CLI the package is compared with.
import { existsSync } from 'node:fs';
import { fileURLToPath } from 'node:url';

/** Numbers in [0, 1) from `seed`. */
export function rng(seed: number): () => number {
  let a = seed >>> 0;
  return () => {
    a = (a + 0x6d2b79f5) >>> 0;
    let t = a;
    t = Math.imul(t ^ (t >>> 15), t | 1);
    t ^= t + Math.imul(t ^ (t >>> 7), t | 61);
    return ((t ^ (t >>> 14)) >>> 0) / 4294967296;
  };
}

/** The native `ptri` binary `npm test` built (debug if there is one, else release). */
export function cli(): string {
  const dbg = fileURLToPath(new URL('../crates/target/debug/ptri', import.meta.url));
  const rel = fileURLToPath(new URL('../crates/target/release/ptri', import.meta.url));
  return existsSync(dbg) ? dbg : rel;
}

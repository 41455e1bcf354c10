// The threaded build in Node (initThreads: the threaded wasm over a worker_threads pool) gives what
// the single-threaded build gives: every version of two terrains (whose record runs on a pool
// thread), a hull history and a Delaunay history (and one of each whose store is written on a pool thread), hashed. Each build loads in a process of its own
// (tests/threads-probe.mjs), as a user's process loads one.
import { execFileSync } from 'node:child_process';
import { existsSync } from 'node:fs';
import { fileURLToPath } from 'node:url';
import { beforeAll, describe, expect, it } from 'vitest';

const probe = fileURLToPath(new URL('./threads-probe.mjs', import.meta.url));
const mt = fileURLToPath(new URL('../dist/wasm-mt/ptri_wasm_bg.wasm', import.meta.url));

function run(...args: string[]): Record<string, any> {
  const out = execFileSync(process.execPath, [probe, ...args], { encoding: 'utf8', timeout: 240_000 });
  return JSON.parse(out.trim().split('\n').pop() ?? '');
}

describe('initThreads (Node)', () => {
  let single: Record<string, any>;
  beforeAll(() => {
    expect(existsSync(mt), 'dist/wasm-mt is built by scripts/build-wasm.sh').toBe(true);
    single = run('single');
  }, 240_000);

  it.each([1, 2])('%i thread(s): the threaded build loads and every version equals the single-threaded build', (n) => {
    const t = run('threads', String(n));
    expect(t.loaded).toMatchObject({ threaded: true, threads: n, count: n, reason: '' });
    // both terrains recorded on a pool thread, and the hull and the Delaunay that asked for two
    // threads their stores
    expect(t.jobs).toBe(4);
    expect(single.jobs).toBe(0);
    for (const k of ['bay', 'jacksboro']) {
      expect(t[k].versions).toBeGreaterThan(100);
      expect({ versions: t[k].versions, points: t[k].points, sha: t[k].sha }).toEqual({ versions: single[k].versions, points: single[k].points, sha: single[k].sha });
    }
    expect(t.hull).toEqual(single.hull);
    expect(t.hullApart.versions).toBeGreaterThan(10000);
    expect(t.hullApart).toEqual(single.hullApart);
    expect(t.hullApart).toEqual(t.hullOne);
    expect(t.delaunay).toEqual(single.delaunay);
    expect(t.delaunayApart.versions).toBeGreaterThan(19000);
    expect(t.delaunayApart.counts.incircleTests).toBeGreaterThan(0);
    expect(t.delaunayApart).toEqual(single.delaunayApart);
    expect(t.delaunayApart).toEqual(t.delaunayOne);
    expect(single.loaded).toMatchObject({ threaded: false, count: 0 });
  }, 240_000);

  it.each(['0', '65', '1.5', 'two'])('threads %s is refused with a RangeError', (bad) => {
    expect(run('threads', bad).loaded.error).toMatch(/^RangeError: threads must be an integer from 1 to 64/);
  });

  it('after init() it rejects: the single-threaded build is loaded', () => {
    expect(run('after-init').loaded.error).toMatch(/initThreads must come before init\(\)/);
  });
});

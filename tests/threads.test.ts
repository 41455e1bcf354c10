// The threaded build in Node (initThreads: the threaded wasm over a worker_threads pool) gives what
// the single-threaded build gives: every version of two terrains (whose record runs on a pool
// thread), a hull history and a Delaunay history (and one of each whose store is written on a pool thread), hashed; and the
// asynchronous builds (buildHullParallel, ...), which run on the pool while the caller goes on. Each build loads in a process of its own
// (tests/threads-probe.mjs), as a user's process loads one.
import { execFileSync } from 'node:child_process';
import { existsSync } from 'node:fs';
import { fileURLToPath } from 'node:url';
import { beforeAll, describe, expect, it } from 'vitest';

const probe = fileURLToPath(new URL('./threads-probe.mjs', import.meta.url));
const mt = fileURLToPath(new URL('../dist/wasm-mt/ptri_wasm_bg.wasm', import.meta.url));

const runs = new Map<string, Record<string, any>>();
/** The probe's output for `args` (each run once: the synchronous and the asynchronous tests read the same). */
function run(...args: string[]): Record<string, any> {
  const key = args.join(' ');
  if (!runs.has(key)) {
    const out = execFileSync(process.execPath, [probe, ...args], { encoding: 'utf8', timeout: 420_000 });
    runs.set(key, JSON.parse(out.trim().split('\n').pop() ?? ''));
  }
  return runs.get(key)!;
}

describe('initThreads (Node)', () => {
  let single: Record<string, any>;
  beforeAll(() => {
    expect(existsSync(mt), 'dist/wasm-mt is built by scripts/build-wasm.sh').toBe(true);
    single = run('single');
  }, 420_000);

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
  }, 420_000);

  it.each([1, 2])('%i thread(s): buildHullParallel, buildDelaunayParallel and buildTerrainParallel give the synchronous builds\' versions while this thread keeps running', (n) => {
    const t = run('threads', String(n));
    for (const p of [t.parallel, single.parallel]) {
      // the same versions as the synchronous builds (every 29th / 13th / 997th, every counter)
      expect(p.hull).toEqual(single.hullApart);
      expect(p.delaunay).toEqual(single.delaunayApart);
      expect(p.terrain).toEqual({ versions: single.jacksboro.versions, points: single.jacksboro.points, sha: single.jacksboro.sha });
      expect(p.progress.calls).toBeGreaterThan(0);
      expect(p.progress.rising).toBe(true);
      expect(p.progress.last[0]).toBeLessThanOrEqual(p.progress.last[1]);
      // bad arguments reject with the synchronous builds' errors
      expect(p.failures.length).toMatch(/^RangeError: points: length 5 is not a multiple of 3/);
      expect(p.failures.nan).toMatch(/^RangeError: point 1 has a non-finite y/);
      expect(p.failures.threads).toMatch(/^RangeError: threads must be an integer from 1 to 64, got 0/);
      expect(p.failures.option).toMatch(/^TypeError: hull options: unknown option 'thread'/);
      expect(p.failures.grid).toMatch(/^RangeError: heights has 5 values; a 2 x 2 grid needs 4/);
      expect(p.budget).toMatchObject({ budget: true, name: 'RangeError' });
      expect(p.budget.versions).toBeGreaterThan(0);
    }
    // on the pool this thread kept running (its interval read another history all along); on the
    // single-threaded build the build took it (one tick, after the build)
    const big = t.parallel.times.big;
    expect(big.ms).toBeGreaterThan(100);
    expect(big.ticks).toBeGreaterThan(10);
    expect(big.reads).toBe(big.ticks);
    expect(big.gap).toBeLessThan(big.ms / 2);
    expect(single.parallel.times.big.ticks).toBeLessThanOrEqual(2);
    expect(single.parallel.times.big.gap).toBeGreaterThan(single.parallel.times.big.ms / 2);
    // forks: on one thread, on two, forkParallel with the parent freed while it built, and two
    // futures of one version at once: the same futures, here and on the single-threaded build
    for (const p of [t.parallel, single.parallel]) {
      expect(p.forks.hull.one.versions).toBeGreaterThan(19000);
      expect(p.forks.hull.two).toEqual(p.forks.hull.one);
      expect(p.forks.hull.async).toEqual(p.forks.hull.one);
      expect(p.forks.atOnce.edited).toEqual(p.forks.hull.one);
      expect(p.forks.atOnce.reseeded).toEqual(p.forks.atOnce.reseededInTurn);
      expect(p.forks.atOnce.reseeded).not.toEqual(p.forks.hull.one);
      expect(p.forks.delaunay.one.versions).toBeGreaterThan(21000);
      expect(p.forks.delaunay.async).toEqual(p.forks.delaunay.one);
      expect(p.forks.failures).toEqual({
        step: 'RangeError: step 19997 is out of range: this history has steps 0 to 19996',
        threads: 'RangeError: threads must be an integer from 1 to 64, got 0',
        option: "TypeError: fork options: unknown option 'thread' (it takes threads)",
        edit: 'RangeError: addPoints: length 2 is not a multiple of 3 (xyz interleaved)',
        odd: 'RangeError: addPoints has 3 numbers; xy pairs need an even count',
      });
    }
    expect(t.parallel.forks).toEqual(single.parallel.forks);
    // with two threads the stores of the hulls (three builds, two forks) and the Delaunay, and the
    // terrain's record, on a second pool thread; with one, the terrain's record and the fork that
    // asked for two threads
    expect(t.parallel.jobs).toBe(n === 2 ? 7 : 2);
    expect(single.parallel.jobs).toBe(0);
  }, 420_000);

  it.each([1, 2])('%i thread(s): an AbortSignal stops a parallel build or fork, and onProgress follows it', (n) => {
    const t = run('threads', String(n));
    for (const s of [t.parallel.stops, single.parallel.stops]) {
      // aborted before the call: rejected with the signal's reason, no job started
      expect(s.before).toMatch(/^AbortError: /);
      expect(s.jobsBefore).toBe(0);
      expect(s.reason).toBe('Error: mine');
      expect(s.badSignal).toBe('TypeError: signal must be an AbortSignal, got number');
      expect(s.badProgress).toBe('TypeError: onProgress must be a function (done, total), got string');
      // a build after a stopped one: the same versions as ever
      expect(s.after.next).toEqual(single.hullApart);
    }
    const s = t.parallel.stops;
    // on the pool: stopped once a tenth of the points was considered; rejected at once, and the
    // stopped job gave the pool back within a few hundred steps (the next build took a fraction of
    // what the whole build takes)
    expect(s.midway).toMatch(/^AbortError: /);
    expect(s.after.rejectedMs).toBeLessThan(100);
    expect(s.after.nextMs).toBeLessThan(s.after.fullMs / 3);
    const seen: [number, number][] = s.after.progress;
    expect(seen.length).toBeGreaterThan(3);
    expect(seen.every(([d, tot], i) => tot === 200000 && (i === 0 || d >= seen[i - 1][0]))).toBe(true);
    expect(seen.at(-1)![0]).toBeGreaterThan(20000);
    expect(seen.at(-1)![0]).toBeLessThan(200000);
    // a whole build's progress rises to every point considered
    expect(s.progress.calls).toBeGreaterThan(1);
    expect(s.progress.rising).toBe(true);
    expect(s.progress.last).toEqual([100000, 100000]);
    // a Delaunay build, a terrain and a hull fork stopped 40 ms in
    for (const k of ['delaunay', 'terrain', 'fork']) {
      expect(s[k].r, k).toMatch(/^AbortError: /);
      expect(s[k].ms, k).toBeLessThan(1000);
    }
    // the single-threaded build runs a parallel build on this thread: a signal aborted before it
    // starts stops it, one aborted once it runs cannot (it reports its progress once, at its end)
    const one = single.parallel.stops;
    expect(one.midway).toBe('resolved');
    expect(one.progress).toMatchObject({ calls: 1, last: [100000, 100000] });
    for (const k of ['delaunay', 'terrain', 'fork']) expect(one[k].r, k).toBe('resolved');
  }, 420_000);

  it.each(['0', '65', '1.5', 'two'])('threads %s is refused with a RangeError', (bad) => {
    expect(run('threads', bad).loaded.error).toMatch(/^RangeError: threads must be an integer from 1 to 64/);
  });

  it('after init() it rejects: the single-threaded build is loaded', () => {
    expect(run('after-init').loaded.error).toMatch(/initThreads must come before init\(\)/);
  });
});

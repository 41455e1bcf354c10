// The threaded build in Chromium, from a plain static server: with COOP/COEP a module worker's
// initThreads loads it with two Web Workers and its terrain equals the single-threaded build's;
// without them it falls back to the single-threaded build and says why; a page's main thread is
// always refused threads (it may not wait) and says so; buildTerrainParallel gives the same
// terrain (on the pool, the worker's event loop free, when isolated), buildHullParallel resolves on
// the page's main thread.
import { existsSync } from 'node:fs';
import { fileURLToPath } from 'node:url';
import { chromium, type Browser } from 'playwright-core';
import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import { ISOLATION, serveDir } from './serve-static';

const root = fileURLToPath(new URL('..', import.meta.url)).replace(/\/$/, '');
const CHROMIUM = process.env.PTRI_CHROMIUM ?? '/usr/bin/chromium';
const have = existsSync(CHROMIUM);
const allowSkip = process.env.PTRI_ALLOW_SKIP === '1';
let browser: Browser;

type Probe = {
  isolated: boolean;
  page: { threaded: boolean; threads: number; reason: string; hullVersions: number };
  worker: {
    loaded: { threaded: boolean; threads: number; reason: string };
    count: number;
    versions: number;
    digest: string;
    parallel: { versions: number; digest: string; ticks: number; stopped: string; reports: number };
    error?: string;
  };
};

async function probe(headers: Record<string, string>): Promise<Probe> {
  const site = await serveDir(root, headers);
  const page = await browser.newPage();
  const problems: string[] = [];
  page.on('pageerror', (e) => problems.push(String(e)));
  try {
    await page.goto(`${site.url}tests/threads-page/`);
    await page.waitForFunction(() => document.getElementById('out')?.textContent !== '', undefined, { timeout: 90_000 });
    expect(problems, problems.join('\n')).toEqual([]);
    return JSON.parse((await page.textContent('#out')) ?? '') as Probe;
  } finally {
    await page.close();
    await site.close();
  }
}

describe.skipIf(!have && allowSkip)('initThreads in Chromium', () => {
  beforeAll(async () => {
    browser = await chromium.launch({ executablePath: CHROMIUM, args: ['--headless', '--no-sandbox', '--disable-gpu', '--no-first-run'] });
  });
  afterAll(async () => {
    await browser?.close();
  });

  it('isolated: the worker runs the threaded build on two Web Workers; not isolated: one thread, saying why; the same terrain', async () => {
    const on = await probe(ISOLATION);
    const off = await probe({});
    expect(on.isolated).toBe(true);
    expect(on.worker.error).toBeUndefined();
    expect(on.worker.loaded).toEqual({ threaded: true, threads: 2, reason: '' });
    expect(on.worker.count).toBe(2);
    expect(off.isolated).toBe(false);
    expect(off.worker.error).toBeUndefined();
    expect(off.worker.loaded.threaded).toBe(false);
    expect(off.worker.loaded.reason).toMatch(/not cross-origin isolated/);
    expect(off.worker.count).toBe(0);
    expect(on.worker.versions).toBeGreaterThan(100);
    expect({ versions: on.worker.versions, digest: on.worker.digest }).toEqual({ versions: off.worker.versions, digest: off.worker.digest });
    // buildTerrainParallel: the same terrain; isolated, it ran on the pool while the worker's 1 ms
    // interval ticked; not isolated, on the worker's own thread (at most the tick after it)
    for (const w of [on.worker, off.worker]) expect(w.parallel).toMatchObject({ versions: on.worker.versions, digest: on.worker.digest });
    expect(on.worker.parallel.ticks).toBeGreaterThan(2);
    expect(off.worker.parallel.ticks).toBeLessThanOrEqual(2);
    // an AbortSignal: on the pool the build stopped once it had inserted 4,096 points (reported as
    // it went); on the worker's own thread it ran to its end (one report)
    expect(on.worker.parallel.stopped).toBe('AbortError');
    expect(on.worker.parallel.reports).toBeGreaterThanOrEqual(2);
    expect(off.worker.parallel).toMatchObject({ stopped: 'resolved', reports: 1 });
    for (const p of [on.page, off.page]) {
      expect(p.threaded).toBe(false);
      expect(p.reason).toMatch(/main thread/);
      expect(p.hullVersions).toBeGreaterThan(100);
    }
  }, 180_000);
});

// The pages' responsiveness in headless Chromium (software WebGL: SwiftShader), as figures (a
// probe, not a test). On an N-point OnSphere history with every version kept (PTRI_PROBE_N,
// default 500,000), built in the page:
//   - far jumps on the timeline: click to drawn (the patch applied and a frame rendered), and the
//     page's own main-thread work per jump (applying the patch and the panels);
//   - a scrub (300 moves, small and far): long tasks over 100 ms on the main thread, frame times;
//   - forks: click to the fork's first own step drawn, from the middle and the last version, at
//     PTRI_PROBE_FORK_N (default 20,000 and 200,000 points) and from the big history's last;
// and on the terrain page, 30 quick level-of-detail moves: the last one shown.
// Prints one JSON line per part and a table; the bars are in the README.
import { chromium } from 'playwright-core';
import { createServer } from 'vite';

const n = Number(process.env.PTRI_PROBE_N ?? 500000);
const forkSizes = (process.env.PTRI_PROBE_FORK_N ?? '20000,200000').split(',').map(Number);
const server = await createServer({ configFile: new URL('../vite.config.ts', import.meta.url).pathname, server: { port: 5198, strictPort: false }, logLevel: 'error' });
await server.listen();
const base = server.resolvedUrls.local[0];
const browser = await chromium.launch({
  executablePath: process.env.PTRI_CHROMIUM ?? '/usr/bin/chromium',
  args: ['--headless', '--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run', '--disable-background-networking', '--disable-component-update', '--disable-sync', '--use-angle=swiftshader', '--enable-unsafe-swiftshader', '--js-flags=--max-old-space-size=4096'],
});
const rows = [];
const q = (a, p) => {
  const t = [...a].sort((x, y) => x - y);
  return t.length ? t[Math.min(t.length - 1, Math.floor(p * t.length))] : NaN;
};
const fmt = (x) => (Number.isFinite(x) ? x.toFixed(0) : 'n/a');

async function hullPage(points) {
  const page = await browser.newPage({ viewport: { width: 1280, height: 800 } });
  page.on('pageerror', (e) => console.error('page error:', String(e)));
  await page.addInitScript(() => {
    window.__longTasks = [];
    new PerformanceObserver((l) => {
      for (const e of l.getEntries()) window.__longTasks.push({ start: e.startTime, ms: e.duration });
    }).observe({ type: 'longtask', buffered: true });
  });
  const t0 = Date.now();
  // probe: each frame's "drawn" waits for its pixels (a one-pixel read in the render worker), so a
  // jump's time includes the software rasterizer's, not only the commands sent
  await page.goto(`${base}?dist=on-sphere&n=${points}&seed=1&probe`);
  await page.waitForFunction(() => window.ptriView?.settled() && document.body.dataset.state === 'ready', undefined, { timeout: 900_000, polling: 500 });
  return { page, buildMs: Date.now() - t0 };
}

/** Jumps to `step` as a drag of the timeline does; ms until the version is drawn, and the main-thread work. */
async function jump(page, step) {
  return page.evaluate(async (step) => {
    const tl = document.querySelector('[data-testid="timeline"]');
    const v = window.ptriView;
    const applied0 = v.timings.apply.length;
    const t0 = performance.now();
    tl.value = String(step);
    tl.dispatchEvent(new Event('input'));
    const input = performance.now() - t0;
    await new Promise((resolve) => {
      const poll = () => (v.shown()?.step === step && v.settled() ? resolve() : setTimeout(poll, 1));
      poll();
    });
    const applied = performance.now() - t0;
    // drawn: the drawing (in its worker) has rendered the frame with this version
    await new Promise((resolve) => {
      const poll = () => (v.onScreen() ? resolve() : setTimeout(poll, 1));
      poll();
    });
    const work = v.timings.apply.slice(applied0).reduce((a, b) => a + b, 0) + input;
    return { ms: performance.now() - t0, applied, work };
  }, step);
}

/** Clicks Fork here: ms until the fork's first own step is in the page's buffers, and drawn. */
async function forkTimed(page) {
  return page.evaluate(async () => {
    const v = window.ptriView;
    const before = v.timings.forks.length;
    const poll = (ok) => new Promise((resolve) => {
      const go = () => (ok() ? resolve() : setTimeout(go, 1));
      go();
    });
    const t0 = performance.now();
    document.querySelector('[data-testid="fork"]').click();
    await poll(() => v.timings.forks.length > before);
    const applied = performance.now() - t0;
    await poll(() => v.onScreen());
    return { applied, drawn: performance.now() - t0 };
  });
}

/** Shows step `at`, then forks there adding `k` new samples of the sphere: timed as forkTimed. */
async function forkAt(page, at, k) {
  await page.evaluate((at) => {
    const tl = document.querySelector('[data-testid="timeline"]');
    tl.value = String(at);
    tl.dispatchEvent(new Event('input'));
  }, at);
  await page.waitForFunction((at) => window.ptriView.shown()?.step === at && window.ptriView.settled(), at);
  await page.fill('[data-testid="fork-n"]', String(k));
  await page.fill('[data-testid="fork-scale"]', '1');
  return forkTimed(page);
}

// --- the big history: far jumps, a scrub, a fork ---------------------------------------------------
{
  const { page, buildMs } = await hullPage(n);
  const max = Number(await page.getAttribute('[data-testid="timeline"]', 'max'));
  const jumps = [];
  let s = 12345;
  for (let i = 0; i < 12; i++) {
    s = (s * 1103515245 + 12345) >>> 0;
    // alternate halves so every jump is far (a quarter of the history at least)
    const step = i % 2 ? Math.floor(max / 2) + (s % Math.floor(max / 2)) : s % Math.floor(max / 4);
    jumps.push(await jump(page, step));
  }
  const jumpMs = jumps.map((j) => j.ms);
  const appliedMs = jumps.map((j) => j.applied);
  const work = jumps.map((j) => j.work);
  // a scrub: small moves mostly, a far jump now and then, one move a frame
  const scrub = await page.evaluate(async (max) => {
    const tl = document.querySelector('[data-testid="timeline"]');
    const scene = window.ptriScene;
    const frame = () => new Promise((r) => requestAnimationFrame(() => r()));
    await frame();
    scene.frameTimes.length = 0;
    const since = performance.now();
    let s = 777;
    for (let i = 0; i < 300; i++) {
      s = (s * 1103515245 + 12345) >>> 0;
      const cur = Number(tl.value);
      const next = i % 25 === 0 ? s % (max + 1) : Math.max(0, Math.min(max, cur + ((s % 401) - 200)));
      tl.value = String(next);
      tl.dispatchEvent(new Event('input'));
      await frame();
    }
    await new Promise((resolve) => {
      const poll = () => (window.ptriView.settled() ? resolve() : setTimeout(poll, 5));
      poll();
    });
    const long = window.__longTasks.filter((t) => t.start >= since);
    return { frameTimes: [...scene.frameTimes], longTasks: long.length, over100: long.filter((t) => t.ms > 100).length, longest: Math.max(0, ...long.map((t) => t.ms)) };
  }, max);
  // a fork of the last version: +2,000 points on the sphere
  const forkMs = await forkAt(page, max, 2000);
  const row = {
    part: 'hull',
    n,
    versions: max + 1,
    buildMs,
    farJumpAppliedMedianMs: q(appliedMs, 0.5),
    farJumpAppliedMaxMs: Math.max(...appliedMs),
    farJumpMedianMs: q(jumpMs, 0.5),
    farJumpMaxMs: Math.max(...jumpMs),
    mainThreadPerJumpMedianMs: q(work, 0.5),
    mainThreadPerJumpMaxMs: Math.max(...work),
    scrubLongTasksOver50: scrub.longTasks,
    scrubLongTasksOver100: scrub.over100,
    scrubLongestTaskMs: scrub.longest,
    scrubFrameMedianMs: q(scrub.frameTimes, 0.5),
    scrubFrameP95Ms: q(scrub.frameTimes, 0.95),
    forkFirstStepAppliedMs: forkMs.applied,
    forkFirstStepMs: forkMs.drawn,
  };
  console.log(JSON.stringify(row));
  rows.push(row);
  await page.close();
}

// --- forks at other sizes -------------------------------------------------------------------------------
for (const forkSmall of forkSizes) {
  const { page } = await hullPage(forkSmall);
  const max = Number(await page.getAttribute('[data-testid="timeline"]', 'max'));
  const out = [];
  for (const at of [Math.floor(max / 2), max]) {
    out.push(await forkAt(page, at, 200));
    await page.waitForFunction(() => window.ptriView.settled(), undefined, { timeout: 300_000 });
    await page.click('[data-testid="futures"] li:nth-child(1) span');
    await page.waitForFunction(() => window.ptriView.settled());
  }
  const row = { part: 'fork', n: forkSmall, forkMidFirstStepMs: out[0].drawn, forkLastFirstStepMs: out[1].drawn, forkMidAppliedMs: out[0].applied, forkLastAppliedMs: out[1].applied };
  console.log(JSON.stringify(row));
  rows.push(row);
  await page.close();
}

// --- the terrain page: 30 quick level-of-detail moves ---------------------------------------------------
{
  const page = await browser.newPage({ viewport: { width: 1280, height: 800 } });
  await page.goto(`${base}terrain.html?dem=jacksboro.asc&err=0.5&max=200000`);
  await page.waitForFunction(() => document.body.dataset.state === 'ready', undefined, { timeout: 300_000 });
  const max = Number(await page.getAttribute('[data-testid="lod"]', 'max'));
  const r = await page.evaluate(async (max) => {
    const el = document.querySelector('[data-testid="lod"]');
    const made = window.ptriView.meshRequests();
    const t0 = performance.now();
    let last = 0;
    for (let i = 0; i < 30; i++) {
      last = Math.floor(((i + 1) / 31) * max);
      el.value = String(last);
      el.dispatchEvent(new Event('input'));
      await new Promise((r) => setTimeout(r, 16)); // a quick drag: a move a frame
    }
    const moved = performance.now();
    await new Promise((resolve) => {
      const poll = () => (document.body.dataset.shown === String(last) ? resolve() : setTimeout(poll, 2));
      poll();
    });
    await new Promise((r) => requestAnimationFrame(() => r()));
    return { lastShownMs: performance.now() - moved, dragMs: moved - t0, meshes: window.ptriView.meshRequests() - made };
  }, max);
  const row = { part: 'terrain', versions: max + 1, moves: 30, ...r };
  console.log(JSON.stringify(row));
  rows.push(row);
  await page.close();
}

const h = rows.find((r) => r.part === 'hull');
const forks = rows.filter((r) => r.part === 'fork');
const t = rows.find((r) => r.part === 'terrain');
console.log(`
| what (headless Chromium, SwiftShader, this machine) | figure | bar |
|---|---:|---:|
| ${h.n} OnSphere, every version kept: built in the page | ${fmt(h.buildMs)} ms (${h.versions} versions) | |
| far jump, click to the version in the page's buffers (median / max of 12) | ${fmt(h.farJumpAppliedMedianMs)} / ${fmt(h.farJumpAppliedMaxMs)} ms | |
| far jump, click to drawn (the frame with it rendered; median / max of 12) | ${fmt(h.farJumpMedianMs)} / ${fmt(h.farJumpMaxMs)} ms | ≤ 500 ms |
| the page's main-thread work per far jump (median / max) | ${fmt(h.mainThreadPerJumpMedianMs)} / ${fmt(h.mainThreadPerJumpMaxMs)} ms | ≤ 50 ms |
| scrub of 300 moves: tasks over 50 ms / over 100 ms, the longest | ${h.scrubLongTasksOver50} / ${h.scrubLongTasksOver100} (longest ${fmt(h.scrubLongestTaskMs)} ms) | none over 100 ms |
| scrub frame time (median / p95) | ${fmt(h.scrubFrameMedianMs)} / ${fmt(h.scrubFrameP95Ms)} ms | |
| fork of the last version, +2000 points: first step in the buffers / drawn | ${fmt(h.forkFirstStepAppliedMs)} / ${fmt(h.forkFirstStepMs)} ms | |
${forks.map((f) => `| ${f.n} points, +200: fork at the middle / the last version, first step drawn (in the buffers) | ${fmt(f.forkMidFirstStepMs)} / ${fmt(f.forkLastFirstStepMs)} ms (${fmt(f.forkMidAppliedMs)} / ${fmt(f.forkLastAppliedMs)}) | ≤ 500 ms |`).join('\n')}
| terrain (${t.versions} versions): 30 quick moves, the last shown after the drag | ${fmt(t.lastShownMs)} ms (${t.meshes} meshes made) | ≤ 1000 ms |`);
await browser.close();
await server.close();

// The three pages in real headless Chromium (Debian's, driven by playwright-core), each test on a
// page of its own (so any one runs alone): what a person does — build, scrub, step in halves, fork,
// split, export, files, bad input, a phone — checked against the library run in Node, and a random
// sequence of the hull page's controls that must leave no error and a page that agrees with itself;
// and the production build served by a plain HTTP server. Screenshots go to test-results/.
import { existsSync, mkdirSync, readFileSync, writeFileSync } from 'node:fs';
import { fileURLToPath } from 'node:url';
import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import { chromium, type Browser, type BrowserContextOptions, type Page } from 'playwright-core';
import { PNG } from 'pngjs';
import { build, createServer, type ViteDevServer } from 'vite';
import { canon } from './faces';
import { serveDir } from './serve-static';
import { buildDelaunay, buildHull, buildTerrain, decodeDem, delaunayPoints, exportHull, init, loadDelaunay, loadHistories, loadTerrain, points, type History } from '../js/index.js';

const root = fileURLToPath(new URL('..', import.meta.url));
const shots = `${root}test-results`;
const CHROMIUM = process.env.PTRI_CHROMIUM ?? '/usr/bin/chromium';
const have = existsSync(CHROMIUM);
// without Chromium these tests fail (`npm test` installs it) unless the run says they may skip
const allowSkip = process.env.PTRI_ALLOW_SKIP === '1';
if (!have && allowSkip) console.warn(`skipped: no Chromium at ${CHROMIUM} (PTRI_ALLOW_SKIP=1)`);
let server: ViteDevServer;
let browser: Browser;
let url = '';
const PHONE: BrowserContextOptions = { viewport: { width: 390, height: 844 }, isMobile: true, hasTouch: true, deviceScaleFactor: 2 };

beforeAll(async () => {
  if (!have && allowSkip) return;
  mkdirSync(shots, { recursive: true });
  await init();
  server = await createServer({ configFile: `${root}vite.config.ts`, server: { port: 5199, strictPort: false }, logLevel: 'error' });
  await server.listen();
  url = server.resolvedUrls!.local[0];
  browser = await chromium.launch({
    executablePath: CHROMIUM,
    args: ['--headless', '--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run', '--disable-background-networking', '--disable-component-update', '--disable-sync', '--use-angle=swiftshader', '--enable-unsafe-swiftshader'],
  });
}, 120_000);

afterAll(async () => {
  await browser?.close();
  await server?.close();
});

/** A fresh page (a context of its own) at `path`, collecting console errors and page errors. */
/** What clicking `selector` on `page` downloads: its suggested name and its bytes. */
async function downloaded(page: Page, selector: string): Promise<{ name: string; bytes: Buffer }> {
  const [dl] = await Promise.all([page.waitForEvent('download'), page.click(selector)]);
  const chunks: Buffer[] = [];
  for await (const ch of (await dl.createReadStream())!) chunks.push(ch as Buffer);
  return { name: dl.suggestedFilename(), bytes: Buffer.concat(chunks) };
}

async function open(path = '', options: BrowserContextOptions = { viewport: { width: 1400, height: 850 } }): Promise<{ page: Page; problems: string[] }> {
  const ctx = await browser.newContext({ acceptDownloads: true, ...options });
  const page = await ctx.newPage();
  const problems: string[] = [];
  page.on('console', (m) => {
    if (m.type() === 'error') problems.push(m.text());
  });
  page.on('pageerror', (e) => problems.push(String(e)));
  await page.goto(url + path);
  return { page, problems };
}

type View = {
  faces: () => number[];
  drawn: () => number;
  colours: (v?: number) => number[];
  states: (v?: number) => number[];
  shown: (v?: number) => { local: number; step: number; phase: string } | null;
  settled: () => boolean;
  check: () => string[];
  timings: { jumps: number[]; forks: number[] };
};
/** Runs `f` on the page's test hooks (`window.ptriView`). */
const view = <T>(page: Page, f: (v: View) => T) => page.evaluate(`(${f.toString()})(window.ptriView)`) as Promise<T>;
const settled = (page: Page, timeout = 120_000) => page.waitForFunction(() => (window as unknown as { ptriView: View }).ptriView.settled(), undefined, { timeout });


/** Moves the timeline as a person drags it, and waits for the view to show that step. */
async function scrubTo(page: Page, k: number): Promise<void> {
  await page.$eval('[data-testid="timeline"]', (el, v) => {
    (el as HTMLInputElement).value = String(v);
    el.dispatchEvent(new Event('input'));
  }, k);
  try {
    await page.waitForFunction((v) => (window as unknown as { ptriView: View }).ptriView.shown()?.step === v, k, { timeout: 60_000 });
  } catch (e) {
    throw new Error(`step ${k} not shown: ${await page.evaluate('JSON.stringify(window.ptriView.debug())')}`, { cause: e });
  }
  await settled(page);
}

/** The drawn faces (and point states, for the same point set) are the library's for version `k`. */
async function showsVersion(page: Page, lib: History, k: number, samePoints = true): Promise<void> {
  const { faces, drawn, states } = await view(page, (v) => ({ faces: v.faces(), drawn: v.drawn(), states: v.states() }));
  const s = lib.snapshot(k);
  expect(drawn).toBe(s.indices.length);
  expect(canon(faces)).toEqual(canon(s.indices));
  if (samePoints) expect(states).toEqual(Array.from(s.states));
  expect(Number(await page.textContent('[data-testid="face-count"]'))).toBe(s.faceCount);
}

/** Pixels of the main view whose colour is close to `rgb`. */
async function pixels(page: Page, rgb: [number, number, number], testid = 'view'): Promise<number> {
  const png = PNG.sync.read(await page.locator(`[data-testid="${testid}"]`).screenshot());
  let n = 0;
  for (let i = 0; i < png.data.length; i += 4) {
    if (Math.abs(png.data[i] - rgb[0]) + Math.abs(png.data[i + 1] - rgb[1]) + Math.abs(png.data[i + 2] - rgb[2]) < 90) n++;
  }
  return n;
}

/** [`pixels`] once `ok` holds of them, or when `ms` have passed (a loaded machine draws late). */
async function pixelsOnce(page: Page, rgb: [number, number, number], ok: (n: number) => boolean, ms = 15_000): Promise<number> {
  const end = Date.now() + ms;
  let n = await pixels(page, rgb);
  while (!ok(n) && Date.now() < end) {
    await page.waitForTimeout(200);
    n = await pixels(page, rgb);
  }
  return n;
}

describe.skipIf(!have && allowSkip)('the hull explorer in Chromium', () => {
  it('opens on a small build, landing on an early step in two halves with its lit faces on screen', async () => {
    const { page, problems } = await open();
    await page.waitForFunction(() => document.body.dataset.wasm === 'ready', undefined, { timeout: 60_000 });
    expect(await page.textContent('[data-testid="wasm-status"]')).toBe('ready');
    await settled(page);
    const shown = (await view(page, (v) => v.shown()))!;
    expect(shown.phase).toBe('lit');
    expect(shown.step).toBeGreaterThan(0);
    expect(await page.textContent('[data-testid="caption"]')).toMatch(/^Step \d+, before: the light source/);
    expect(await page.isVisible('[data-testid="hint"]')).toBe(true);
    await page.waitForTimeout(400);
    await page.screenshot({ path: `${shots}/hull-opened.png` });
    // the lit faces are drawn (red), and after the step the tent (green) replaces them
    const red: [number, number, number] = [255, 77, 77];
    const green: [number, number, number] = [68, 221, 102];
    const redLit = await pixelsOnce(page, red, (n) => n > 2000);
    const greenLit = await pixels(page, green);
    await page.keyboard.press('ArrowRight');
    await page.waitForFunction(() => (window as unknown as { ptriView: View }).ptriView.shown()?.phase === 'tent');
    expect(await page.textContent('[data-testid="caption"]')).toMatch(/^Step \d+, after: the \d+ lit faces? (is|are) replaced by a tent/);
    const redTent = await pixelsOnce(page, red, (n) => redLit - n > 2000);
    const greenTent = await pixelsOnce(page, green, (n) => n - greenLit > 1000);
    expect(redLit - redTent, `red ${redLit} -> ${redTent}`).toBeGreaterThan(2000);
    expect(greenTent - greenLit, `green ${greenLit} -> ${greenTent}`).toBeGreaterThan(1000);
    expect(problems).toEqual([]);
    await page.context().close();
  }, 120_000);

  it('builds 20K and shows the library version at every step asked, far and near', async () => {
    const lib = buildHull(points('on-sphere', 20000, 1), { seed: 1 });
    const { page, problems } = await open('?dist=on-sphere&n=20000&seed=1');
    await settled(page);
    const max = Number(await page.getAttribute('[data-testid="timeline"]', 'max'));
    expect(max).toBe(lib.length - 1);
    expect(Number(await page.textContent('[data-testid="step"]'))).toBe(max); // a build lands on its hull
    for (const k of [0, 1, 37, 1000, 12345, max, 250, 251, 249, 3000]) {
      await scrubTo(page, k);
      await showsVersion(page, lib, k);
    }
    // each point coloured by its state: on the hull white, pending tinted, inside grey
    const c = await view(page, (v) => v.colours());
    const s = lib.snapshot(3000).states;
    for (let i = 0; i < s.length; i += 97) {
      const rgb = [c[3 * i], c[3 * i + 1], c[3 * i + 2]];
      if (s[i] === 1) expect(rgb).toEqual([255, 255, 255]);
      else if (s[i] === 0) expect(rgb).not.toEqual([255, 255, 255]);
    }
    expect(await view(page, (v) => v.check())).toEqual([]);
    await page.screenshot({ path: `${shots}/hull-step-3000.png` });
    expect(problems).toEqual([]);
    lib.free();
    await page.context().close();
  }, 240_000);

  it('exports the shown version straight after a build, byte for byte the library file', async () => {
    const lib = buildHull(points('in-ball', 3000, 4), { seed: 4 });
    const { page, problems } = await open('?dist=in-ball&n=3000&seed=4');
    await settled(page);
    for (const format of ['obj', 'ply', 'stl'] as const) {
      const dl = await downloaded(page, `[data-testid="export-${format}"]`);
      const text = dl.bytes.toString('utf8');
      expect(text).toBe(exportHull(lib.points, lib.snapshot(lib.length - 1).indices, format));
      expect(dl.name).toMatch(new RegExp(`step-${lib.length - 1}\\.${format}$`));
    }
    expect(await page.textContent('[data-testid="error"]')).toBe('');
    expect(problems).toEqual([]);
    lib.free();
    await page.context().close();
  }, 120_000);

  it('saves a 200K history with a fork (and its root compactly) and reopens it in a fresh page, from the file input and from a link, scrubbing at once', async () => {
    const n = 200_000;
    const lib = buildHull(points('on-sphere', n, 1), { seed: 1 });
    const { page, problems } = await open(`?dist=on-sphere&n=${n}&seed=1`);
    const t0 = Date.now();
    await settled(page, 240_000);
    const buildMs = Date.now() - t0;
    // the dev server isolates the page: the worker built on two threads, word for word the library's
    expect(await page.evaluate(() => document.body.dataset.threads)).toBe('2');
    expect(await page.textContent('[data-testid="build-info"]')).toMatch(/versions, .* MiB, built in [\d.]+ s on 2 threads$/);
    // the same far jumps on the built history, for the figure beside the opened one's
    const tb = Date.now();
    for (const k of [lib.length - 1, 3, 150_000, 4321, 99_999]) await scrubTo(page, k);
    const builtJumps = Date.now() - tb;
    // the root alone, compactly: its points, options and one bit per plane-side test
    const cdl = await downloaded(page, '[data-testid="save-compact"]');
    const compactBytes = cdl.bytes;
    expect(cdl.name).toMatch(/-compact\.ptrih$/);
    expect(await page.textContent('[data-testid="history-status"]')).toMatch(/^saved the root build compactly \(\d+\.\d MB\)$/);
    const compactFile = `${shots}/explorer-${n}-compact.ptrih`;
    writeFileSync(compactFile, compactBytes);
    await scrubTo(page, 5000);
    await page.fill('[data-testid="fork-n"]', '300');
    await page.click('[data-testid="fork"]');
    await page.waitForFunction(() => document.querySelectorAll('[data-testid="futures"] li').length === 2, undefined, { timeout: 60_000 });
    await page.waitForFunction(() => document.body.dataset.state === 'ready', undefined, { timeout: 120_000 });
    const dl = await downloaded(page, '[data-testid="save-history"]');
    const bytes = dl.bytes;
    expect(dl.name).toMatch(/\.ptrih$/);
    expect(await page.textContent('[data-testid="history-status"]')).toMatch(/^saved 2 futures/);
    // the file, read by the library in Node: the page's two futures, the root the library's build
    const [root, fork] = loadHistories(new Uint8Array(bytes));
    expect(root.length).toBe(lib.length);
    expect(fork.parent).toEqual({ id: root.id, step: 5000 });
    for (const k of [0, 777, 5000, lib.length - 1]) expect(canon(root.snapshot(k).indices)).toEqual(canon(lib.snapshot(k).indices));
    await page.context().close();
    const file = `${shots}/explorer-${n}.ptrih`;
    writeFileSync(file, bytes);
    // the compact file holds the root in a small part of the full file's bytes
    expect(compactBytes.length * 20).toBeLessThan(bytes.length);
    // a fresh page opens it from the file input: every version there, nothing rebuilt
    for (const how of ['file input', 'link', 'compact file'] as const) {
      const fresh = how === 'link' ? await open(`?history=/@fs${file}&step=4321`) : await open('?dist=in-ball&n=500&seed=2');
      if (how !== 'link') {
        await settled(fresh.page);
        await fresh.page.setInputFiles('[data-testid="file-input"]', how === 'compact file' ? compactFile : file);
      }
      const t1 = Date.now();
      await fresh.page.waitForFunction(() => document.body.dataset.opened !== undefined, undefined, { timeout: 120_000 });
      await settled(fresh.page);
      const openMs = Date.now() - t1;
      expect(await fresh.page.textContent('[data-testid="history-status"]')).toMatch(
        how === 'compact file' ? /^opened .*: one future, \d+ versions, replayed in \d+ ms$/ : /^opened .*: 2 futures, \d+ versions, read in \d+ ms$/,
      );
      expect(await fresh.page.$$eval('[data-testid="futures"] li', (li) => li.length)).toBe(how === 'compact file' ? 1 : 2);
      expect(await fresh.page.textContent('[data-testid="build-info"]')).toMatch(/versions, .* MiB, read from a saved history$/);
      const max = Number(await fresh.page.getAttribute('[data-testid="timeline"]', 'max'));
      expect(max).toBe(lib.length - 1);
      // a link lands on its step; the file input on the last version
      expect(Number(await fresh.page.textContent('[data-testid="step"]'))).toBe(how === 'link' ? 4321 : max);
      const each: number[] = [];
      for (const k of [max, 3, 150_000, 4321, 99_999]) {
        const tj = Date.now();
        await scrubTo(fresh.page, k);
        each.push(Date.now() - tj);
        await showsVersion(fresh.page, lib, k);
      }
      const status = await fresh.page.textContent('[data-testid="history-status"]');
      console.log(`explorer, ${n} points: built in ${buildMs} ms; opened (${how}) in ${openMs} ms (${status}); five far jumps shown in ${each.reduce((a, b) => a + b)} ms (${each.join(', ')}; on the built history: ${builtJumps} ms)`);
      if (how === 'link') expect(new URL(fresh.page.url()).searchParams.get('history')).toBe(`/@fs${file}`);
      expect(await view(fresh.page, (v) => v.check())).toEqual([]);
      expect(fresh.problems).toEqual([]);
      await fresh.page.context().close();
    }
    // a damaged file is named, and the futures shown stay
    const bad = await open('?dist=in-ball&n=500&seed=2');
    await settled(bad.page);
    const damaged = Buffer.from(bytes.subarray(0, 4096));
    await bad.page.setInputFiles('[data-testid="file-input"]', { name: 'cut.ptrih', mimeType: 'application/octet-stream', buffer: damaged });
    await bad.page.waitForFunction(() => (document.querySelector('[data-testid="error"]')?.textContent ?? '') !== '', undefined, { timeout: 30_000 });
    expect(await bad.page.textContent('[data-testid="error"]')).toMatch(/^cut\.ptrih: truncated history file: 4096 bytes/);
    expect(await bad.page.textContent('[data-testid="history-status"]')).toBe('');
    expect(Number(await bad.page.getAttribute('[data-testid="timeline"]', 'max'))).toBeGreaterThan(0);
    expect(problems).toEqual([]);
    await bad.page.context().close();
    for (const h of [lib, root, fork]) h.free();
  }, 600_000);

  it('refuses a bad n with a styled message and keeps every control working', async () => {
    const { page, problems } = await open('?dist=on-sphere&n=2000&seed=1');
    await settled(page);
    for (const bad of ['3', '', '2.5', '9999999']) {
      await page.fill('[data-testid="n"]', bad);
      await page.click('[data-testid="build"]');
      expect(await page.textContent('[data-testid="error"]')).toContain('n must be a whole number from 4 to 2,000,000');
      expect(await page.getAttribute('[data-testid="error"]', 'class')).toContain('error');
    }
    // the old history is intact and answers: scrub, step, fork, switch
    await scrubTo(page, 500);
    await page.keyboard.press('ArrowRight');
    await page.waitForFunction(() => (window as unknown as { ptriView: View }).ptriView.shown()?.phase === 'lit');
    await page.fill('[data-testid="fork-n"]', '50');
    await page.click('[data-testid="fork"]');
    await page.waitForFunction(() => document.querySelectorAll('[data-testid="futures"] li').length === 2, undefined, { timeout: 60_000 });
    await settled(page);
    await page.click('[data-testid="futures"] li:nth-child(1)');
    await settled(page);
    await page.click('[data-testid="futures"] li:nth-child(2)');
    await settled(page);
    expect(await view(page, (v) => v.check())).toEqual([]);
    expect(problems).toEqual([]);
    await page.context().close();
  }, 120_000);

  it('reads files: a bad line, two points, coplanar points, a good file, and a link that carries it', async () => {
    const { page, problems } = await open('?dist=on-sphere&n=500&seed=1');
    await settled(page);
    const load = async (name: string, text: string) => {
      await page.setInputFiles('[data-testid="file-input"]', { name, mimeType: 'text/plain', buffer: Buffer.from(text) });
      await page.waitForFunction(() => document.body.dataset.state !== 'building');
      await page.waitForFunction(() => document.body.dataset.state === 'error' || (window as unknown as { ptriView: View }).ptriView.settled());
    };
    await load('bad.txt', '1 2 3\n4 five 6\n');
    expect(await page.textContent('[data-testid="error"]')).toBe("bad.txt: line 2: 'five' is not a number");
    await load('two.txt', '0 0 0\n1 1 1\n');
    expect(await page.textContent('[data-testid="error"]')).toMatch(/^two\.txt: these 2 points are collinear: their hull is a segment/);
    await load('flat.txt', '0 0 0\n1 0 0\n0 1 0\n1 1 0\n0.5 0.5 0\n');
    expect(await page.textContent('[data-testid="error"]')).toBe(
      'flat.txt: these 5 points are coplanar: their hull is a flat polygon with 4 corners, not a solid (a 3D hull needs 4 points off one plane)',
    );
    expect(await page.getAttribute('[data-testid="error"]', 'class')).toContain('error');
    await page.screenshot({ path: `${shots}/hull-coplanar-file.png` });
    // the sphere is still there, and still answers
    await scrubTo(page, 100);
    await load('cube.txt', '3\n9\n0 0 0\n1 0 0\n0 1 0\n1 1 0\n0 0 1\n1 0 1\n0 1 1\n1 1 1\n0.5 0.5 0.5\n');
    expect(await page.textContent('[data-testid="error"]')).toBe('');
    expect(Number(await page.textContent('[data-testid="face-count"]'))).toBe(12);
    await page.waitForFunction(() => location.search.includes('file=cube.txt') && location.hash.includes('pts='));
    const link = page.url();
    expect(link).not.toContain('dist=');
    const other = await open(link.slice(url.length));
    await settled(other.page);
    expect(Number(await other.page.textContent('[data-testid="face-count"]'))).toBe(12);
    expect(await other.page.textContent('[data-testid="futures"]')).toContain('root (cube.txt)');
    await other.page.context().close();
    // a link to a file too large to carry says so instead of building something else
    const big = await open('?file=scan.xyz&seed=1&step=5');
    await big.page.waitForFunction(() => document.querySelector('[data-testid="error"]')!.textContent!.length > 0);
    expect(await big.page.textContent('[data-testid="error"]')).toContain('made from the file scan.xyz');
    expect(await big.page.getAttribute('[data-testid="error"]', 'class')).toContain('notice');
    await big.page.context().close();
    expect(problems).toEqual([]);
    await page.context().close();
  }, 120_000);

  it('forks a future that shares the past, shows it at once, and splits the view on and off without moving the layout', async () => {
    const lib = buildHull(points('on-sphere', 20000, 1), { seed: 1 });
    const { page, problems } = await open('?dist=on-sphere&n=20000&seed=1');
    await settled(page);
    const layout = async () =>
      page.evaluate(() => {
        const r = (s: string) => document.querySelector(s)!.getBoundingClientRect();
        return { views: r('#views').height, timeline: r('[data-testid="timeline"]').bottom, window: innerHeight };
      });
    const before = await layout();
    await scrubTo(page, 2000);
    await page.fill('[data-testid="fork-n"]', '300');
    await page.click('[data-testid="fork"]');
    await page.waitForFunction(() => document.querySelectorAll('[data-testid="futures"] li').length === 2, undefined, { timeout: 60_000 });
    await settled(page);
    const items = await page.$$eval('[data-testid="futures"] li', (li) => li.map((x) => x.textContent ?? ''));
    expect(items[1]).toContain('fork @2000: +300 points');
    expect(items[0]).toContain(`${lib.snapshot(lib.length - 1).faceCount} faces`);
    // it lands on its first own step, in two halves
    const s = (await view(page, (v) => v.shown()))!;
    expect([s.step, s.phase]).toEqual([2001, 'lit']);
    // the fork shares the past: at step 2000 both show the library's faces
    await scrubTo(page, 2000);
    await showsVersion(page, lib, 2000, false);
    await page.click('[data-testid="futures"] li:nth-child(1)');
    await settled(page);
    await showsVersion(page, lib, 2000);
    // the split view: the fork on the right, coloured, labelled, the same step
    await page.check('[data-testid="split"]');
    await settled(page);
    await scrubTo(page, 2100);
    expect(await page.isVisible('[data-testid="view2"]')).toBe(true);
    expect(await page.textContent('[data-testid="label1"]')).toMatch(/^right: #\d+ fork @2000 · step 2100/);
    expect(await page.textContent('[data-testid="label0"]')).toMatch(/^main: #\d+ root · step 2100/);
    const right = await view(page, (v) => v.colours(1));
    expect(new Set(right.filter((_, i) => i % 3 === 0)).size).toBeGreaterThan(5);
    await page.screenshot({ path: `${shots}/hull-split.png` });
    await page.uncheck('[data-testid="split"]');
    await settled(page);
    const after = await layout();
    expect(Math.abs(after.views - before.views)).toBeLessThan(3);
    expect(after.timeline).toBeLessThanOrEqual(after.window);
    expect(await view(page, (v) => v.check())).toEqual([]);
    expect(problems).toEqual([]);
    lib.free();
    await page.context().close();
  }, 240_000);

  it('edits pending points with the pointer (on the side in view) and shares futures by link', async () => {
    const { page, problems } = await open('?dist=on-sphere&n=20000&seed=1');
    await settled(page);
    await scrubTo(page, 400);
    const box = (await page.locator('[data-testid="view"]').boundingBox())!;
    const [cx, cy] = [box.x + box.width / 2, box.y + box.height / 2];
    await page.keyboard.down('Shift');
    await page.mouse.move(cx - 60, cy - 60);
    await page.mouse.down();
    await page.mouse.move(cx + 60, cy + 60, { steps: 5 });
    await page.mouse.up();
    await page.keyboard.up('Shift');
    const edits = (await page.textContent('[data-testid="edits"]'))!;
    const m = /^(\d+) to delete/.exec(edits);
    expect(m, edits).not.toBeNull();
    const k = Number(m![1]);
    expect(k).toBeGreaterThan(0);
    // only the near side: of the pending points whose projection falls in the box, about half
    // are on the far side of the sphere, and none of those is marked
    const inBox = await page.evaluate(
      ([x0, y0, x1, y1]) => {
        const s = (window as unknown as { ptriScene: { camera: import('three').PerspectiveCamera; positions: Float32Array } }).ptriScene;
        const states = (window as unknown as { ptriView: View }).ptriView.states();
        const c = document.querySelector('[data-testid="view"]')!;
        const r = c.getBoundingClientRect();
        const e = s.camera.matrixWorldInverse.elements;
        const pm = s.camera.projectionMatrix.elements;
        let n = 0;
        for (let i = 0; i < states.length; i++) {
          if (states[i] !== 0) continue;
          const [x, y, z] = [s.positions[3 * i], s.positions[3 * i + 1], s.positions[3 * i + 2]];
          // view then projection (column-major matrices)
          const vx = e[0] * x + e[4] * y + e[8] * z + e[12];
          const vy = e[1] * x + e[5] * y + e[9] * z + e[13];
          const vz = e[2] * x + e[6] * y + e[10] * z + e[14];
          const cx = pm[0] * vx + pm[4] * vy + pm[8] * vz + pm[12];
          const cy = pm[1] * vx + pm[5] * vy + pm[9] * vz + pm[13];
          const cw = pm[3] * vx + pm[7] * vy + pm[11] * vz + pm[15];
          const sx = r.left + ((cx / cw + 1) / 2) * r.width;
          const sy = r.top + ((1 - cy / cw) / 2) * r.height;
          if (sx >= x0 && sx <= x1 && sy >= y0 && sy <= y1) n++;
        }
        return n;
      },
      [cx - 60, cy - 60, cx + 60, cy + 60],
    );
    expect(inBox).toBeGreaterThan(k);
    expect(k).toBeLessThan(0.75 * inBox);
    expect(k).toBeGreaterThan(0.25 * inBox);
    await page.fill('[data-testid="fork-n"]', '0');
    await page.click('[data-testid="fork"]');
    await page.waitForFunction(() => document.querySelectorAll('[data-testid="futures"] li').length === 2, undefined, { timeout: 60_000 });
    await settled(page);
    expect(await page.textContent('[data-testid="futures"] li:nth-child(2)')).toContain(`fork @400: -${k} points`);
    await scrubTo(page, 1500);
    const faces = Number(await page.textContent('[data-testid="face-count"]'));
    await page.waitForFunction(() => location.search.includes('forks=') && location.search.includes('step=1500'));
    const other = await open(page.url().slice(url.length));
    await other.page.waitForFunction(() => document.querySelectorAll('[data-testid="futures"] li').length === 2, undefined, { timeout: 120_000 });
    await settled(other.page);
    expect(await other.page.textContent('[data-testid="step"]')).toBe('1500');
    expect(Number(await other.page.textContent('[data-testid="face-count"]'))).toBe(faces);
    expect(other.problems).toEqual([]);
    await other.page.context().close();
    expect(problems).toEqual([]);
    await page.context().close();
  }, 300_000);

  it('survives random sequences of its controls: no page error, and a page that agrees with itself', async () => {
    const { page, problems } = await open('?dist=in-ball&n=1500&seed=2');
    await settled(page);
    let seed = Number(process.env.PTRI_RANDOM_SEED ?? 20261217);
    console.log(`random control sequence: PTRI_RANDOM_SEED=${seed} replays it`);
    const rnd = (n: number) => ((seed = (seed * 1103515245 + 12345) >>> 0) >>> 8) % n;
    const log: string[] = [];
    const actions: Record<string, () => Promise<void>> = {
      build: async () => {
        await page.selectOption('[data-testid="dist"]', ['on-sphere', 'in-ball', 'bord-heavy', 'eq-heavy', 'pol-heavy'][rnd(5)]);
        await page.fill('[data-testid="n"]', String(200 + rnd(3000)));
        await page.click('[data-testid="build"]');
      },
      badBuild: async () => {
        await page.fill('[data-testid="n"]', ['3', '-1', '0.5', ''][rnd(4)]);
        await page.click('[data-testid="build"]');
      },
      scrub: async () => {
        const max = Number(await page.getAttribute('[data-testid="timeline"]', 'max'));
        await page.$eval('[data-testid="timeline"]', (el, v) => {
          (el as HTMLInputElement).value = String(v);
          el.dispatchEvent(new Event('input'));
        }, rnd(max + 1));
      },
      keys: async () => {
        for (let i = rnd(4); i >= 0; i--) await page.keyboard.press(['ArrowRight', 'ArrowLeft', 'Shift+ArrowRight', 'Home', 'End'][rnd(5)]);
      },
      play: async () => {
        await page.selectOption('[data-testid="speed"]', ['0', '1', '10', '100'][rnd(4)]);
        await page.click('[data-testid="play"]');
        await page.waitForTimeout(150 + rnd(400));
        if ((await page.textContent('[data-testid="play"]')) !== '▶') await page.click('[data-testid="play"]');
      },
      fork: async () => {
        await page.fill('[data-testid="fork-n"]', String(rnd(60)));
        if (!(await page.isDisabled('[data-testid="fork"]'))) await page.click('[data-testid="fork"]');
      },
      future: async () => {
        const n = await page.locator('[data-testid="futures"] li').count();
        if (n) await page.click(`[data-testid="futures"] li:nth-child(${1 + rnd(n)}) span`);
      },
      split: async () => {
        if (await page.isChecked('[data-testid="split"]')) await page.uncheck('[data-testid="split"]');
        else await page.check('[data-testid="split"]');
      },
      right: async () => {
        const b = page.locator('[data-testid="futures"] .to-right');
        const n = await b.count();
        if (n) await b.nth(rnd(n)).click();
      },
      export: async () => {
        await page.click(`[data-testid="export-${['obj', 'ply', 'stl'][rnd(3)]}"]`);
      },
      file: async () => {
        const files = [
          ['t.txt', '0 0 0\n1 0 0\n0 1 0\n0 0 1\n0.2 0.2 0.2\n1 1 1\n'],
          ['bad.txt', '1 2\n'],
          ['flat.txt', '0 0 0\n1 0 0\n0 1 0\n1 1 0\n'],
        ];
        const [name, text] = files[rnd(files.length)];
        await page.setInputFiles('[data-testid="file-input"]', { name, mimeType: 'text/plain', buffer: Buffer.from(text) });
      },
      reload: async () => {
        await page.reload();
      },
    };
    // rounds of every action in a random order: each is tried after many others
    const names = Object.keys(actions);
    const order: string[] = [];
    for (let round = 0; round < 4; round++) {
      const r = [...names];
      for (let i = r.length - 1; i > 0; i--) {
        const j = rnd(i + 1);
        [r[i], r[j]] = [r[j], r[i]];
      }
      order.push(...r);
    }
    for (const a of order) {
      log.push(a);
      await actions[a]();
      try {
        await page.waitForFunction(() => (window as unknown as { ptriView?: View }).ptriView?.settled() && document.body.dataset.state !== 'idle', undefined, { timeout: 60_000 });
      } catch (e) {
        const state = await page.evaluate('JSON.stringify(window.ptriView?.debug())');
        throw new Error(`not settled after ${log.join(', ')}: ${state}`, { cause: e });
      }
      const bad = await view(page, (v) => v.check());
      expect(bad, `after ${log.join(', ')}`).toEqual([]);
      expect(problems, `after ${log.join(', ')}`).toEqual([]);
    }
    console.log(`the sequence: ${log.join(', ')}`);
    await page.context().close();
  }, 600_000);

  it('on a phone (390×844): the view first and full width, the timeline under it, touch to step', async () => {
    const { page, problems } = await open('?dist=on-sphere&n=3000&seed=1', PHONE);
    await settled(page);
    const geo = await page.evaluate(() => {
      const r = (s: string) => document.querySelector(s)!.getBoundingClientRect();
      return { view: r('[data-testid="view"]'), timeline: r('[data-testid="timeline"]'), scroll: document.documentElement.scrollWidth };
    });
    expect(geo.view.width).toBeGreaterThanOrEqual(380);
    expect(geo.view.height).toBeGreaterThan(300);
    expect(geo.view.top).toBeLessThan(80);
    expect(geo.timeline.bottom).toBeLessThanOrEqual(844);
    expect(geo.scroll).toBeLessThanOrEqual(391);
    const before = (await view(page, (v) => v.shown()))!;
    await page.tap('[data-testid="back"]');
    await page.waitForFunction((s) => (window as unknown as { ptriView: View }).ptriView.shown()?.phase !== s, before.phase);
    await page.screenshot({ path: `${shots}/hull-phone.png` });
    expect(problems).toEqual([]);
    await page.context().close();
  }, 120_000);
});

describe.skipIf(!have && allowSkip)('the terrain view in Chromium', () => {
  it('builds the bundled DEM and moves the level of detail both ways, triangle counts as the library says', async () => {
    const g = decodeDem(readFileSync(`${root}public/jacksboro.asc`));
    const lib = buildTerrain(g.heights, g.width, g.height, { maxError: 2, maxPoints: 200000 });
    const { page, problems } = await open('terrain.html?dem=jacksboro.asc&err=2&max=200000');
    await page.waitForFunction(() => document.body.dataset.state === 'ready', undefined, { timeout: 120_000 });
    const max = Number(await page.getAttribute('[data-testid="lod"]', 'max'));
    expect(max).toBe(lib.length - 1);
    const move = (k: number) =>
      page.$eval('[data-testid="lod"]', (el, v) => {
        (el as HTMLInputElement).value = String(v);
        el.dispatchEvent(new Event('input'));
      }, k);
    for (const k of [max, 100, 5000, 20, max - 1]) {
      await move(k);
      await page.waitForFunction((v) => document.body.dataset.shown === String(v), k);
      expect(Number(await page.textContent('[data-testid="tri-count"]'))).toBe(lib.version(k).triangles);
    }
    // thirty quick moves: only the newest waits while a mesh is out, so far fewer than 30 are made
    const made = await page.evaluate(() => (window as unknown as { ptriView: { meshRequests: () => number } }).ptriView.meshRequests());
    await page.evaluate(() => {
      const el = document.querySelector('[data-testid="lod"]') as HTMLInputElement;
      for (let i = 0; i < 30; i++) {
        el.value = String(1000 + 97 * i);
        el.dispatchEvent(new Event('input'));
      }
    });
    await page.waitForFunction((v) => document.body.dataset.shown === String(v), 1000 + 97 * 29);
    const after = await page.evaluate(() => (window as unknown as { ptriView: { meshRequests: () => number } }).ptriView.meshRequests());
    expect(after - made).toBeLessThan(15);
    await page.selectOption('[data-testid="look"]', 'shaded');
    await move(3000);
    await page.waitForFunction(() => document.body.dataset.shown === '3000');
    await page.waitForTimeout(300);
    await page.screenshot({ path: `${shots}/terrain.png` });
    await page.waitForFunction(() => location.search.includes('points=') && location.search.includes('look=shaded'));
    // the export of the shown level is the library's file
    const dl = await downloaded(page, '[data-testid="t-export-obj"]');
    expect(dl.bytes.equals(Buffer.from(lib.export(3000, 'obj', { exaggerate: 3 })))).toBe(true);
    lib.free();
    expect(problems).toEqual([]);
    await page.context().close();
  }, 240_000);

  it("loads a user's DEM file, changes its look and relief, exports the shown level as the library does, and saves the history and reopens it in a fresh page", async () => {
    const bytes = readFileSync(`${root}crates/ptri-terrain/tests/data/jacksboro.asc`);
    const g = decodeDem(bytes);
    const lib = buildTerrain(g.heights, g.width, g.height, { maxError: 20, maxPoints: 200000 });
    const { page, problems } = await open('terrain.html?dem=jacksboro.asc&err=20&max=2000');
    await page.waitForFunction(() => document.body.dataset.state === 'ready', undefined, { timeout: 120_000 });
    await page.fill('[data-testid="t-max-error"]', '20');
    await page.fill('[data-testid="t-max-points"]', '200000');
    await page.setInputFiles('[data-testid="dem-file"]', { name: 'my-dem.asc', mimeType: 'text/plain', buffer: bytes });
    await page.waitForFunction((n) => document.body.dataset.state === 'ready' && Number(document.querySelector('[data-testid="lod"]')!.getAttribute('max')) === n, lib.length - 1, { timeout: 120_000 });
    expect(await page.textContent('[data-testid="error"]')).toBe('');
    // the dev server sends COOP/COEP: the worker runs the threaded build, its pool recording, and says so
    expect(Number(await page.evaluate(() => document.body.dataset.threads))).toBeGreaterThan(0);
    expect(await page.textContent('#t-build')).toMatch(/recorded on a pool of \d+ threads? while the worker inserts/);
    // the link says it is a file of one's own, not the bundled DEM
    await page.waitForFunction(() => new URLSearchParams(location.search).get('file') === 'my-dem.asc', undefined, { timeout: 10_000 });
    expect(page.url()).not.toMatch(/dem=jacksboro/);
    const k = 300;
    await page.$eval('[data-testid="lod"]', (el, v) => {
      (el as HTMLInputElement).value = String(v);
      el.dispatchEvent(new Event('input'));
    }, k);
    await page.waitForFunction((v) => document.body.dataset.shown === String(v), k);
    expect(Number(await page.textContent('[data-testid="tri-count"]'))).toBe(lib.version(k).triangles);
    // looks and relief: no error, the same level still shown
    for (const look of ['wireframe', 'shaded', 'hillshade']) await page.selectOption('[data-testid="look"]', look);
    await page.fill('[data-testid="exaggerate"]', '2');
    await page.dispatchEvent('[data-testid="exaggerate"]', 'change');
    await page.waitForFunction((v) => document.body.dataset.shown === String(v), k);
    // the exports: the library's bytes for that level and relief
    for (const format of ['obj', 'stl', 'glb'] as const) {
      const dl = await downloaded(page, `[data-testid="t-export-${format}"]`);
      expect(dl.bytes.equals(Buffer.from(lib.export(k, format, { exaggerate: 2 }))), format).toBe(true);
      expect(dl.name).toBe(`terrain-${k}.${format}`);
    }
    // the history saved, read by the library in Node, then opened in a fresh page: every
    // resolution back, nothing rebuilt, the same level exported as the library does
    const sdl = await downloaded(page, '[data-testid="t-save"]');
    const saved = sdl.bytes;
    expect(sdl.name).toMatch(/^terrain-\d+x\d+-\d+-versions\.ptrih$/);
    expect(await page.textContent('[data-testid="t-history-status"]')).toMatch(/^saved [\d,]+ versions \(\d+\.\d MB\)/);
    const back = loadTerrain(new Uint8Array(saved));
    expect(back.length).toBe(lib.length);
    expect(back.version(k).triangles).toBe(lib.version(k).triangles);
    back.free();
    const fresh = await open('terrain.html?dem=jacksboro.asc&err=20&max=2000');
    await fresh.page.waitForFunction(() => document.body.dataset.state === 'ready', undefined, { timeout: 120_000 });
    await fresh.page.setInputFiles('[data-testid="dem-file"]', { name: 'mine.ptrih', mimeType: 'application/octet-stream', buffer: saved });
    await fresh.page.waitForFunction((n) => document.body.dataset.state === 'ready' && Number(document.querySelector('[data-testid="lod"]')!.getAttribute('max')) === n, lib.length - 1, { timeout: 120_000 });
    expect(await fresh.page.textContent('#t-build')).toMatch(/versions, read from a saved history \(mine\.ptrih\) in \d+\.\d\d s$/);
    await fresh.page.$eval('[data-testid="lod"]', (el, v) => {
      (el as HTMLInputElement).value = String(v);
      el.dispatchEvent(new Event('input'));
    }, k);
    await fresh.page.waitForFunction((v) => document.body.dataset.shown === String(v), k);
    expect(Number(await fresh.page.textContent('[data-testid="tri-count"]'))).toBe(lib.version(k).triangles);
    const odl = await downloaded(fresh.page, '[data-testid="t-export-obj"]');
    const relief = Number(await fresh.page.inputValue('[data-testid="exaggerate"]'));
    expect(odl.bytes.equals(Buffer.from(lib.export(k, 'obj', { exaggerate: relief })))).toBe(true);
    // a damaged history is named, and the terrain shown stays
    await fresh.page.setInputFiles('[data-testid="dem-file"]', { name: 'cut.ptrih', mimeType: 'application/octet-stream', buffer: saved.subarray(0, 4096) });
    await fresh.page.waitForFunction(() => (document.querySelector('[data-testid="error"]')?.textContent ?? '') !== '', undefined, { timeout: 30_000 });
    expect(await fresh.page.textContent('[data-testid="error"]')).toMatch(/^cut\.ptrih: truncated history file: 4096 bytes/);
    expect(Number(await fresh.page.getAttribute('[data-testid="lod"]', 'max'))).toBe(lib.length - 1);
    expect(fresh.problems).toEqual([]);
    await fresh.page.context().close();
    expect(problems).toEqual([]);
    lib.free();
    await page.context().close();
  }, 240_000);

  it("builds by the paper's rules from its select and its link: the lifted step, circumcenters off the grid, as the library", async () => {
    const g = decodeDem(readFileSync(`${root}crates/ptri-terrain/tests/data/jacksboro.asc`));
    const lib = buildTerrain(g.heights, g.width, g.height, { maxError: 20, maxPoints: 2000, insert: 'circumcenter' });
    const { page, problems } = await open('terrain.html?dem=jacksboro.asc&err=20&max=2000&rule=circumcenter');
    await page.waitForFunction(() => document.body.dataset.state === 'ready', undefined, { timeout: 120_000 });
    expect(await page.inputValue('[data-testid="t-rule"]')).toBe('circumcenter');
    expect(Number(await page.getAttribute('[data-testid="lod"]', 'max'))).toBe(lib.length - 1);
    expect(await page.textContent('#t-build')).toContain(`${lib.circumcenters.toLocaleString('en-US')} circumcenters`);
    expect(await page.textContent('#t-caption')).toMatch(/circumcenters off the grid/);
    const k = Math.floor(lib.length / 2);
    await page.$eval('[data-testid="lod"]', (el, v) => {
      (el as HTMLInputElement).value = String(v);
      el.dispatchEvent(new Event('input'));
    }, k);
    await page.waitForFunction((v) => document.body.dataset.shown === String(v), k);
    expect(Number(await page.textContent('[data-testid="tri-count"]'))).toBe(lib.version(k).triangles);
    // the select changes the rule of the next build, and the link says it
    await page.selectOption('[data-testid="t-rule"]', 'lift');
    await page.click('[data-testid="terrain-build"]');
    const lift = buildTerrain(g.heights, g.width, g.height, { maxError: 20, maxPoints: 2000, method: 'lift' });
    await page.waitForFunction(() => document.body.dataset.state === 'ready' && !document.querySelector('#t-build')!.textContent!.includes('circumcenters'), undefined, { timeout: 120_000 });
    await page.waitForFunction(() => new URLSearchParams(location.search).get('rule') === 'lift', undefined, { timeout: 10_000 });
    expect(Number(await page.getAttribute('[data-testid="lod"]', 'max'))).toBe(lift.length - 1);
    expect(await page.textContent('#t-caption')).toMatch(/lifted hull step/);
    expect(problems).toEqual([]);
    lib.free();
    lift.free();
    await page.context().close();
  }, 180_000);

  it('a Build clicked while a build runs wins: the page ends on the newest build, not the one it superseded', async () => {
    const g = decodeDem(readFileSync(`${root}crates/ptri-terrain/tests/data/jacksboro.asc`));
    const small = buildTerrain(g.heights, g.width, g.height, { maxError: 20, maxPoints: 1500, insert: 'circumcenter' });
    // the first build is a long one (every sample to max error 0.5), the second a short one
    const { page, problems } = await open('terrain.html?dem=jacksboro.asc&err=0.5&max=200000');
    await page.waitForFunction(() => /building… \d/.test(document.querySelector('#t-status')!.textContent!), undefined, { timeout: 60_000 });
    await page.fill('[data-testid="t-max-error"]', '20');
    await page.fill('[data-testid="t-max-points"]', '1500');
    await page.selectOption('[data-testid="t-rule"]', 'circumcenter');
    await page.click('[data-testid="terrain-build"]');
    await page.waitForFunction(() => document.body.dataset.state === 'ready', undefined, { timeout: 120_000 });
    // long enough for the first build to have ended, had it gone on
    await page.waitForTimeout(4000);
    expect(Number(await page.getAttribute('[data-testid="lod"]', 'max'))).toBe(small.length - 1);
    expect(await page.textContent('#t-build')).toContain(`${small.circumcenters.toLocaleString('en-US')} circumcenters`);
    expect(await page.textContent('#t-status')).toBe('ready');
    expect(problems).toEqual([]);
    small.free();
    await page.context().close();
  }, 180_000);

  it('says in words what is wrong with a fake PNG, and keeps its terrain', async () => {
    const { page, problems } = await open('terrain.html?dem=jacksboro.asc&err=20&max=2000');
    await page.waitForFunction(() => document.body.dataset.state === 'ready', undefined, { timeout: 120_000 });
    const fake = Buffer.concat([Buffer.from([0x89, 0x50, 0x4e, 0x47, 0x0d, 0x0a, 0x1a, 0x0a]), Buffer.from('garbage after a PNG signature, no chunks at all')]);
    await page.setInputFiles('[data-testid="dem-file"]', { name: 'tile.png', mimeType: 'image/png', buffer: fake });
    await page.waitForFunction(() => document.querySelector('[data-testid="error"]')!.textContent!.length > 0);
    const text = (await page.textContent('[data-testid="error"]'))!;
    expect(text).toMatch(/^tile\.png: PNG: /);
    expect(text).not.toMatch(/ChunkType|\{|\}/);
    expect(await page.getAttribute('[data-testid="error"]', 'class')).toContain('error');
    await page.screenshot({ path: `${shots}/terrain-fake-png.png` });
    // the terrain built before is still shown and answers
    const max = Number(await page.getAttribute('[data-testid="lod"]', 'max'));
    await page.$eval('[data-testid="lod"]', (el) => {
      (el as HTMLInputElement).value = '7';
      el.dispatchEvent(new Event('input'));
    });
    await page.waitForFunction(() => document.body.dataset.shown === '7');
    expect(max).toBeGreaterThan(7);
    expect(problems).toEqual([]);
    await page.context().close();
  }, 120_000);
});

describe.skipIf(!have && allowSkip)('the Delaunay view in Chromium', () => {
  it('builds in its worker, scrubs to the library triangle counts, draws every edge, forks, verifies, saves and reopens the fork, zooms and pans', async () => {
    const lib = buildDelaunay(delaunayPoints('degenerate', 3000, 1));
    const { page, problems } = await open('delaunay.html?family=degenerate&n=3000&seed=1');
    await page.waitForFunction(() => document.body.dataset.state === 'ready', undefined, { timeout: 60_000 });
    // the dev server isolates the page: built on two threads (the store on a pool thread), and
    // every version checked below is the library's one-thread build's
    expect(await page.evaluate(() => document.body.dataset.threads)).toBe('2');
    expect(await page.textContent('[data-testid="d-build-ms"]')).toMatch(/^\d+ ms on 2 threads$/);
    expect(Number(await page.getAttribute('[data-testid="d-timeline"]', 'max'))).toBe(lib.length - 1);
    for (const k of [lib.length - 1, 0, 700, 42]) {
      await page.$eval('[data-testid="d-timeline"]', (el, v) => {
        (el as HTMLInputElement).value = String(v);
        el.dispatchEvent(new Event('input'));
      }, k);
      await page.waitForFunction((v) => document.body.dataset.shown === String(v), k);
      const s = lib.snapshot(k);
      expect(Number(await page.textContent('[data-testid="d-tris"]'))).toBe(s.triangleCount);
      // every edge drawn once: E = (3T + h) / 2
      const drawn = await page.evaluate(() => (window as unknown as { ptriView: { edges: () => number } }).ptriView.edges());
      expect(drawn).toBe((3 * s.triangleCount + s.hull.length) / 2);
    }
    await page.click('[data-testid="d-verify"]');
    await page.waitForFunction(() => document.querySelector('[data-testid="d-verified"]')!.textContent!.includes('version 42: Delaunay'));
    await page.click('[data-testid="d-fork"]');
    await page.waitForSelector('[data-testid="future-1"]');
    expect(await page.textContent('[data-testid="future-1"]')).toContain('fork of #0 at 42');
    await page.waitForFunction(() => document.body.dataset.state === 'ready');
    await page.click('[data-testid="d-verify"]');
    await page.waitForFunction(() => /: Delaunay/.test(document.querySelector('[data-testid="d-verified"]')!.textContent!));
    // the fork saved (with the past it was forked from), read by the library in Node, and opened
    // in a fresh page from the file input: every version there, nothing rebuilt
    const dl = await downloaded(page, '[data-testid="d-save"]');
    const saved = dl.bytes;
    expect(dl.name).toMatch(/^delaunay-\d+-points-\d+-versions\.ptrih$/);
    expect(await page.textContent('[data-testid="d-history-status"]')).toMatch(/^saved fork of #0 at 42 \(\d+\.\d MB\)/);
    const back = loadDelaunay(new Uint8Array(saved));
    expect(back.parent?.step).toBe(42);
    const fresh = await open('delaunay.html?family=uniform&n=500&seed=1');
    await fresh.page.waitForFunction(() => document.body.dataset.state === 'ready', undefined, { timeout: 60_000 });
    await fresh.page.setInputFiles('[data-testid="d-file"]', { name: 'fork.ptrih', mimeType: 'application/octet-stream', buffer: saved });
    await fresh.page.waitForFunction((n) => document.body.dataset.state === 'ready' && Number(document.querySelector('[data-testid="d-timeline"]')!.getAttribute('max')) === n, back.length - 1, { timeout: 60_000 });
    expect(await fresh.page.textContent('[data-testid="future-0"]')).toContain('opened fork.ptrih');
    for (const k of [back.length - 1, 10, 42]) {
      await fresh.page.$eval('[data-testid="d-timeline"]', (el, v) => {
        (el as HTMLInputElement).value = String(v);
        el.dispatchEvent(new Event('input'));
      }, k);
      await fresh.page.waitForFunction((v) => document.body.dataset.shown === String(v), k);
      expect(Number(await fresh.page.textContent('[data-testid="d-tris"]'))).toBe(back.snapshot(k).triangleCount);
    }
    // the shared past is the root's
    expect(back.snapshot(10).triangleCount).toBe(lib.snapshot(10).triangleCount);
    // a damaged file is named, and the triangulation shown stays
    await fresh.page.setInputFiles('[data-testid="d-file"]', { name: 'cut.ptrih', mimeType: 'application/octet-stream', buffer: saved.subarray(0, 2000) });
    await fresh.page.waitForFunction(() => (document.querySelector('[data-testid="error"]')?.textContent ?? '').startsWith('cut.ptrih'), undefined, { timeout: 30_000 });
    expect(await fresh.page.textContent('[data-testid="error"]')).toMatch(/^cut\.ptrih: truncated history file: 2000 bytes/);
    expect(Number(await fresh.page.getAttribute('[data-testid="d-timeline"]', 'max'))).toBe(back.length - 1);
    expect(fresh.problems).toEqual([]);
    await fresh.page.context().close();
    back.free();
    // zoom (the wheel) and pan (a drag)
    const z0 = await page.evaluate(() => (window as unknown as { ptriView: { zoom: () => number } }).ptriView.zoom());
    const box = (await page.locator('[data-testid="d-view"]').boundingBox())!;
    await page.mouse.move(box.x + box.width / 2, box.y + box.height / 2);
    for (let i = 0; i < 5; i++) await page.mouse.wheel(0, -300);
    await page.waitForFunction((z) => (window as unknown as { ptriView: { zoom: () => number } }).ptriView.zoom() > z * 1.5, z0);
    const t0 = await page.evaluate(() => (window as unknown as { ptriView: { target: () => number[] } }).ptriView.target());
    await page.mouse.down();
    await page.mouse.move(box.x + box.width / 2 + 120, box.y + box.height / 2 + 40, { steps: 6 });
    await page.mouse.up();
    const t1 = await page.evaluate(() => (window as unknown as { ptriView: { target: () => number[] } }).ptriView.target());
    expect(t1[0]).not.toBe(t0[0]);
    await page.screenshot({ path: `${shots}/delaunay.png` });
    // (the degenerate family repeats points: a notice says how many were skipped, not an error)
    expect(await page.getAttribute('[data-testid="error"]', 'class')).not.toContain('error');
    lib.free();
    expect(problems).toEqual([]);
    await page.context().close();
  }, 120_000);

  it('says what is wrong with too few or collinear points, styled, and keeps its triangulation', async () => {
    const { page, problems } = await open('delaunay.html?family=uniform&n=500&seed=1');
    await page.waitForFunction(() => document.body.dataset.state === 'ready', undefined, { timeout: 60_000 });
    for (const n of ['2', '0', '']) {
      await page.fill('[data-testid="d-n"]', n);
      await page.click('[data-testid="d-build"]');
      expect(await page.textContent('[data-testid="error"]')).toContain('n must be a whole number from 3');
    }
    await page.setInputFiles('[data-testid="d-file"]', { name: 'line.txt', mimeType: 'text/plain', buffer: Buffer.from('0 0\n1 1\n2 2\n3 3\n') });
    await page.waitForFunction(() => document.querySelector('[data-testid="error"]')!.textContent!.startsWith('line.txt'));
    expect(await page.textContent('[data-testid="error"]')).toBe('line.txt: these 4 points are collinear: they have no triangle (a Delaunay triangulation needs 3 points off one line)');
    expect(await page.getAttribute('[data-testid="error"]', 'class')).toContain('error');
    expect(await page.textContent('[data-testid="error"]')).not.toContain('freed');
    // the 500-point triangulation still answers
    await page.$eval('[data-testid="d-timeline"]', (el) => {
      (el as HTMLInputElement).value = '10';
      el.dispatchEvent(new Event('input'));
    });
    await page.waitForFunction(() => document.body.dataset.shown === '10');
    expect(problems).toEqual([]);
    await page.context().close();
  }, 120_000);
});

describe.skipIf(!have && allowSkip)('every page on a phone (390×844)', () => {
  for (const [path, canvas] of [
    ['terrain.html?err=20&max=2000', 't-view'],
    ['delaunay.html?family=uniform&n=800', 'd-view'],
  ] as const) {
    it(`${path.split('?')[0]}: the view full width and first, no sideways scroll`, async () => {
      const { page, problems } = await open(path, PHONE);
      await page.waitForFunction(() => document.body.dataset.state === 'ready' && document.body.dataset.shown, undefined, { timeout: 120_000 });
      const geo = await page.evaluate((id) => {
        const r = document.querySelector(`[data-testid="${id}"]`)!.getBoundingClientRect();
        return { w: r.width, h: r.height, top: r.top, scroll: document.documentElement.scrollWidth };
      }, canvas);
      expect(geo.w).toBeGreaterThanOrEqual(380);
      expect(geo.h).toBeGreaterThan(300);
      expect(geo.top).toBeLessThan(80);
      expect(geo.scroll).toBeLessThanOrEqual(391);
      await page.screenshot({ path: `${shots}/${path.split('.')[0]}-phone.png` });
      expect(problems).toEqual([]);
      await page.context().close();
    }, 120_000);
  }
});

// The site a user hosts: `vite build` (what `npm run build` makes) served by a plain HTTP server —
// no Vite, no dev transforms — and each page used as above: the production bundle, its workers and
// its wasm are what is tested.
describe.skipIf(!have && allowSkip)('the static site (vite build) on a plain HTTP server', () => {
  let site: Awaited<ReturnType<typeof serveDir>> | null = null;
  let base = '';
  const outDir = `${root}test-results/site`;
  beforeAll(async () => {
    if (!have && allowSkip) return;
    await build({ configFile: `${root}vite.config.ts`, logLevel: 'error', build: { outDir, emptyOutDir: true } });
    site = await serveDir(outDir);
    base = site.url;
  }, 180_000);
  afterAll(() => site?.close());

  it('without service workers the shim cannot isolate the page: the terrain runs on one thread and says why', async () => {
    const ctx = await browser.newContext({ serviceWorkers: 'block' });
    const page = await ctx.newPage();
    const problems: string[] = [];
    page.on('pageerror', (e) => problems.push(String(e)));
    await page.goto(`${base}terrain.html?dem=jacksboro.asc&err=20&max=2000`);
    await page.waitForFunction(() => document.body.dataset.state === 'ready' && document.body.dataset.threads !== undefined, undefined, { timeout: 120_000 });
    expect(await page.evaluate(() => window.crossOriginIsolated)).toBe(false);
    expect(await page.evaluate(() => document.body.dataset.threads)).toBe('0');
    expect(await page.textContent('#t-build')).toMatch(/, one thread$/);
    expect(await page.getAttribute('#t-build', 'title')).toMatch(/single-threaded WebAssembly build: the page is not cross-origin isolated/);
    // the hull page too: one thread, and why
    await page.goto(`${base}?dist=in-ball&n=3000&seed=4`);
    await settled(page);
    await page.waitForFunction(() => document.body.dataset.threads === '1');
    expect(await page.textContent('[data-testid="build-info"]')).toMatch(/built in [\d.]+ s on one thread$/);
    expect(await page.getAttribute('[data-testid="build-info"]', 'title')).toMatch(/^one thread: the page is not cross-origin isolated/);
    expect(problems).toEqual([]);
    await ctx.close();
  }, 180_000);

  it('serves the three pages: each loads its wasm in its worker, builds, shows the library version and exports', async () => {
    const ctx = await browser.newContext({ acceptDownloads: true, viewport: { width: 1400, height: 850 } });
    const page = await ctx.newPage();
    const problems: string[] = [];
    page.on('console', (m) => m.type() === 'error' && problems.push(m.text()));
    page.on('pageerror', (e) => problems.push(String(e)));
    // the hull page: a build, a far step, an export
    const lib = buildHull(points('in-ball', 3000, 4), { seed: 4 });
    await page.goto(`${base}?dist=in-ball&n=3000&seed=4`);
    // the host sends no COOP/COEP: the service-worker shim (public/coi.js) adds them and reloads
    // the first visit once, isolated
    await page.waitForFunction(() => window.crossOriginIsolated && document.body.dataset.wasm === 'ready' && document.body.dataset.state === 'ready', undefined, { timeout: 120_000 });
    await settled(page);
    await scrubTo(page, 57);
    await showsVersion(page, lib, 57);
    // isolated: built on two threads (the store on a pool thread), the library's versions
    await page.waitForFunction(() => document.body.dataset.threads === '2');
    expect(await page.textContent('[data-testid="build-info"]')).toMatch(/built in [\d.]+ s on 2 threads$/);
    const dl = await downloaded(page, '[data-testid="export-obj"]');
    expect(dl.bytes.toString('utf8')).toBe(exportHull(lib.points, lib.snapshot(57).indices, 'obj'));
    lib.free();
    // the terrain page: the bundled DEM from the site's static files
    const g = decodeDem(readFileSync(`${root}public/jacksboro.asc`));
    const tin = buildTerrain(g.heights, g.width, g.height, { maxError: 4, maxPoints: 50000 });
    await page.goto(`${base}terrain.html?dem=jacksboro.asc&err=4&max=50000`);
    await page.waitForFunction(() => document.body.dataset.state === 'ready', undefined, { timeout: 120_000 });
    expect(Number(await page.getAttribute('[data-testid="lod"]', 'max'))).toBe(tin.length - 1);
    // isolated by the shim: the terrain's worker runs the threaded build and says so
    expect(Number(await page.evaluate(() => document.body.dataset.threads))).toBeGreaterThan(0);
    expect(await page.textContent('#t-build')).toMatch(/recorded on a pool of \d+ threads? while the worker inserts/);
    await page.waitForFunction(() => document.body.dataset.shown !== undefined);
    const k = Number(await page.evaluate(() => document.body.dataset.shown));
    expect(Number(await page.textContent('[data-testid="tri-count"]'))).toBe(tin.version(k).triangles);
    tin.free();
    // the Delaunay page
    const d = buildDelaunay(delaunayPoints('degenerate', 2000, 1));
    await page.goto(`${base}delaunay.html?family=degenerate&n=2000&seed=1`);
    await page.waitForFunction(() => document.body.dataset.state === 'ready', undefined, { timeout: 60_000 });
    expect(Number(await page.getAttribute('[data-testid="d-timeline"]', 'max'))).toBe(d.length - 1);
    d.free();
    expect(problems).toEqual([]);
    await ctx.close();
  }, 240_000);
});

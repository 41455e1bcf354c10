// The web app in real headless Chromium (Debian's, driven by playwright-core): it loads without
// console errors, builds a 20K OnSphere hull in its worker, scrubbing shows the face counts the
// library reports, a fork appears in the futures tree and switching works, a bad file shows an
// error. Screenshots go to test-results/.
import { existsSync, mkdirSync } from 'node:fs';
import { fileURLToPath } from 'node:url';
import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import { chromium, type Browser, type Page } from 'playwright-core';
import { PNG } from 'pngjs';
import { createServer, type ViteDevServer } from 'vite';
import { buildHull, init, points, type History } from '../js/index.js';

const root = fileURLToPath(new URL('..', import.meta.url));
const shots = `${root}test-results`;
const CHROMIUM = process.env.PTRI_CHROMIUM ?? '/usr/bin/chromium';
const have = existsSync(CHROMIUM);
// without Chromium these tests fail (`npm test` installs it) unless the run says they may skip
const allowSkip = process.env.PTRI_ALLOW_SKIP === '1';
if (!have && allowSkip) console.warn(`skipped: no Chromium at ${CHROMIUM} (PTRI_ALLOW_SKIP=1)`);
let server: ViteDevServer;
let browser: Browser;
let page: Page;
let url = '';
const problems: string[] = [];
let lib: History;

describe.skipIf(!have && allowSkip)('the hull explorer in Chromium', () => {
  beforeAll(async () => {
    mkdirSync(shots, { recursive: true });
    await init();
    lib = buildHull(points('on-sphere', 20000, 1), { seed: 1 });
    server = await createServer({ configFile: `${root}vite.config.ts`, server: { port: 5199, strictPort: false }, logLevel: 'error' });
    await server.listen();
    url = server.resolvedUrls!.local[0];
    browser = await chromium.launch({
      executablePath: CHROMIUM,
      args: ['--headless', '--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run', '--disable-background-networking', '--disable-component-update', '--disable-sync', '--use-angle=swiftshader', '--enable-unsafe-swiftshader'],
    });
    page = await browser.newPage({ viewport: { width: 1400, height: 850 } });
    page.on('console', (m) => {
      if (m.type() === 'error') problems.push(m.text());
    });
    page.on('pageerror', (e) => problems.push(String(e)));
    await page.goto(url);
    await page.waitForSelector('[data-testid="build"]');
  }, 120_000);

  afterAll(async () => {
    await browser?.close();
    await server?.close();
    lib?.free();
  });

  const faceCount = async () => Number(await page.textContent('[data-testid="face-count"]'));
  // the triangles as a set (each turned to start at its smallest vertex): what the scene holds
  // against what the library's snapshot says
  const canon = (ix: ArrayLike<number>) => {
    const out: string[] = [];
    for (let i = 0; i < ix.length; i += 3) {
      const t = [ix[i], ix[i + 1], ix[i + 2]];
      const m = t.indexOf(Math.min(...t));
      out.push(`${t[m]},${t[(m + 1) % 3]},${t[(m + 2) % 3]}`);
    }
    return out.sort();
  };
  const drawnMatches = async (k: number) => {
    const { faces, drawn } = await page.evaluate(() => {
      const v = (window as unknown as { ptriView: { faces: () => number[]; drawn: () => number } }).ptriView;
      return { faces: v.faces(), drawn: v.drawn() };
    });
    const want = lib.snapshot(k).indices;
    expect(drawn).toBe(want.length);
    expect(canon(faces)).toEqual(canon(want));
  };
  // the view is not blank: its pixels are not all one colour
  const notBlank = async () => {
    const png = PNG.sync.read(await page.locator('[data-testid="view"]').screenshot());
    const colours = new Set<number>();
    for (let i = 0; i < png.data.length && colours.size < 50; i += 4 * 97) colours.add(png.data.readUInt32BE(i));
    expect(colours.size).toBeGreaterThan(20);
  };
  const scrubTo = async (k: number) => {
    await page.$eval('[data-testid="timeline"]', (el, v) => {
      (el as HTMLInputElement).value = String(v);
      el.dispatchEvent(new Event('input'));
    }, k);
    await page.waitForFunction((v) => document.querySelector('[data-testid="step"]')!.textContent === String(v), k);
  };

  it('loads without console errors', async () => {
    expect(await page.textContent('[data-testid="wasm-status"]')).toBe('ready');
    await page.screenshot({ path: `${shots}/app-loaded.png` });
    expect(problems).toEqual([]);
  });

  it('builds a 20K OnSphere hull and scrubs to the library face counts', async () => {
    await page.fill('[data-testid="n"]', '20000');
    await page.selectOption('[data-testid="dist"]', 'on-sphere');
    await page.fill('[data-testid="seed"]', '1');
    await page.click('[data-testid="build"]');
    await page.waitForFunction(() => document.body.dataset.state === 'ready', undefined, { timeout: 120_000 });
    const max = Number(await page.getAttribute('[data-testid="timeline"]', 'max'));
    expect(max).toBe(lib.length - 1);
    for (const k of [0, 1, 37, 1000, 12345, max, 250]) {
      await scrubTo(k);
      expect(await faceCount()).toBe(lib.snapshot(k).faceCount);
      await drawnMatches(k);
    }
    await scrubTo(3000);
    await drawnMatches(3000);
    await notBlank();
    await page.screenshot({ path: `${shots}/app-step-3000.png` });
    expect(problems).toEqual([]);
    expect(await page.textContent('[data-testid="error"]')).toBe('');
  }, 180_000);

  it('forks a future with added points and switches between futures', async () => {
    await scrubTo(2000);
    await page.fill('[data-testid="fork-n"]', '300');
    await page.click('[data-testid="fork"]');
    await page.waitForFunction(() => document.querySelectorAll('[data-testid="futures"] li').length === 2, undefined, { timeout: 60_000 });
    await page.waitForFunction(() => !document.querySelector('[data-testid="futures"]')!.textContent!.includes('building'), undefined, { timeout: 120_000 });
    expect(await page.textContent('[data-testid="futures"] li:nth-child(1)')).toContain(`${lib.snapshot(lib.length - 1).faceCount} faces`);
    const items = await page.$$eval('[data-testid="futures"] li', (li) => li.map((x) => x.textContent ?? ''));
    expect(items[1]).toContain('fork @2000: +300 points');
    // the fork shares the past: at step 2000 both show the same faces
    await page.click('[data-testid="futures"] li:nth-child(1)');
    expect(await faceCount()).toBe(lib.snapshot(2000).faceCount);
    await page.click('[data-testid="futures"] li:nth-child(2)');
    await scrubTo(2100);
    const forked = await faceCount();
    await page.click('[data-testid="futures"] li:nth-child(1)');
    expect(await faceCount()).toBe(lib.snapshot(2100).faceCount);
    expect(forked).toBeGreaterThan(0);
    await page.click('[data-testid="futures"] li:nth-child(2)');
    await page.screenshot({ path: `${shots}/app-fork.png` });
    expect(problems).toEqual([]);
    expect(await page.textContent('[data-testid="error"]')).toBe('');
  }, 240_000);

  it('edits pending points with the pointer, shows a split view, and shares futures by link', async () => {
    await page.click('[data-testid="futures"] li:nth-child(1)');
    await scrubTo(400);
    // wait for the point states of this step, then shift-drag a box over the middle of the view
    await page.waitForFunction(() => document.querySelector('[data-testid="pending"]')!.textContent !== '–');
    await page.waitForTimeout(300);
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
    await page.fill('[data-testid="fork-n"]', '0');
    await page.click('[data-testid="fork"]');
    await page.waitForFunction((n) => document.querySelectorAll('[data-testid="futures"] li').length === n, 3, { timeout: 60_000 });
    await page.waitForFunction(() => !document.querySelector('[data-testid="futures"]')!.textContent!.includes('building'), undefined, { timeout: 120_000 });
    expect(await page.textContent('[data-testid="futures"] li:nth-child(3)')).toContain(`fork @400: -${k} points`);
    // split view: the other future on the right, same step
    await page.check('[data-testid="split"]');
    await scrubTo(450);
    expect(await page.isVisible('[data-testid="view2"]')).toBe(true);
    await page.screenshot({ path: `${shots}/app-split.png` });
    // the link reproduces the view: the same future, step and face count
    await scrubTo(1500);
    const faces = await faceCount();
    const link = page.url();
    expect(link).toContain('forks=');
    const p2 = await browser.newPage({ viewport: { width: 1200, height: 800 } });
    p2.on('pageerror', (e) => problems.push(String(e)));
    await p2.goto(link);
    await p2.waitForFunction(() => document.querySelector('[data-testid="step"]')!.textContent === '1500' && document.querySelectorAll('[data-testid="futures"] li').length === 2, undefined, { timeout: 120_000 });
    await p2.waitForFunction(() => !document.querySelector('[data-testid="futures"]')!.textContent!.includes('building'), undefined, { timeout: 120_000 });
    expect(Number(await p2.textContent('[data-testid="face-count"]'))).toBe(faces);
    await p2.close();
    await page.uncheck('[data-testid="split"]');
    expect(problems).toEqual([]);
    expect(await page.textContent('[data-testid="error"]')).toBe('');
  }, 300_000);

  it('shows a clear error for a bad file', async () => {
    await page.setInputFiles('[data-testid="file-input"]', { name: 'bad.txt', mimeType: 'text/plain', buffer: Buffer.from('1 2 3\n4 five 6\n') });
    await page.waitForFunction(() => document.querySelector('[data-testid="error"]')!.textContent!.length > 0);
    expect(await page.textContent('[data-testid="error"]')).toBe("bad.txt: line 2: 'five' is not a number");
    await page.screenshot({ path: `${shots}/app-bad-file.png` });
    // and a good file builds
    await page.setInputFiles('[data-testid="file-input"]', { name: 'cube.txt', mimeType: 'text/plain', buffer: Buffer.from('3\n9\n0 0 0\n1 0 0\n0 1 0\n1 1 0\n0 0 1\n1 0 1\n0 1 1\n1 1 1\n0.5 0.5 0.5\n') });
    await page.waitForFunction(() => document.body.dataset.state === 'ready');
    await scrubTo(Number(await page.getAttribute('[data-testid="timeline"]', 'max')));
    expect(await faceCount()).toBe(12);
    expect(await page.textContent('[data-testid="error"]')).toBe('');
  }, 60_000);
});

describe.skipIf(!have && allowSkip)('the terrain view in Chromium', () => {
  let server2: ViteDevServer;
  let b2: Browser;
  let p: Page;
  const errs: string[] = [];
  beforeAll(async () => {
    server2 = await createServer({ configFile: `${root}vite.config.ts`, server: { port: 5197, strictPort: false }, logLevel: 'error' });
    await server2.listen();
    b2 = await chromium.launch({
      executablePath: CHROMIUM,
      args: ['--headless', '--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run', '--disable-background-networking', '--disable-component-update', '--disable-sync', '--use-angle=swiftshader', '--enable-unsafe-swiftshader'],
    });
    p = await b2.newPage({ viewport: { width: 1300, height: 800 } });
    p.on('console', (m) => {
      if (m.type() === 'error') errs.push(m.text());
    });
    p.on('pageerror', (e) => errs.push(String(e)));
    await p.goto(`${server2.resolvedUrls!.local[0]}terrain.html`);
  }, 120_000);
  afterAll(async () => {
    await b2?.close();
    await server2?.close();
  });

  it('builds the bundled DEM and moves the level of detail both ways, triangle counts as the library says', async () => {
    const { buildTerrain, decodeDem } = await import('../js/index.js');
    await init();
    const { readFileSync } = await import('node:fs');
    const g = decodeDem(readFileSync(`${root}public/jacksboro.asc`));
    const lib = buildTerrain(g.heights, g.width, g.height, { maxError: 2, maxPoints: 200000 });
    await p.click('[data-testid="terrain-build"]');
    await p.waitForFunction(() => document.body.dataset.state === 'ready', undefined, { timeout: 120_000 });
    const max = Number(await p.getAttribute('[data-testid="lod"]', 'max'));
    expect(max).toBe(lib.length - 1);
    for (const k of [max, 100, 5000, 20, max - 1]) {
      await p.$eval('[data-testid="lod"]', (el, v) => {
        (el as HTMLInputElement).value = String(v);
        el.dispatchEvent(new Event('input'));
      }, k);
      await p.waitForFunction((v) => document.body.dataset.shown === String(v), k);
      expect(Number(await p.textContent('[data-testid="tri-count"]'))).toBe(lib.version(k).triangles);
    }
    await p.selectOption('[data-testid="look"]', 'hillshade');
    await p.$eval('[data-testid="lod"]', (el) => {
      (el as HTMLInputElement).value = '3000';
      el.dispatchEvent(new Event('input'));
    });
    await p.waitForFunction(() => document.body.dataset.shown === '3000');
    await p.waitForTimeout(300);
    await p.screenshot({ path: `${shots}/terrain.png` });
    lib.free();
    expect(errs).toEqual([]);
  }, 240_000);
});

describe.skipIf(!have && allowSkip)('the Delaunay view in Chromium', () => {
  let server3: ViteDevServer;
  let b3: Browser;
  let p: Page;
  const errs: string[] = [];
  beforeAll(async () => {
    server3 = await createServer({ configFile: `${root}vite.config.ts`, server: { port: 5195, strictPort: false }, logLevel: 'error' });
    await server3.listen();
    b3 = await chromium.launch({
      executablePath: CHROMIUM,
      args: ['--headless', '--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run', '--disable-background-networking', '--disable-component-update', '--disable-sync', '--use-angle=swiftshader', '--enable-unsafe-swiftshader'],
    });
    p = await b3.newPage({ viewport: { width: 1300, height: 800 } });
    p.on('console', (m) => {
      if (m.type() === 'error') errs.push(m.text());
    });
    p.on('pageerror', (e) => errs.push(String(e)));
    await p.goto(`${server3.resolvedUrls!.local[0]}delaunay.html`);
  }, 120_000);
  afterAll(async () => {
    await b3?.close();
    await server3?.close();
  });

  it('builds, scrubs to the library triangle counts, draws every edge, forks and verifies', async () => {
    const { buildDelaunay, delaunayPoints } = await import('../js/index.js');
    await init();
    const lib = buildDelaunay(delaunayPoints('degenerate', 3000, 1));
    await p.selectOption('[data-testid="d-family"]', 'degenerate');
    await p.fill('[data-testid="d-n"]', '3000');
    await p.click('[data-testid="d-build"]');
    await p.waitForFunction(() => document.body.dataset.state === 'ready', undefined, { timeout: 60_000 });
    expect(Number(await p.getAttribute('[data-testid="d-timeline"]', 'max'))).toBe(lib.length - 1);
    for (const k of [lib.length - 1, 0, 700, 42]) {
      await p.$eval('[data-testid="d-timeline"]', (el, v) => {
        (el as HTMLInputElement).value = String(v);
        el.dispatchEvent(new Event('input'));
      }, k);
      await p.waitForFunction((v) => document.body.dataset.shown === String(v), k);
      const s = lib.snapshot(k);
      expect(Number(await p.textContent('[data-testid="d-tris"]'))).toBe(s.triangleCount);
      // every edge drawn once: E = (3T + h) / 2
      const drawn = await p.evaluate(() => (window as unknown as { ptriView: { edges: () => number } }).ptriView.edges());
      expect(drawn).toBe((3 * s.triangleCount + s.hull.length) / 2);
    }
    await p.click('[data-testid="d-verify"]');
    expect(await p.textContent('[data-testid="d-verified"]')).toContain('version 42: Delaunay');
    await p.click('[data-testid="d-fork"]');
    await p.waitForSelector('[data-testid="future-1"]');
    expect(await p.textContent('[data-testid="future-1"]')).toContain('fork of root at 42');
    await p.click('[data-testid="d-verify"]');
    expect(await p.textContent('[data-testid="d-verified"]')).toContain('Delaunay');
    await p.click('[data-testid="future-0"]');
    await p.waitForTimeout(200);
    await p.screenshot({ path: `${shots}/delaunay.png` });
    expect(await p.textContent('[data-testid="error"]')).toBe('');
    lib.free();
    expect(errs).toEqual([]);
  }, 120_000);
});

// The packed npm package as a user gets it: `npm pack`, install the tarball into an empty folder,
// run the README's example in plain Node, use it from a worker thread, bundle it with Vite and run
// the bundle in Chromium from a plain static server.
import { execFileSync } from 'node:child_process';
import { existsSync, mkdtempSync, readFileSync, readdirSync, symlinkSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { fileURLToPath } from 'node:url';
import { chromium } from 'playwright-core';
import { beforeAll, describe, expect, it } from 'vitest';
import { buildHull, init, points } from '../js/index.js';
import { ISOLATION, serveDir } from './serve-static';

const root = fileURLToPath(new URL('..', import.meta.url));
const CHROMIUM = process.env.PTRI_CHROMIUM ?? '/usr/bin/chromium';
let app = '';

beforeAll(() => {
  const dir = mkdtempSync(join(tmpdir(), 'ptri-pack-'));
  // packed from a clean copy of the checkout (its tracked and untracked, not ignored, files: what a
  // fresh clone has, without dist/): `prepack` must build the wasm, or the package would be broken
  const clean = join(dir, 'clean');
  execFileSync('mkdir', ['-p', clean]);
  execFileSync('sh', ['-c', `git ls-files -z -co --exclude-standard | xargs -0 tar -cf - | tar -xf - -C "${clean}"`], { cwd: root });
  expect(existsSync(join(clean, 'dist'))).toBe(false);
  // a clone packs after `npm ci` (prepack compiles the facade against three's types): the same
  // installed dependencies, linked (npm pack leaves node_modules out)
  symlinkSync(join(root, 'node_modules'), join(clean, 'node_modules'));
  const env = { ...process.env, PTRI_WASM_TARGET_DIR: join(root, 'crates', 'target-wasm'), PTRI_WASM_OPT: join(root, 'node_modules', 'binaryen', 'bin', 'wasm-opt'), PTRI_TSC: join(root, 'node_modules', 'typescript', 'bin', 'tsc') };
  const out = execFileSync('npm', ['pack', '--pack-destination', dir, '--json'], { cwd: clean, encoding: 'utf8', env, stdio: ['ignore', 'pipe', 'inherit'] });
  const [{ filename, files }] = JSON.parse(out) as { filename: string; files: { path: string }[] }[];
  const paths = files.map((f) => f.path);
  expect(paths).toContain('dist/wasm/ptri_wasm_bg.wasm');
  expect(paths).toContain('js/index.d.ts');
  // the threaded build and its pool's worker
  expect(paths).toContain('dist/wasm-mt/ptri_wasm_bg.wasm');
  expect(paths).toContain('js/thread-worker.js');
  expect(paths.some((p) => p.startsWith('crates/') || p.startsWith('tests/'))).toBe(false);
  app = join(dir, 'app');
  execFileSync('mkdir', ['-p', app]);
  writeFileSync(join(app, 'package.json'), JSON.stringify({ name: 'app', private: true, type: 'module' }));
  // three (an optional peer, for ptri/three) and its types, as a three.js user has them
  const pkg = JSON.parse(readFileSync(join(root, 'package.json'), 'utf8'));
  const three = `three@${pkg.devDependencies.three}`;
  const types = `@types/three@${pkg.devDependencies['@types/three']}`;
  execFileSync('npm', ['install', '--no-audit', '--no-fund', '--loglevel=error', join(dir, filename), three, types], { cwd: app });
}, 180_000);

describe('the packed package', () => {
  it('runs the README example in plain Node', () => {
    const readme = readFileSync(join(root, 'README.md'), 'utf8');
    const m = /<!-- example:start -->\s*```js\n([\s\S]*?)```/.exec(readme);
    expect(m).not.toBeNull();
    writeFileSync(join(app, 'example.mjs'), m![1]);
    const out = execFileSync('node', ['example.mjs'], { cwd: app, encoding: 'utf8' }).trim().split('\n');
    expect(out[0]).toBe('9997 19996 10000');
    expect(out[1]).toBe('100 true');
    expect(out[2]).toBe('true true true true');
  });

  it('works inside a worker thread', () => {
    writeFileSync(
      join(app, 'worker.mjs'),
      `import { init, points, buildHull } from 'ptri';
       import { parentPort } from 'node:worker_threads';
       await init();
       const h = buildHull(points('in-ball', 5000, 2));
       parentPort.postMessage(h.snapshot(h.length - 1).faceCount);`,
    );
    writeFileSync(
      join(app, 'main.mjs'),
      `import { Worker } from 'node:worker_threads';
       const w = new Worker(new URL('./worker.mjs', import.meta.url));
       w.on('message', (n) => { console.log(n); process.exit(0); });
       w.on('error', (e) => { console.error(e); process.exit(1); });`,
    );
    const n = Number(execFileSync('node', ['main.mjs'], { cwd: app, encoding: 'utf8' }).trim());
    expect(n).toBeGreaterThan(100);
  });

  it('loads the threaded build with a pool of two worker threads (initThreads)', () => {
    writeFileSync(
      join(app, 'threads.mjs'),
      `import { initThreads, threadCount, points, buildHull } from 'ptri';
       const t = await initThreads({ threads: 2 });
       const h = buildHull(points('in-ball', 5000, 2));
       console.log(t.threaded, t.threads, threadCount(), h.snapshot(h.length - 1).faceCount);`,
    );
    const [threaded, n, count, faces] = execFileSync('node', ['threads.mjs'], { cwd: app, encoding: 'utf8' }).trim().split(' ');
    expect([threaded, n, count]).toEqual(['true', '2', '2']);
    expect(Number(faces)).toBeGreaterThan(100);
  });

  it('has types that a TypeScript user can check against', () => {
    writeFileSync(
      join(app, 'use.ts'),
      `import { init, points, buildHull, type History } from 'ptri';
       import { snapshotGeometry } from 'ptri/three';
       await init();
       const h: History = buildHull(points('on-sphere', 100, 1), { history: 'every:4' });
       const n: number = h.snapshot(0).faceCount;
       void snapshotGeometry; void n;`,
    );
    writeFileSync(
      join(app, 'tsconfig.json'),
      JSON.stringify({ compilerOptions: { target: 'ES2022', module: 'ESNext', moduleResolution: 'Bundler', strict: true, noEmit: true, skipLibCheck: false, types: [], lib: ['ES2022', 'DOM', 'ESNext.Disposable'] }, files: ['use.ts'] }),
    );
    const tsc = join(root, 'node_modules', '.bin', 'tsc');
    execFileSync(tsc, ['-p', '.'], { cwd: app, encoding: 'utf8' });
  });

  it('bundles with Vite, the wasm file emitted as an asset, and the bundle runs in Chromium from a plain HTTP server, its worker on the threaded build where the server sends COOP/COEP', async () => {
    writeFileSync(join(app, 'index.html'), '<!doctype html><link rel="icon" href="data:,"><script type="module" src="./web.js"></script>');
    writeFileSync(
      join(app, 'web.js'),
      `import { init, points, buildHull } from 'ptri';
       await init();
       const n = String(buildHull(points('on-sphere', 1000, 1)).length);
       // threads in a worker (Vite's default worker format, iife): the threaded build where the page is isolated
       const w = new Worker(new URL('./threads-worker.js', import.meta.url), { type: 'module' });
       w.onmessage = (e) => { document.body.textContent = n + ' ' + e.data; };
       w.onerror = (e) => { document.body.textContent = n + ' worker error ' + e.message; };`,
    );
    writeFileSync(
      join(app, 'threads-worker.js'),
      `import { initThreads, points, buildHull } from 'ptri';
       initThreads({ threads: 2 }).then((t) => postMessage(t.threaded + ' ' + t.threads + ' ' + buildHull(points('in-ball', 2000, 3)).length), (e) => postMessage('error ' + e.message));`,
    );
    const vite = join(root, 'node_modules', '.bin', 'vite');
    execFileSync(vite, ['build', '--logLevel', 'error'], { cwd: app, encoding: 'utf8' });
    const assets = readdirSync(join(app, 'dist', 'assets'));
    expect(assets.some((f) => f.endsWith('.wasm'))).toBe(true);
    expect(assets.some((f) => f.endsWith('.js'))).toBe(true);
    expect(existsSync(join(app, 'dist', 'index.html'))).toBe(true);
    if (!existsSync(CHROMIUM) && process.env.PTRI_ALLOW_SKIP === '1') return;
    // and run where it is meant to: a browser, from a plain static server (with COOP/COEP, then without)
    await init();
    const lib = buildHull(points('in-ball', 2000, 3));
    const hull = lib.length;
    lib.free();
    for (const [headers, threads] of [[ISOLATION, 'true 2'], [{}, 'false 0']] as const) {
      const site = await serveDir(join(app, 'dist'), headers);
      const browser = await chromium.launch({ executablePath: CHROMIUM, args: ['--headless', '--no-sandbox', '--disable-gpu', '--no-first-run'] });
      try {
        const page = await browser.newPage();
        const problems: string[] = [];
        page.on('pageerror', (e) => problems.push(String(e)));
        page.on('console', (m) => m.type() === 'error' && problems.push(m.text()));
        await page.goto(site.url);
        // the hull of 1,000 points on a sphere: 997 versions (996 steps after the first tetrahedron);
        // then the worker's: threaded or not, and its hull the library's
        await page.waitForFunction(() => document.body.textContent!.split(' ').length >= 2, undefined, { timeout: 60_000 });
        expect(await page.textContent('body')).toBe(`997 ${threads} ${hull}`);
        expect(problems, problems.join('\n')).toEqual([]);
      } finally {
        await browser.close();
        await site.close();
      }
    }
  }, 120_000);
});

// Screenshots of the three pages for the README, from the real site: the production build
// (`vite build`) served by `vite preview`, driven in headless Chromium at 1440×900 and as a phone
// (390×844). Writes docs/screenshots/{hull,terrain,delaunay}-{desktop,phone}.png.
// Run: npm run screenshots (after the WASM build: npm start or npm test do it).
import { mkdirSync } from 'node:fs';
import { chromium } from 'playwright-core';
import { build, preview } from 'vite';

const config = new URL('../vite.config.ts', import.meta.url).pathname;
const out = new URL('../docs/screenshots/', import.meta.url).pathname;
mkdirSync(out, { recursive: true });
await build({ configFile: config, logLevel: 'error' });
const server = await preview({ configFile: config, preview: { port: 4174, strictPort: false }, logLevel: 'error' });
const base = server.resolvedUrls.local[0];
const browser = await chromium.launch({
  executablePath: process.env.PTRI_CHROMIUM ?? '/usr/bin/chromium',
  args: ['--headless', '--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run', '--disable-background-networking', '--disable-component-update', '--disable-sync', '--use-angle=swiftshader', '--enable-unsafe-swiftshader'],
});
const screens = {
  desktop: { viewport: { width: 1440, height: 900 } },
  phone: { viewport: { width: 390, height: 844 }, isMobile: true, hasTouch: true, deviceScaleFactor: 2 },
};
// what each page shows: the hull at an early step before its tent (its lit faces), the terrain
// at a coarse level, the Delaunay triangulation part-way with its pending points
const pages = {
  hull: '',
  terrain: 'terrain.html?dem=jacksboro.asc&err=2&max=200000&points=3000&look=hillshade&z=3',
  delaunay: 'delaunay.html?family=gaussian&n=2000&seed=3&step=700',
};
const problems = [];
for (const [name, path] of Object.entries(pages)) {
  for (const [screen, options] of Object.entries(screens)) {
    const ctx = await browser.newContext(options);
    const page = await ctx.newPage();
    page.on('pageerror', (e) => problems.push(`${name} ${screen}: ${e}`));
    await page.goto(base + path);
    await page.waitForFunction(() => document.body.dataset.state === 'ready' && document.body.dataset.shown && (!window.ptriView?.settled || window.ptriView.settled()), undefined, {
      timeout: 180_000,
    });
    await page.waitForTimeout(1200); // the drawing worker's frame, the camera's damping
    const file = `${out}${name}-${screen}.png`;
    await page.screenshot({ path: file });
    console.log(`wrote ${file}`);
    await ctx.close();
  }
}
await browser.close();
await new Promise((r) => server.httpServer.close(r));
if (problems.length) {
  console.error(problems.join('\n'));
  process.exit(1);
}

import { chromium } from 'playwright-core';
import { createServer } from 'vite';
const root = '/work/main/';
const server = await createServer({ configFile: `${root}vite.config.ts`, server: { port: 5302 }, logLevel: 'error' });
await server.listen();
const url = server.resolvedUrls.local[0];
const browser = await chromium.launch({ executablePath: '/usr/bin/chromium', args: ['--headless', '--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run', '--disable-background-networking', '--disable-component-update', '--disable-sync', '--use-angle=swiftshader', '--enable-unsafe-swiftshader'] });
const errs = [];
async function page(w, h, path, mobile = false) {
  const p = await browser.newPage({ viewport: { width: w, height: h }, isMobile: mobile, hasTouch: mobile, deviceScaleFactor: mobile ? 2 : 1 });
  p.on('console', (m) => { if (m.type() === 'error') errs.push(path + ': ' + m.text()); });
  p.on('pageerror', (e) => errs.push(path + ': ' + String(e)));
  await p.goto(url + path);
  return p;
}
for (const [path, name] of [['terrain.html', 'terrain'], ['delaunay.html', 'delaunay']]) {
  for (const [w, h, mob, tag] of [[1440, 900, false, 'desktop'], [390, 844, true, 'phone']]) {
    const p = await page(w, h, path, mob);
    await p.waitForFunction(() => document.body.dataset.state === 'ready' && document.body.dataset.shown, undefined, { timeout: 90000 });
    await p.waitForTimeout(800);
    await p.screenshot({ path: `/tmp/shot-${name}-${tag}.png` });
    console.log(name, tag, await p.evaluate(() => document.body.dataset.shown), (await p.textContent('[data-testid$="caption"]'))?.slice(0, 120));
    await p.close();
  }
}
console.log('errors', errs);
await browser.close(); await server.close();

// The page of `magdot view` in headless Chromium (Debian's chromium, driven
// by puppeteer-core), checked from the page's own state:
//   live:     snapshots of the drawn segment poses (window.magdotView.poses())
//             while frames come, until none came for IDLE seconds; the
//             services the status panel shows;
//   playback: the poses at four places of the time slider.
// Prints "ready" once the page's socket is open. Writes OUT_DIR/snapshots.csv (stamp_ns,segment,x_mm,y_mm,z_mm,qw,qx,qy,qz),
// OUT_DIR/services.txt and a screenshot OUT_DIR/view_MODE.png. Fails on a
// console error, a page error, a failed request, or any request that is
// not to the viewer itself (the page needs no network).
//
//   node check_view.mjs URL live|playback OUT_DIR [IDLE_S] [TIMEOUT_S]
import { writeFileSync } from 'node:fs';
import puppeteer from 'puppeteer-core';

const [url, mode, outDir, idleArg = '4', timeoutArg = '240'] = process.argv.slice(2);
const idleMs = Number(idleArg) * 1000, timeoutMs = Number(timeoutArg) * 1000;
const origin = new URL(url).origin;
const problems = [];
const browser = await puppeteer.launch({
  executablePath: process.env.CHROMIUM || '/usr/bin/chromium',
  headless: true,
  // WebGL without a GPU: SwiftShader, as on any headless machine.
  args: ['--no-sandbox', '--use-angle=swiftshader', '--enable-unsafe-swiftshader', '--window-size=1400,800'],
});
let code = 0;
try {
  const page = await browser.newPage();
  await page.setViewport({ width: 1400, height: 800 });
  await page.setRequestInterception(true);
  page.on('request', (r) => {
    const u = r.url();
    if (u.startsWith(origin) || u.startsWith(origin.replace('http', 'ws')) || u.startsWith('data:')) return r.continue();
    problems.push(`a request off the viewer: ${u}`);
    r.abort();
  });
  page.on('console', (m) => { if (m.type() === 'error') problems.push(`console error: ${m.text()}`); });
  page.on('pageerror', (e) => problems.push(`page error: ${e.message}`));
  page.on('requestfailed', (r) => { if (!problems.some((p) => p.includes(r.url()))) problems.push(`request failed: ${r.url()} ${r.failure()?.errorText}`); });
  await page.goto(url, { waitUntil: 'load', timeout: 30000 });
  // "ready" once the page's socket is open: a live test starts the services then.
  await page.waitForFunction(() => window.magdotView && window.magdotView.connected, { timeout: 30000, polling: 100 });
  console.log('ready');
  await page.waitForFunction(() => window.magdotView && window.magdotView.frames > 0, { timeout: timeoutMs, polling: 100 });
  const rows = ['stamp_ns,segment,x_mm,y_mm,z_mm,qw,qx,qy,qz'];
  const take = async () => {
    const p = await page.evaluate(() => window.magdotView.poses());
    for (const [id, v] of Object.entries(p.segments)) rows.push([p.stamp_ns, id, ...v].join(','));
    return p;
  };
  const services = new Set();
  if (mode === 'live') {
    const start = Date.now();
    let last = -1, lastChange = Date.now(), shot = false;
    while (Date.now() - start < timeoutMs) {
      const f = await page.evaluate(() => window.magdotView.frames);
      if (f !== last) last = f, lastChange = Date.now();
      else if (Date.now() - lastChange > idleMs) break;
      await take();
      for (const s of await page.$$eval('#status tbody tr', (trs) => trs.map((t) => t.dataset.service))) services.add(s);
      if (!shot && f > 200) {
        await page.screenshot({ path: `${outDir}/view_live.png` });
        shot = true;
      }
      await new Promise((r) => setTimeout(r, 150));
    }
    if (!shot) await page.screenshot({ path: `${outDir}/view_live.png` });
  } else {
    const n = await page.evaluate(() => (window.magdotView.recording || []).length);
    if (!n) throw new Error('no recording on the page');
    for (const i of [0, Math.floor(n / 3), Math.floor((2 * n) / 3), n - 1]) {
      await page.evaluate((k) => window.magdotView.seek(k), i);
      await take();
    }
    await page.evaluate((k) => window.magdotView.seek(k), Math.floor(n / 2));
    await page.screenshot({ path: `${outDir}/view_playback.png` });
  }
  writeFileSync(`${outDir}/snapshots.csv`, rows.join('\n') + '\n');
  writeFileSync(`${outDir}/services.txt`, [...services].sort().join('\n') + '\n');
  console.log(`check_view: ${mode}: ${rows.length - 1} segment poses, services ${[...services].sort().join(' ')}`);
} catch (e) {
  problems.push(`${e.message}`);
} finally {
  await browser.close();
}
for (const p of problems) console.error(`check_view: ${p}`), (code = 1);
process.exit(code);

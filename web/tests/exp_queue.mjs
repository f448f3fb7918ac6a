import { chromium } from "playwright-core";
import { common, webgpu, firstSlider, serveDist, started } from "./harness.mjs";
const { base, stop } = await serveDist();
const b = await chromium.launch({ executablePath: "/usr/bin/chromium", headless: true, args: [...common, ...webgpu] });
const page = await (await b.newContext({ viewport: { width: 1366, height: 800 } })).newPage();
await page.addInitScript(() => {
  window.__log = [];
  const tex = GPUCanvasContext.prototype.getCurrentTexture;
  GPUCanvasContext.prototype.getCurrentTexture = function () { window.__log.push(["T", performance.now()]); return tex.call(this); };
  const sub = GPUQueue.prototype.submit;
  GPUQueue.prototype.submit = function (bufs) {
    const e = ["S", performance.now(), null];
    window.__log.push(e);
    const r = sub.call(this, bufs);
    this.onSubmittedWorkDone().then(() => { e[2] = performance.now(); });
    return r;
  };
});
await page.goto(`${base}#robot=ur5${process.env.HASH ?? ""}`);
await started(page);
await page.waitForTimeout(1500);
const s = firstSlider(await page.evaluate(() => window.jaclab.layout()));
const x0 = s.x + 20, x1 = s.x + 90;
await page.evaluate(() => { window.__log = []; });
await page.mouse.move(x0, s.y); await page.mouse.down();
const t0 = Date.now();
for (;;) { const u = (Date.now() - t0) / 2000; if (u >= 1) break; await page.mouse.move(x0 + (x1 - x0) * (0.5 - 0.5 * Math.cos(2 * Math.PI * u)), s.y); await new Promise((r) => setTimeout(r, 16)); }
await page.mouse.up();
await page.waitForTimeout(800);
const log = await page.evaluate(() => window.__log);
const z = log[0][1];
console.log(log.map((e) => e[0] === "T" ? `|${(e[1] - z).toFixed(0)}` : `S${(e[1] - z).toFixed(0)}+${e[2] === null ? "?" : (e[2] - e[1]).toFixed(0)}`).join(" "));
await b.close(); stop();

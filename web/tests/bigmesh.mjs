// Measures a 1 M-triangle binary STL opened through the page (with a URDF that uses it): the
// longest tasks ([start after the open call, duration] in ms) and frame gaps while it loads
// and is first drawn, the median frame before (`baseFrames`), when state().loading reached 0
// (`read`). Prints numbers; run by hand: node web/tests/bigmesh.mjs [triangles]
import { chromium } from "playwright-core";
import { askForBundle, common, backends, serveDist } from "./harness.mjs";

const triangles = Number(process.argv[2] ?? 1000000);
const { base, stop } = await serveDist();
try {
  for (const [mode, args] of backends) {
    const browser = await chromium.launch({ executablePath: "/usr/bin/chromium", headless: true, args: [...common, ...args] });
    // (The WebGPU browser's page asks for the WebGPU bundle, as the tests' do.)
    const page = await (await askForBundle(await browser.newContext({ viewport: { width: 1400, height: 1000 } }), args)).newPage();
    page.on("console", (m) => { if (m.text().startsWith("SLICE")) console.log(mode, m.text()); });
    await page.goto(base);
    await page.waitForFunction(() => document.body.dataset.status === "ready", null, { timeout: 60000 });
    const result = await page.evaluate(async (n) => {
      // A finely cut sphere of radius 0.2 m (a surface, as CAD exports are): rings × 2·rings
      // quads, two triangles each, about n triangles.
      const rings = Math.max(2, Math.round(Math.sqrt(n / 4)));
      const count = rings * 2 * rings * 2;
      const bytes = new ArrayBuffer(84 + 50 * count);
      const view = new DataView(bytes);
      view.setUint32(80, count, true);
      const point = (i, j) => {
        const t = Math.PI * i / rings, p = Math.PI * j / rings;
        return [0.2 * Math.sin(t) * Math.cos(p), 0.2 * Math.sin(t) * Math.sin(p), 0.2 * Math.cos(t)];
      };
      let at = 84;
      const put = (a, b, c) => {
        [a, b, c].forEach((v, k) => v.forEach((x, d) => view.setFloat32(at + 12 + 12 * k + 4 * d, x, true)));
        at += 50;
      };
      for (let i = 0; i < rings; i += 1) {
        for (let j = 0; j < 2 * rings; j += 1) {
          const [a, b, c, d] = [point(i, j), point(i + 1, j), point(i + 1, j + 1), point(i, j + 1)];
          put(a, b, c);
          put(a, c, d);
        }
      }
      const urdf = `<robot name="big"><link name="base"/><link name="l1"><visual><geometry><mesh filename="big.stl"/></geometry></visual></link>
        <joint name="j1" type="revolute"><parent link="base"/><child link="l1"/><axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint></robot>`;
      // The frame time without the mesh, for comparison: ten redraws asked for by set().
      const frame = () => new Promise((r) => requestAnimationFrame(() => r(performance.now())));
      const base = [];
      for (let i = 0; i < 10; i += 1) {
        const t0 = await frame();
        window.jaclab.set({ q: [0.3 + 0.01 * i, -1.2, 1.4, -1.6, -1.4, 0.2].slice(0, window.jaclab.state().q.length) });
        await frame();
        base.push(await frame() - t0);
      }
      base.sort((a, b) => a - b);
      const gaps = [];
      const tasks = [];
      let started = 0;
      new PerformanceObserver((list) => {
        for (const e of list.getEntries()) tasks.push([Math.round(e.startTime - started), Math.round(e.duration)]);
      }).observe({ type: "longtask" });
      let last = performance.now();
      let running = true;
      const tick = () => { const now = performance.now(); gaps.push(now - last); last = now; if (running) requestAnimationFrame(tick); };
      requestAnimationFrame(tick);
      started = performance.now();
      let read = null;
      await window.jaclab.open([new File([urdf], "big.urdf"), new File([bytes], "big.stl")]);
      const opened = performance.now() - started;
      while (performance.now() - started < 40000) {
        await new Promise((r) => setTimeout(r, 100));
        const s = window.jaclab.state();
        if (read === null && s.loading === 0) read = Math.round(performance.now() - started);
        // Four more seconds after the reading, for the upload to the GPU and the first draws.
        if (read !== null && performance.now() - started > read + 4000) break;
      }
      running = false;
      const s = window.jaclab.state();
      return { triangles: count, read, baseFrames: Math.round(base[5] / 2), opened: Math.round(opened), worstGap: Math.round(Math.max(...gaps)), gaps: gaps.filter((g) => g > 50).map(Math.round),
        tasks, robot: s.robot, error: s.error, missing: s.missing_meshes,
        memory: performance.memory ? Math.round(performance.memory.usedJSHeapSize / 1e6) : null };
    }, triangles);
    console.log(mode, JSON.stringify(result));
    await browser.close();
  }
} finally {
  stop();
}

// Measures a 1 M-triangle binary STL opened through the page (with a URDF that uses it): the
// longest tasks and frame gaps while it loads and is first drawn, and memory. Prints numbers;
// run by hand: node web/tests/bigmesh.mjs [triangles]
import { chromium } from "playwright-core";
import { common, backends, serveDist } from "./harness.mjs";

const triangles = Number(process.argv[2] ?? 1000000);
const { base, stop } = await serveDist();
try {
  for (const [mode, args] of backends) {
    const browser = await chromium.launch({ executablePath: "/usr/bin/chromium", headless: true, args: [...common, ...args] });
    const page = await browser.newPage({ viewport: { width: 1400, height: 1000 } });
    await page.goto(base);
    await page.waitForFunction(() => document.body.dataset.status === "ready", null, { timeout: 60000 });
    const result = await page.evaluate(async (n) => {
      // A sphere-ish cloud of small triangles.
      const bytes = new ArrayBuffer(84 + 50 * n);
      const view = new DataView(bytes);
      view.setUint32(80, n, true);
      let seed = 1;
      const rand = () => { seed = (seed * 1103515245 + 12345) % 2147483648; return seed / 2147483648 - 0.5; };
      for (let i = 0; i < n; i += 1) {
        const at = 84 + 50 * i;
        const cx = rand() * 0.2, cy = rand() * 0.2, cz = rand() * 0.2;
        for (let v = 0; v < 3; v += 1) {
          view.setFloat32(at + 12 + 12 * v, cx + rand() * 0.01, true);
          view.setFloat32(at + 16 + 12 * v, cy + rand() * 0.01, true);
          view.setFloat32(at + 20 + 12 * v, cz + rand() * 0.01, true);
        }
      }
      const urdf = `<robot name="big"><link name="base"/><link name="l1"><visual><geometry><mesh filename="big.stl"/></geometry></visual></link>
        <joint name="j1" type="revolute"><parent link="base"/><child link="l1"/><axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint></robot>`;
      const gaps = [];
      const tasks = [];
      new PerformanceObserver((list) => { for (const e of list.getEntries()) tasks.push(Math.round(e.duration)); }).observe({ type: "longtask" });
      let last = performance.now();
      let running = true;
      const tick = () => { const now = performance.now(); gaps.push(now - last); last = now; if (running) requestAnimationFrame(tick); };
      requestAnimationFrame(tick);
      const started = performance.now();
      await window.jaclab.open([new File([urdf], "big.urdf"), new File([bytes], "big.stl")]);
      const opened = performance.now() - started;
      while (performance.now() - started < 20000) {
        await new Promise((r) => setTimeout(r, 100));
        const s = window.jaclab.state();
        if (s.robot.startsWith("upload:") && s.loading === 0 && performance.now() - started > 3000) break;
      }
      running = false;
      const s = window.jaclab.state();
      return { opened: Math.round(opened), worstGap: Math.round(Math.max(...gaps)), gaps: gaps.filter((g) => g > 50).map(Math.round),
        tasks, robot: s.robot, error: s.error, missing: s.missing_meshes,
        memory: performance.memory ? Math.round(performance.memory.usedJSHeapSize / 1e6) : null };
    }, triangles);
    console.log(mode, JSON.stringify(result));
    await browser.close();
  }
} finally {
  stop();
}

// Browser tests of exploring singularities, on both backends: the manipulability map window
// opened by set({map}) computes progressively (state().map.progress reaches 1 without the page
// freezing), draws its singular curves, and a click on the map (where layout().map says it is)
// moves those two joints and nothing else; a bad map request is refused with a readable error;
// the snap button's state is reachable through state().
import { chromium } from "playwright-core";
import { check, onEachBackend, serveDist } from "./harness.mjs";

const { base, stop } = await serveDist();
const UR5_Q = [0.3, -1.2, 1.4, -1.6, -1.4, 0.2];

async function run(browser, mode) {
  const context = await browser.newContext({ viewport: { width: 1400, height: 1000 } });
  const page = await context.newPage();
  const errors = [];
  page.on("console", (m) => { if (m.type() === "error") errors.push(m.text()); });
  page.on("pageerror", (e) => errors.push(`${e}`));
  try {
    await page.goto(base);
    await page.waitForFunction(() => document.body?.dataset.status === "ready", null, { timeout: 60000 });
    // Progress is visible while the map fills in, frame by frame: read in the page at every
    // animation frame (a poll from the test can miss the frames in between when the page is busy).
    await page.evaluate((q) => {
      window.jaclabMapProgress = [];
      const tick = () => {
        const p = window.jaclab.state().map?.progress;
        if (p !== undefined) window.jaclabMapProgress.push(p);
        if (p !== 1) requestAnimationFrame(tick);
      };
      window.jaclab.set({ robot: "ur5", q, map: { joints: [2, 3], size: 128 } });
      requestAnimationFrame(tick);
    }, UR5_Q);
    const seen = new Set();
    const started = Date.now();
    let map = null;
    while (Date.now() - started < 60000) {
      map = (await page.evaluate(() => window.jaclab.state())).map;
      seen.add(map?.progress);
      if (map?.progress === 1) break;
      await page.waitForTimeout(20);
    }
    const seconds = (Date.now() - started) / 1000;
    for (const p of await page.evaluate(() => window.jaclabMapProgress)) seen.add(p);
    check(map?.progress === 1 && map.singular_curves >= 1 && map.error === null,
      `${mode}: set({map: {joints: [2, 3]}}) computes a 128×128 map in ${seconds.toFixed(2)} s with ${map?.singular_curves} singular curves`);
    check([...seen].some((p) => p > 0 && p < 1) || seconds < 0.2,
      `${mode}: the map fills in progressively (progress seen: ${[...seen].map((p) => p?.toFixed?.(2)).join(", ")})`);
    const layout = await page.evaluate(() => window.jaclab.layout());
    check(Array.isArray(layout.map) && layout.map[2] > 100 && layout.map[3] > 100,
      `${mode}: layout().map gives the picture's rectangle (${layout.map?.map((v) => Math.round(v)).join(", ")})`);
    const [x, y, w, h] = layout.map;
    await page.mouse.click(x + 0.25 * w, y + 0.75 * h);
    await page.waitForTimeout(300);
    const after = await page.evaluate(() => window.jaclab.state());
    const [x0, x1] = after.map.x_range;
    const [y0, y1] = after.map.y_range;
    const expectX = x0 + 0.25 * (x1 - x0);
    const expectY = y0 + 0.25 * (y1 - y0);
    const cell = (x1 - x0) / 128;
    check(Math.abs(after.q[1] - expectX) < 3 * cell && Math.abs(after.q[2] - expectY) < 3 * cell,
      `${mode}: a click on the map sets q2 = ${after.q[1].toFixed(3)}, q3 = ${after.q[2].toFixed(3)} (expected ≈ ${expectX.toFixed(3)}, ${expectY.toFixed(3)})`);
    check(after.q[0] === 0.3 && after.q[3] === -1.6 && after.q[4] === -1.4 && after.q[5] === 0.2 && after.map.progress === 1,
      `${mode}: the other joints stay and the map is kept`);
    // A 256 × 256 map: the time spent computing it (cells and curves; the frames between its
    // slices not counted) is printed for benches/README.md.
    await page.evaluate(() => window.jaclab.set({ map: { joints: [2, 3], size: 256 } }));
    await page.waitForFunction(() => window.jaclab.state().map?.progress === 1 && window.jaclab.state().map?.size === 256,
      null, { timeout: 60000 });
    const big = (await page.evaluate(() => window.jaclab.state())).map;
    check(big.compute_ms > 0 && big.singular_curves >= 1,
      `${mode}: a 256×256 map takes ${big.compute_ms.toFixed(1)} ms of computing in the browser (${big.singular_curves} curves)`);
    let refused = null;
    try { await page.evaluate(() => window.jaclab.set({ map: { joints: [3, 3] } })); } catch (e) { refused = `${e}`; }
    check(refused?.includes("two different joints"), `${mode}: set({map: {joints: [3, 3]}}) is refused: ${refused?.slice(0, 90)}`);
    await page.evaluate(() => window.jaclab.set({ map: null }));
    const closed = await page.evaluate(() => window.jaclab.state());
    check(closed.map === null && closed.snap === null && closed.self_motion === null,
      `${mode}: set({map: null}) closes the map; snap and self_motion are null until used`);
    check(errors.length === 0, `${mode}: no console errors${errors.length ? `: ${errors.join(" | ")}` : ""}`);
  } finally {
    await context.close();
  }
}

await onEachBackend(chromium, run, stop);

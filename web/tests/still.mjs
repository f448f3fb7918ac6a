// How long a changed still picture holds the page's thread (a measurement, not a test; CI does
// not run it): on each backend at 1366×800, eight window.jaclab.set() calls a second apart on
// #robot=ur5 (each moves the first joint, so each frame after it draws a new full picture),
// then every task over 50 ms after ready (Long Tasks API) and how long after each set() the
// view showed the new picture at full resolution (state().display.quality.last_render_scale is
// 1 and the app's frame counter has moved on).
//
//   node web/tests/still.mjs [--rounds N=1] [--robot ur5] [--backend webgpu|webgl2]   (serves web/dist: bash web/build.sh)
//
// JACLAB_DIST=DIR measures another build; JACLAB_HASH (e.g. "&quality=full": every picture drawn
// in its frame, as before the pictures between frames) is added to the app's link. benches/README.md keeps what it found.
import { chromium } from "playwright-core";
import { backends, serveDist, started, withFreshProfile } from "./harness.mjs";

const args = process.argv.slice(2);
const option = (name, fallback) => (args.includes(name) ? args[args.indexOf(name) + 1] : fallback);
const rounds = Number(option("--rounds", 1));
const robot = option("--robot", "ur5");
const onlyBackend = option("--backend", null);
const SETS = 8;
const { base, stop } = await serveDist();
const f0 = (x) => (Number.isFinite(x) ? x.toFixed(0) : "-");

try {
  for (const [name, flags, mode] of backends.filter(([, , m]) => !onlyBackend || m === onlyBackend)) {
    for (let round = 0; round < rounds; round += 1) {
      const result = await withFreshProfile(chromium, flags, { width: 1366, height: 800 }, async (context, page) => {
        await page.addInitScript(() => {
          window.__tasks = [];
          new PerformanceObserver((list) => {
            for (const e of list.getEntries()) window.__tasks.push([e.startTime, e.duration]);
          }).observe({ type: "longtask", buffered: true });
        });
        const query = mode === "webgl2" ? "?backend=webgl2" : "";
        await page.goto(`${base}/${query}#robot=${robot}${process.env.JACLAB_HASH ?? ""}`);
        await started(page);
        // (Past the first frames and the unseen reduced picture of a still view.)
        await page.waitForTimeout(1500);
        const from = await page.evaluate(() => performance.now());
        const shownAfter = [];
        for (let i = 1; i <= SETS; i += 1) {
          const q1 = 0.3 * i;
          shownAfter.push(await page.evaluate(async (q1) => {
            const before = window.jaclab.state();
            const t0 = performance.now();
            const q = [...before.q];
            q[0] = q1;
            window.jaclab.set({ q });
            // (A frame drawn after the set, full, with the new q.)
            const frames = before.frames;
            for (;;) {
              await new Promise((r) => setTimeout(r, 5));
              const s = window.jaclab.state();
              if (s.frames > frames + 1 && Math.abs(s.q[0] - q1) < 1e-12 && s.display.quality.last_render_scale === 1) {
                return performance.now() - t0;
              }
              if (performance.now() - t0 > 5000) return NaN;
            }
          }, q1));
          await page.waitForTimeout(1000);
        }
        const tasks = (await page.evaluate(() => window.__tasks)).filter(([t]) => t >= from).map(([, d]) => d);
        const marks = await page.evaluate(() => ({
          between: performance.getEntriesByName("jaclab:picture-between-frames").length,
          backend: window.jaclab.state().backend,
        }));
        return { tasks, shownAfter, marks };
      });
      const over100 = result.tasks.filter((d) => d > 100);
      console.log(`${name} (${result.marks.backend}) round ${round + 1}: tasks over 50 ms ${result.tasks.length}, over 100 ms ${over100.length}, longest ${f0(Math.max(0, ...result.tasks))} ms [${result.tasks.map(f0).join(" ")}]; full picture shown after set(): ${result.shownAfter.map(f0).join(" ")} ms; drawn between frames: ${result.marks.between ? "yes" : "no"}`);
    }
  }
} finally {
  stop();
}

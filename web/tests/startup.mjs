// Start-up times of the built page (a measurement, not a test; CI does not run it): for each
// backend, N loads from a fresh Chromium profile (cold: nothing cached, the way a student opens
// a course link the first time), each followed by a load in a new tab of that profile (warm). Prints
// the page's own marks, milliseconds since navigation start: bundle chosen (the WebGPU adapter
// asked for) / wasm started / GPU ready / first UI (the first frame begins) / scene built (the
// panels drawn, the 3-D scene built) / ready.
//
//   node web/tests/startup.mjs [N=5]        (serves web/dist; build it with bash web/build.sh)
import { chromium } from "playwright-core";
import { backends, serveDist, started as ready, withFreshProfile } from "./harness.mjs";

const loads = Number(process.argv[2] ?? 5);
const { base, stop } = await serveDist();
const marks = (page) => page.evaluate(() => Object.fromEntries(performance.getEntriesByType("mark")
  .map((m) => [m.name.replace("jaclab:", ""), Math.round(m.startTime)])));
const phases = (m) => ["bundle-chosen", "wasm-started", "gpu-ready", "first-ui", "scene-built", "ready"].map((k) => m[k]).join("/");
const median = (xs) => [...xs].sort((a, b) => a - b)[Math.floor(xs.length / 2)];
try {
  for (const [name, args] of backends) {
    const cold = [];
    const warm = [];
    for (let i = 0; i < loads; i += 1) {
      await withFreshProfile(chromium, args, { width: 1400, height: 900 }, async (context, page) => {
        await page.goto(base);
        await ready(page);
        cold.push(await marks(page));
        // Warm: the same profile (its HTTP and code caches) in a new tab, the first one closed
        // (a reload in the same tab waits for the old page's GPU device to be torn down first).
        await page.close();
        const again = await context.newPage();
        await again.goto(base);
        await ready(again);
        warm.push(await marks(again));
      });
    }
    for (const [kind, runs] of [["cold", cold], ["warm", warm]]) {
      console.log(`${name} ${kind}: bundle chosen / wasm started / GPU ready / first UI / scene built / ready (ms): ${runs.map(phases).join("  ")}; ` +
        `median ready ${median(runs.map((m) => m.ready))} ms`);
    }
  }
} finally {
  stop();
}

// Start-up times of the built page (a measurement, not a test; CI does not run it). Every cold
// load is from a fresh Chromium profile (nothing cached: no HTTP cache, no compiled code, the
// way a student opens a course link the first time). For each backend, N rounds of:
// - cold: the link opened in a browser that is already running (Chromium launched, then left
//   idle for 2 s before the navigation, as a browser is when a student clicks a link in it);
// - warm: the same profile again (its HTTP and code caches) in a new tab, opened 2 s after the
//   first one was closed, as a student comes back to the page (a reload in the same tab waits
//   for the old page's GPU device to be torn down first; and a tab opened after the first one
//   closed is ready 0.2 s later than one opened beside it, caches or not: benches/README.md);
// - cold, browser launched: another fresh profile, navigated the moment Chromium has started,
//   as when the link itself starts the browser. Chromium's own start-up then overlaps the
//   page's: on WebGPU the first adapter request waits until its GPU process has started
//   SwiftShader. On WebGPU each round also opens, at launch, a page that does nothing but ask
//   for an adapter: when its answer comes is the browser's, whatever a page does.
// Prints the page's own marks, milliseconds since navigation start: bundle chosen (the WebGPU
// adapter answered) / wasm started / GPU ready / first UI (the first frame begins) / scene built
// (the panels drawn, the 3-D scene built) / ready, and the median of ready.
//
//   node web/tests/startup.mjs [N=5]        (serves web/dist; build it with bash web/build.sh)
//
// The WebGPU browser's pages ask for the WebGPU bundle (harness.mjs, askForBundle);
// JACLAB_QUERY=?backend=auto measures the page's own choice there (the WebGL2 bundle on this
// software adapter).
import { chromium } from "playwright-core";
import { backends, serveDist, started as ready, withFreshProfile } from "./harness.mjs";

const loads = Number(process.argv[2] ?? 5);
/** How long a "running" browser has been up before the link is opened (and idle before the
 * warm load). */
const BROWSER_RUNNING_MS = 2000;
const idle = () => new Promise((resolve) => setTimeout(resolve, BROWSER_RUNNING_MS));
const { base, stop } = await serveDist();
const query = process.env.JACLAB_QUERY ?? "";
const marks = (page) => page.evaluate(() => Object.fromEntries(performance.getEntriesByType("mark")
  .map((m) => [m.name.replace("jaclab:", ""), Math.round(m.startTime)])));
const phases = (m) => ["bundle-chosen", "wasm-started", "gpu-ready", "first-ui", "scene-built", "ready"].map((k) => m[k]).join("/");
const median = (xs) => [...xs].sort((a, b) => a - b)[Math.floor(xs.length / 2)];
const viewport = { width: 1400, height: 900 };
/** The control: a page that only asks for a WebGPU adapter (marks when it asked, and when the
 * answer came). */
const ADAPTER_ONLY = `<!doctype html><meta charset="utf-8"><title>adapter</title><script type="module">
  performance.mark("asked");
  await navigator.gpu.requestAdapter();
  performance.mark("answered");
</script>`;
try {
  for (const [name, args, backend] of backends) {
    const cold = [];
    const warm = [];
    const launched = [];
    const control = [];
    for (let i = 0; i < loads; i += 1) {
      await withFreshProfile(chromium, args, viewport, async (context, page) => {
        await idle();
        await page.goto(base + query);
        await ready(page);
        cold.push(await marks(page));
        await page.close();
        await idle();
        const again = await context.newPage();
        await again.goto(base + query);
        await ready(again);
        warm.push(await marks(again));
      });
      await withFreshProfile(chromium, args, viewport, async (_context, page) => {
        await page.goto(base + query);
        await ready(page);
        launched.push(await marks(page));
      });
      if (backend === "webgpu") {
        await withFreshProfile(chromium, args, viewport, async (context, page) => {
          await context.route(`${base}adapter-only.html`, (route) => route.fulfill({ contentType: "text/html", body: ADAPTER_ONLY }));
          await page.goto(`${base}adapter-only.html`);
          await page.waitForFunction(() => performance.getEntriesByName("answered").length > 0, null, { timeout: 60000 });
          control.push(await marks(page));
        });
      }
    }
    for (const [kind, runs] of [["cold", cold], ["warm", warm], ["cold, browser launched", launched]]) {
      console.log(`${name} ${kind}: bundle chosen / wasm started / GPU ready / first UI / scene built / ready (ms): ${runs.map(phases).join("  ")}; ` +
        `median ready ${median(runs.map((m) => m.ready))} ms`);
    }
    if (control.length) {
      console.log(`${name} adapter only, browser launched: asked / answered (ms): ${control.map((m) => `${m.asked}/${m.answered}`).join("  ")}; ` +
        `median answered ${median(control.map((m) => m.answered))} ms`);
    }
  }
} finally {
  stop();
}

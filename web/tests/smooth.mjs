// How the page answers a drag (a measurement, not a test; CI does not run it): a 3 s mouse drag
// along the rail of the first joint slider of #robot=ur5 and back, on each backend, at 1366×800 and on the phone layout
// (390×844, devicePixelRatio 3), beside the three.js page of web/tests/three-scene/ (a similar
// scene drawn by a plain WebGL page, the reference of issue 34) in the same browser, same run.
// Prints per case:
// - the requestAnimationFrame interval during the drag, median and 90th percentile (ms);
// - the app's own frames during the drag (its frame counter, state().frames), and how far q1 moved;
// - the longest pointer event (Event Timing API: from the input to the next paint, ms);
// - the longest task on the page's thread during the drag (Long Tasks API, ms);
// - the three.js page's rAF interval median (its window.__frames) on the same screen.
// With --events, every pointer event over 16 ms and every long task is listed with its time.
// With --trace PREFIX, the first desktop drag of each backend and the three.js page beside it are
// traced (CDP; PREFIX-<backend>.json and PREFIX-three.json, which Perfetto or chrome://tracing
// opens) and the busiest threads of every process are listed, with the display compositor's
// swaps where it draws on the GPU.
// benches/README.md keeps what it found.
//
//   node web/tests/smooth.mjs [--rounds N=1] [--only desktop|phone] [--trace PREFIX] [--threads] [--events] [--backend webgpu|webgl2]   (serves web/dist: bash web/build.sh)
//
// JACLAB_DIST=DIR measures another build; JACLAB_QUERY (e.g. "?backend=webgpu": the WebGPU browser
// here has a software adapter, where the page itself takes the WebGL2 bundle) and JACLAB_HASH
// (e.g. "&quality=full") are added to the app's link.
import { chromium } from "playwright-core";
import { copyFileSync, mkdtempSync, readFileSync, readdirSync, rmSync, writeFileSync } from "node:fs";
import { tmpdir } from "node:os";
import path from "node:path";
import { backends, common, firstSlider, root, serveDir, serveDist, startTrace, started } from "./harness.mjs";

const args = process.argv.slice(2);
const rounds = args.includes("--rounds") ? Number(args[args.indexOf("--rounds") + 1]) : 1;
const tracePrefix = args.includes("--trace") ? args[args.indexOf("--trace") + 1] : null;
const only = args.includes("--only") ? args[args.indexOf("--only") + 1] : null;
const threads = args.includes("--threads");
const showEvents = args.includes("--events");
const onlyBackend = args.includes("--backend") ? args[args.indexOf("--backend") + 1] : null;
const DRAG_MS = 3000;
const allScreens = [
  ["1366×800", { viewport: { width: 1366, height: 800 }, deviceScaleFactor: 1 }],
  ["phone 390×844 @3", { viewport: { width: 390, height: 844 }, deviceScaleFactor: 3, isMobile: true, hasTouch: true }],
];
const screens = allScreens.filter(([name]) => !only || (only === "phone") === name.startsWith("phone"));

// The three.js page served beside its build files (npm three@0.187.0, a dev dependency).
const anchor = mkdtempSync(path.join(tmpdir(), "jaclab-three-"));
copyFileSync(path.join(root, "web", "tests", "three-scene", "index.html"), path.join(anchor, "page.html"));
for (const f of ["three.module.js", "three.core.js"]) {
  copyFileSync(path.join(root, "web", "node_modules", "three", "build", f), path.join(anchor, f));
}
const { base, stop } = await serveDist();
const three = await serveDir(anchor);

const median = (xs) => (xs.length ? [...xs].sort((a, b) => a - b)[Math.floor(xs.length / 2)] : NaN);
const quantile = (xs, p) => (xs.length ? [...xs].sort((a, b) => a - b)[Math.min(xs.length - 1, Math.floor(xs.length * p))] : NaN);
const intervals = (ts) => ts.slice(1).map((t, i) => t - ts[i]);
const f0 = (x) => (Number.isFinite(x) ? x.toFixed(0) : "-");

/** Runs in the page before its script: keeps the browser's own requestAnimationFrame (the page
 * paces its frames on a software WebGPU adapter), and on WebGPU records each frame the app
 * draws (egui takes the canvas's texture once a frame: getCurrentTexture) with the time its
 * work was done (the frame's last submit's onSubmittedWorkDone), and the time of every pointer
 * and touch event, so that each input's wait until a frame that holds it is drawn is known. */
function instrument() {
  window.__browserRequestAnimationFrame = window.requestAnimationFrame.bind(window);
  const r = { frames: [], inputs: [] };
  window.__frames = r;
  for (const type of ["pointerdown", "pointermove", "pointerup", "touchstart", "touchmove", "touchend"]) {
    window.addEventListener(type, (e) => r.inputs.push(e.timeStamp), { capture: true, passive: true });
  }
  if (typeof GPUCanvasContext === "undefined") return;
  const texture = GPUCanvasContext.prototype.getCurrentTexture;
  GPUCanvasContext.prototype.getCurrentTexture = function () {
    r.frames.push({ at: performance.now(), done: null });
    return texture.call(this);
  };
  const submit = GPUQueue.prototype.submit;
  GPUQueue.prototype.submit = function (buffers) {
    const result = submit.call(this, buffers);
    const frame = r.frames[r.frames.length - 1];
    if (frame) this.onSubmittedWorkDone().then(() => { frame.done = performance.now(); });
    return result;
  };
}

/** Starts recording in the page: rAF times, event timings, long tasks. */
const record = (page) => page.evaluate(() => {
  const r = { raf: [], events: [], long: [], frames0: window.jaclab?.state?.().frames ?? 0, start: performance.now() };
  window.__smooth = r;
  // (The browser's own requestAnimationFrame, taken before the page's script paces its frames.)
  const raf = window.__browserRequestAnimationFrame ?? requestAnimationFrame;
  const tick = (t) => { if (window.__smooth === r) { r.raf.push(t); raf(tick); } };
  raf(tick);
  new PerformanceObserver((l) => { for (const e of l.getEntries()) r.events.push([e.name, e.duration, e.startTime]); })
    .observe({ type: "event", durationThreshold: 16 });
  new PerformanceObserver((l) => { for (const e of l.getEntries()) r.long.push([e.duration, e.startTime]); })
    .observe({ type: "longtask" });
});
/** Stops recording; what was recorded (the app's frames counted since the start). */
const collect = (page) => page.evaluate(async () => {
  // (Event timings of the last events arrive after their paint.)
  await new Promise((resolve) => setTimeout(resolve, 300));
  const r = window.__smooth;
  window.__smooth = null;
  // The app's drawn frames (WebGPU) that began during the recording, and each input's wait
  // from its event until the work of the first frame begun after it was done.
  const f = window.__frames;
  const t0 = r.raf[0] ?? Infinity;
  const drawn = f ? f.frames.filter((x) => x.at >= t0 && x.done !== null) : [];
  const timed = drawn.length ? f.inputs.filter((t) => t >= t0).map((t) => [t - t0, drawn.find((x) => x.at > t)?.done - t]).filter(([, w]) => Number.isFinite(w)) : [];
  const marks = performance.getEntriesByType("mark").map((m) => m.name.replace("jaclab:", ""));
  return { ...r, frames: (window.jaclab?.state?.().frames ?? 0) - r.frames0, dragFrames: r.framesEnd - r.frames0, dragMs: r.end - r.start, drawn: drawn.map((x) => x.at - t0), gpu: drawn.map((x) => x.done - x.at), timed, marks };
});

/** A drag of DRAG_MS along the slider row (a move every 16 ms of wall time, as a hand moves;
 * the moves wait for the page as real input does). */
async function drag(page, slider, touch) {
  // Along the slider's rail (its box in the accessibility mirror, which lies on the widget),
  // from a tenth in to a tenth from its end and back: the joint moves all the time. (Until
  // 12-24 the drag went 260 px right of the row's start, past the end of the desktop's 100 px
  // rail: for half of the drag the joint stood at its limit and the view was not drawn.)
  const rail = await page.evaluate(([x, y]) => {
    const box = [...document.querySelectorAll("#jaclab_a11y [role=slider]")].map((e) => e.getBoundingClientRect())
      .find((r) => r.left <= x && x <= r.right && r.top <= y && y <= r.bottom);
    return box ? [box.left, box.right] : null;
  }, [slider.x + 22, slider.y]);
  if (!rail) throw new Error(`no slider in the accessibility mirror at (${slider.x + 22}, ${slider.y})`);
  const x0 = rail[0] + 0.1 * (rail[1] - rail[0]);
  const x1 = rail[1] - 0.1 * (rail[1] - rail[0]);
  const at = (s) => x0 + (x1 - x0) * (0.5 - 0.5 * Math.cos(2 * Math.PI * s));
  const cdp = touch ? await page.context().newCDPSession(page) : null;
  const touchAt = (type, x) => cdp.send("Input.dispatchTouchEvent", { type, touchPoints: type === "touchEnd" ? [] : [{ x, y: slider.y }] });
  if (touch) await touchAt("touchStart", x0); else { await page.mouse.move(x0, slider.y); await page.mouse.down(); }
  const start = Date.now();
  for (;;) {
    const s = (Date.now() - start) / DRAG_MS;
    if (s >= 1) break;
    if (touch) await touchAt("touchMove", at(s)); else await page.mouse.move(at(s), slider.y);
    await new Promise((resolve) => setTimeout(resolve, 16));
  }
  if (touch) await touchAt("touchEnd", x0); else await page.mouse.up();
}

/** The app's drag on `screen`: its figures. */
async function appDrag(context, page, options, trace) {
  const warnings = [];
  page.on("console", (m) => { if (m.type() === "error" || m.type() === "warning") warnings.push(m.text()); });
  await page.addInitScript(instrument);
  await page.goto(`${base}${process.env.JACLAB_QUERY ?? ""}#robot=ur5${process.env.JACLAB_HASH ?? ""}`);
  await started(page);
  await page.waitForTimeout(1500);
  const slider = firstSlider(await page.evaluate(() => window.jaclab.layout()));
  const q0 = await page.evaluate(() => window.jaclab.state().q[0]);
  const tracer = trace ? await traceDrag(context, page) : null;
  const cpu0 = threads ? threadTimes() : null;
  await record(page);
  await drag(page, slider, options.hasTouch);
  // (The app's frames while the pointer was held: what the mean frame interval is taken from.)
  await page.evaluate(() => { window.__smooth.framesEnd = window.jaclab.state().frames; window.__smooth.end = performance.now(); });
  const r = await collect(page);
  if (cpu0) printThreads(cpu0, threadTimes());
  if (tracer) await tracer.stop();
  const q1 = await page.evaluate(() => window.jaclab.state().q[0]);
  // The bundle the page chose (a software WebGPU adapter takes the WebGL2 one unless ?backend=webgpu).
  const bundle = await page.evaluate(() => window.jaclab.state().backend);
  const pointerEvents = r.events.filter(([name]) => /^pointer|^mouse|^touch/.test(name));
  const pointer = pointerEvents.map(([, d]) => d);
  if (showEvents) {
    const t0 = r.raf[0] ?? 0;
    console.log(`  pointer events over 16 ms (name duration @start after the first rAF): ${pointerEvents.map(([n, d, s]) => `${n} ${f0(d)}@${f0(s - t0)}`).join(", ")}`);
    console.log(`  long tasks (duration @start): ${r.long.map(([d, s]) => `${f0(d)}@${f0(s - t0)}`).join(", ")}`);
    console.log(`  marks: ${r.marks.join(", ")}`);
    if (r.timed.length) {
      console.log(`  inputs waiting over 150 ms for their frame (wait@time): ${r.timed.filter(([, w]) => w > 150).map(([t, w]) => `${f0(w)}@${f0(t)}`).join(", ")}`);
      console.log(`  frames begun at (ms), each one's wait until drawn: ${r.drawn.map((t, i) => `${f0(t)}+${f0(r.gpu[i])}`).join(" ")}`);
    }
  }
  // On WebGPU the app's frames are the ones it drew (the browser's rAF runs on while a paced
  // frame waits); on WebGL2 the browser's rAF intervals (a desynchronized canvas, as on a
  // software renderer, lets rAF run on without a frame of the app: the line also gives the
  // app's frames over the drag).
  return {
    raf: r.drawn.length > 1 ? intervals(r.drawn) : intervals(r.raf), frames: r.frames, meanFrame: r.dragMs / r.dragFrames, waits: r.timed.map(([, w]) => w), moved: Math.abs(q1 - q0), pointer: Math.max(0, ...pointer),
    long: Math.max(0, ...r.long.map(([d]) => d)), warnings: [...new Set(warnings)], bundle,
  };
}

/** CPU time (ms) of every thread of every Chromium process (Linux /proc): "process type/thread name #tid" → ms. */
function threadTimes() {
  const out = new Map();
  for (const pid of readdirSync("/proc").filter((d) => /^\d+$/.test(d))) {
    try {
      const cmdline = readFileSync(`/proc/${pid}/cmdline`, "utf8").split("\0");
      if (!cmdline[0].includes("chromium")) continue;
      const type = cmdline.join(" ").match(/--type=([a-z-]+)/)?.[1] ?? (cmdline.join(" ").includes("--utility-sub-type") ? "utility" : "browser");
      for (const tid of readdirSync(`/proc/${pid}/task`)) {
        const stat = readFileSync(`/proc/${pid}/task/${tid}/stat`, "utf8");
        const fields = stat.slice(stat.lastIndexOf(")") + 2).split(" ");
        const comm = stat.slice(stat.indexOf("(") + 1, stat.lastIndexOf(")"));
        // utime + stime, in clock ticks of 10 ms.
        out.set(`${type}/${comm} #${tid}`, (Number(fields[11]) + Number(fields[12])) * 10);
      }
    } catch { /* gone */ }
  }
  return out;
}
/** The threads that used the most CPU between two `threadTimes()`. */
function printThreads(before, after) {
  const used = [...after].map(([k, ms]) => [k, ms - (before.get(k) ?? 0)]).filter(([, ms]) => ms > 0).sort((a, b) => b[1] - a[1]);
  const total = used.reduce((n, [, ms]) => n + ms, 0);
  console.log(`  CPU during the drag: ${total} ms in all; ${used.slice(0, 10).map(([k, ms]) => `${k} ${ms}`).join(", ")}`);
}

/** The three.js page on the same screen: its rAF intervals over DRAG_MS after a second's warm-up
 * (traced like the app's drag when `trace`). */
async function threeFrames(page, trace) {
  await page.goto(`${three.origin}/page.html`);
  await page.waitForFunction(() => (window.__frames?.length ?? 0) > 2, null, { timeout: 60000 });
  await page.waitForTimeout(1000);
  const n0 = await page.evaluate(() => window.__frames.length);
  const cpu0 = threads ? threadTimes() : null;
  page.__backend = "three";
  const tracer = trace ? await traceDrag(page.context(), page) : null;
  await page.waitForTimeout(DRAG_MS);
  if (tracer) await tracer.stop();
  if (cpu0) printThreads(cpu0, threadTimes());
  return intervals(await page.evaluate((n) => window.__frames.slice(n), n0));
}

/** A CDP trace of the page from now on; `stop()` writes it and prints the busiest threads. */
async function traceDrag(context, page) {
  const trace = await startTrace(context, page, ["devtools.timeline", "disabled-by-default-devtools.timeline", "toplevel",
    "gpu", "v8", "blink.user_timing", "cc", "viz", "gpu.dawn", "disabled-by-default-gpu.dawn", "webgpu",
    "disabled-by-default-webgpu", "skia", "gpu.service"]);
  return {
    stop: async () => {
      const events = await trace.stop();
      const name = `${tracePrefix}-${page.__backend}.json`;
      writeFileSync(name, JSON.stringify({ traceEvents: events }));
      busiest(events, name);
    },
  };
}

/** The threads with the most CPU time in `events` (complete events' thread durations). */
function busiest(events, name) {
  const names = new Map();
  const cpu = new Map();
  for (const e of events) {
    if (e.ph === "M" && e.name === "thread_name") names.set(`${e.pid}/${e.tid}`, e.args.name);
    if (e.ph === "M" && e.name === "process_name") names.set(`${e.pid}`, e.args.name);
  }
  // Top-level tasks only (ThreadControllerImpl::RunTask and the like), so nesting is not counted twice.
  for (const e of events) {
    if (e.ph === "X" && e.tdur && (e.name === "ThreadControllerImpl::RunTask" || e.name === "RunTask" || e.name === "ThreadPool_RunTask")) {
      const k = `${e.pid}/${e.tid}`;
      cpu.set(k, (cpu.get(k) ?? 0) + e.tdur);
    }
  }
  const top = [...cpu].sort((a, b) => b[1] - a[1]).slice(0, 8)
    .map(([k, us]) => `${names.get(k.split("/")[0]) ?? k.split("/")[0]}:${names.get(k) ?? k} ${(us / 1000).toFixed(0)} ms`);
  console.log(`  trace ${name}: busiest threads (CPU over the drag): ${top.join(", ")}`);
  // Where the display compositor draws on the GPU (the WebGPU browser's flags: Vulkan on
  // SwiftShader), its swap waits for everything the GPU process was sent before it, the page's
  // WebGL frame included: how long it takes is what SwiftShader spends on a frame.
  const swaps = events.filter((e) => e.ph === "X" && e.name === "SkiaOutputSurfaceImplOnGpu::SwapBuffers").map((e) => e.dur / 1000);
  if (swaps.length) {
    console.log(`  trace ${name}: the display's swaps ${swaps.length}, median ${f0(median(swaps))} ms, p90 ${f0(quantile(swaps, 0.9))} ms`);
  }
}

try {
  for (const [backend, flags, id] of backends.filter(([, , id]) => !onlyBackend || id === onlyBackend)) {
    for (const [screen, options] of screens) {
      for (let round = 0; round < rounds; round += 1) {
        // (A browser of its own per case, with a fresh profile; a context per page, with the screen's scale and touch.)
        const launched = await chromium.launch({ executablePath: "/usr/bin/chromium", headless: true, args: [...common, ...flags] });
        try {
          const appContext = await launched.newContext(options);
          const appPage = await appContext.newPage();
          appPage.__backend = id;
          // (Traced: the first desktop round, the app's drag and the three.js page beside it.)
          const traced = tracePrefix !== null && round === 0 && screen.startsWith("1366");
          const app = await appDrag(appContext, appPage, options, traced);
          await appContext.close();
          const threeContext = await launched.newContext(options);
          const threeRaf = await threeFrames(await threeContext.newPage(), traced);
          await threeContext.close();
          const m = median(app.raf);
          const t = median(threeRaf);
          console.log(`${backend} browser, ${app.bundle} bundle, ${screen}: frame interval during the drag median ${f0(m)} ms, p90 ${f0(quantile(app.raf, 0.9))} ms ` +
            `(${app.raf.length} intervals, ${app.frames} app frames: one every ${f0(app.meanFrame)} ms on average while the pointer was held, q1 moved ${app.moved.toFixed(2)} rad); longest pointer event ${f0(app.pointer)} ms; ` +
            (app.waits.length ? `input to its frame drawn median ${f0(median(app.waits))} ms, p90 ${f0(quantile(app.waits, 0.9))} ms, longest ${f0(Math.max(...app.waits))} ms; ` : "") +
            `longest task ${f0(app.long)} ms; three.js page median ${f0(t)} ms (app/three.js ${(m / t).toFixed(2)}×)` +
            (app.warnings.length ? `; console: ${app.warnings.join(" | ")}` : ""));
        } finally {
          await launched.close();
        }
      }
    }
  }
} finally {
  stop();
  three.stop();
  rmSync(anchor, { recursive: true, force: true });
}

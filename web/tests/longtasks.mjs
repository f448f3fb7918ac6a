// What the page's thread did in each long task: a CDP trace of an app page from `ready` for a
// few seconds, then, for each task over 100 ms on the page's main thread, the trace events
// inside it that took longest (a call into the wasm, a WebGL call that waited for the GPU
// process, a commit, a paint). A diagnostic, not a test (issue 34); run after bash web/build.sh:
//   node web/tests/longtasks.mjs [--backend webgpu|webgl2] [--size 1366x800|phone] [--hash '#robot=ur5'] [--seconds 3]
//     [--resize WxH,WxH…: the window resized to each, a second apart]
//     [--upload PATH: a folder or .zip given to the page's file inputs, then 4 s] [--trace FILE]
//     [--eval JS: run in the page after ready, before the seconds of waiting] [--dpr N: the phone's devicePixelRatio, 3]
//     [--marks: the page's performance marks, in ms from ready] [--categories a,b: more trace categories,
//      e.g. disabled-by-default-gpu.decoder,gpu.angle for what the GPU process did]
//     [--gl: the page's WebGL2 calls that make or fill GPU memory (textures, renderbuffers, buffers,
//      clears, read-backs) and its draws, each with its time from ready and its numeric arguments]
import { writeFileSync } from "node:fs";
import { chromium } from "playwright-core";
import { askForBundle, backends, common, serveDist, started, startTrace } from "./harness.mjs";

const args = process.argv.slice(2);
const arg = (name, fallback) => (args.includes(name) ? args[args.indexOf(name) + 1] : fallback);
const backend = arg("--backend", "webgl2");
const size = arg("--size", "1366x800");
const hash = arg("--hash", "#robot=ur5");
const seconds = Number(arg("--seconds", "3"));
const traceFile = arg("--trace", null);
const upload = arg("--upload", null);
const script = arg("--eval", null);
const resizes = (arg("--resize", "") || "").split(",").filter(Boolean).map((s) => s.split("x").map(Number));
const [, flags] = backends.find(([, , name]) => name === backend) ?? backends[1];
const phone = size === "phone";
const [width, height] = phone ? [390, 844] : size.split("x").map(Number);

const { base, stop } = await serveDist();
const browser = await chromium.launch({ executablePath: "/usr/bin/chromium", headless: true, args: [...common, ...flags] });
try {
  // (With --backend webgpu the page asks for the WebGPU bundle, as the tests' pages do.)
  const context = await askForBundle(await browser.newContext({ viewport: { width, height }, deviceScaleFactor: phone ? Number(arg("--dpr", "3")) : 1, isMobile: phone, hasTouch: phone }), flags);
  if (args.includes("--gl")) {
    await context.addInitScript(() => {
      const log = [];
      window.__jaclabGlCalls = log;
      const calls = ["texImage2D", "texSubImage2D", "texStorage2D", "renderbufferStorage", "renderbufferStorageMultisample",
        "bufferData", "bufferSubData", "clear", "blitFramebuffer", "readPixels", "fenceSync", "drawElements", "drawArrays",
        "deleteTexture", "deleteRenderbuffer", "viewport"];
      for (const name of calls) {
        const original = WebGL2RenderingContext.prototype[name];
        WebGL2RenderingContext.prototype[name] = function (...a) {
          const start = performance.now();
          const result = original.apply(this, a);
          const numbers = a.map((x) => (typeof x === "number" ? x : x?.byteLength)).filter((x) => x !== undefined);
          log.push([start, name, numbers.join(","), performance.now() - start]);
          return result;
        };
      }
    });
  }
  const page = await context.newPage();
  const trace = await startTrace(context, page, ["toplevel", "devtools.timeline", "disabled-by-default-devtools.timeline",
    "gpu", "cc", "blink", "blink.user_timing", "ipc", "mojom", "v8", "benchmark", "viz",
    ...(arg("--categories", "") || "").split(",").filter(Boolean)]);
  await page.goto(`${base}${hash}`);
  await started(page);
  if (script) await page.evaluate(script);
  await page.waitForTimeout(seconds * 1000);
  if (upload) {
    await page.setInputFiles(upload.endsWith(".zip") ? "#jaclab_files" : "#jaclab_folder", upload);
    await page.waitForTimeout(4000);
  }
  for (const [w, h] of resizes) {
    await page.setViewportSize({ width: w, height: h });
    await page.waitForTimeout(1000);
  }
  if (args.includes("--marks")) {
    const marks = await page.evaluate(() => {
      const ready = performance.getEntriesByName("jaclab:ready")[0]?.startTime ?? 0;
      return performance.getEntriesByType("mark").map((m) => `${Math.round(m.startTime - ready)} ms ${m.name}`);
    });
    console.log(`marks (ms from ready):\n  ${marks.join("\n  ")}`);
  }
  if (args.includes("--gl")) {
    const calls = await page.evaluate(() => {
      const ready = performance.getEntriesByName("jaclab:ready")[0]?.startTime ?? 0;
      return (window.__jaclabGlCalls ?? []).map(([t, name, numbers, ms]) => `${Math.round(t - ready)} ms ${name}(${numbers}) ${ms.toFixed(1)} ms`);
    });
    console.log(`WebGL2 calls (ms from ready):\n  ${calls.join("\n  ")}`);
  }
  const events = await trace.stop();
  if (traceFile) writeFileSync(traceFile, JSON.stringify({ traceEvents: events }));
  // The page's main thread: the renderer's CrRendererMain that ran the animation frames.
  const names = new Map(events.filter((e) => e.ph === "M" && e.name === "thread_name").map((e) => [`${e.pid}:${e.tid}`, e.args.name]));
  const frames = events.filter((e) => e.name === "FireAnimationFrame" && names.get(`${e.pid}:${e.tid}`) === "CrRendererMain");
  const main = frames.length ? `${frames[0].pid}:${frames[0].tid}` : null;
  const ready = events.find((e) => e.name === "jaclab:ready")?.ts ?? 0;
  const onMain = events.filter((e) => `${e.pid}:${e.tid}` === main && e.ph === "X");
  // Tasks after ready, the outermost of nested task events only.
  const all = onMain.filter((e) => /RunTask$/.test(e.name) && e.dur > 100_000 && e.ts >= ready);
  const tasks = all.filter((t) => !all.some((o) => o !== t && o.ts <= t.ts && o.ts + o.dur >= t.ts + t.dur && o.dur > t.dur));
  console.log(`${backend} ${size} ${hash}: ${tasks.length} tasks over 100 ms on the page's thread after ready`);
  // Every wait of the page's thread for the GPU process after ready, with the frames drawn.
  const waited = onMain.filter((e) => e.name === "ImplementationBase::WaitForCmd" && e.ts >= ready);
  const total = waited.reduce((n, e) => n + e.dur, 0) / 1000;
  const fired = frames.filter((e) => e.ts >= ready).length;
  console.log(`  ${fired} animation frames; the page's thread waited for the GPU process ${waited.length} times, ${Math.round(total)} ms in all`);
  for (const task of tasks) {
    const inside = onMain.filter((e) => e !== task && e.ts >= task.ts && e.ts + e.dur <= task.ts + task.dur && e.dur > 3000
      && !/RunTask$/.test(e.name));
    inside.sort((a, b) => b.dur - a.dur);
    const at = `${Math.round((task.ts - ready) / 1000)} ms after ready`;
    console.log(`  task ${Math.round(task.dur / 1000)} ms ${at}`);
    for (const e of inside.slice(0, 12)) console.log(`    ${Math.round(e.dur / 1000)} ms ${e.name} (+${Math.round((e.ts - task.ts) / 1000)} ms)`);
    // The page's thread waiting for the GPU process (a WebGL call that needs an answer).
    const waits = onMain.filter((e) => e.name === "ImplementationBase::WaitForCmd" && e.ts >= task.ts && e.ts + e.dur <= task.ts + task.dur && e.dur > 1000);
    for (const w of waits) {
      const caller = onMain.filter((e) => e.name.startsWith("GLES2") && e.ts <= w.ts && e.ts + e.dur >= w.ts + w.dur).sort((a, b) => a.dur - b.dur)[0];
      console.log(`    waited ${Math.round(w.dur / 1000)} ms for the GPU process in ${caller?.name ?? "?"} (+${Math.round((w.ts - task.ts) / 1000)} ms)`);
    }
  }
} finally {
  await browser.close();
  stop();
}

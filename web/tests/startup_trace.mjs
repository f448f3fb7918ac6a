// Where a cold WebGPU start goes (a measurement, not a test; CI does not run it): one load of
// the built page from a fresh Chromium profile, navigated as soon as Chromium has started (the
// "cold, browser launched" load of startup.mjs), under a CDP trace with V8's wasm categories, then
// - the page's marks, in ms after the adapter's answer (jaclab:bundle-chosen);
// - per phase between marks: the functions compiled lazily on the page's thread (Liftoff, at
//   their first call), and their wall and CPU time;
// - the optimising compiler's (TurboFan's) tier-ups: wall and CPU time, from the first frame on;
// - the busiest threads of every process from the adapter's answer to ready (CPU ms).
// With --tier-up, a second load with V8's --trace-wasm-compilation-times lists the functions
// tiered up, slowest first, by index (names where web/dist's wasm has a name section: build it
// with wasm-opt -g, or an unoptimised wasm-bindgen build). benches/README.md, twelfth session,
// has what this found.
//
//   node web/tests/startup_trace.mjs [--tier-up] [--out trace.json]   (serves web/dist, or JACLAB_DIST)
//
// JACLAB_WASM names the wasm file whose names the tier-up list reads (jaclab_bg.wasm unless
// set: jaclab_webgl_bg.wasm where the page takes the WebGL2 bundle, as on this software adapter).
import { chromium } from "playwright-core";
import { spawnSync } from "node:child_process";
import { readFileSync, writeFileSync } from "node:fs";
import path from "node:path";
import { fileURLToPath } from "node:url";
import { backends, dist, serveDist, startTrace, started as ready, withFreshProfile } from "./harness.mjs";

const args = process.argv.slice(2);
const out = args.includes("--out") ? args[args.indexOf("--out") + 1] : null;
const [, webgpuFlags] = backends.find(([name]) => name === "WebGPU");
const ms = (us) => (us / 1000).toFixed(1);

/** One cold load under a trace: the trace's events. */
async function tracedLoad(base) {
  return withFreshProfile(chromium, webgpuFlags, { width: 1400, height: 900 }, async (context, page) => {
    const trace = await startTrace(context, page, ["devtools.timeline", "disabled-by-default-devtools.timeline", "v8",
      "v8.wasm", "disabled-by-default-v8.wasm.detailed", "blink.user_timing", "toplevel", "gpu", "loading"]);
    await page.goto(base);
    await ready(page);
    await page.waitForTimeout(500);
    const events = await trace.stop();
    return events;
  });
}

function report(events) {
  const threads = new Map();
  const processes = new Map();
  for (const e of events) {
    if (e.ph === "M" && e.name === "thread_name") threads.set(`${e.pid}:${e.tid}`, e.args.name);
    if (e.ph === "M" && e.name === "process_name") processes.set(e.pid, e.args.name);
  }
  const marks = events.filter((e) => e.cat?.includes("user_timing") && e.name.startsWith("jaclab:"))
    .sort((a, b) => a.ts - b.ts);
  const chosen = marks.find((m) => m.name === "jaclab:bundle-chosen");
  const done = marks.find((m) => m.name === "jaclab:ready");
  if (!chosen || !done) throw new Error("the page set no jaclab:bundle-chosen or jaclab:ready mark");
  const page = `${done.pid}:${done.tid}`;
  console.log(`marks after the adapter's answer (ms): ${marks.map((m) => `${m.name.slice(7)} ${ms(m.ts - chosen.ts)}`).join(", ")}`);
  const timed = (e) => e.ph === "X" && e.dur !== undefined;
  const lazy = events.filter((e) => timed(e) && e.name === "wasm.CompileLazy" && `${e.pid}:${e.tid}` === page);
  for (let i = 0; i + 1 < marks.length; i += 1) {
    const [from, to] = [marks[i], marks[i + 1]];
    const inside = lazy.filter((e) => e.ts >= from.ts && e.ts < to.ts);
    const wall = inside.reduce((s, e) => s + e.dur, 0);
    const cpu = inside.reduce((s, e) => s + (e.tdur ?? 0), 0);
    console.log(`  ${from.name.slice(7)} → ${to.name.slice(7)}: ${ms(to.ts - from.ts)} ms; ${inside.length} functions compiled lazily, ${ms(wall)} ms (${ms(cpu)} ms CPU)`);
  }
  const tierUps = events.filter((e) => timed(e) && e.name === "wasm.TopTierCompilation");
  console.log(`TurboFan tier-ups: ${tierUps.length} batches, ${ms(tierUps.reduce((s, e) => s + e.dur, 0))} ms of thread time, ` +
    `${ms(tierUps.reduce((s, e) => s + (e.tdur ?? 0), 0))} ms CPU`);
  // (A task that overlaps the window counts with the overlapping share of its CPU time.)
  const busy = new Map();
  for (const e of events) {
    if (!timed(e) || !["RunTask", "ThreadPool_RunTask"].includes(e.name) || !e.dur) continue;
    const overlap = Math.min(e.ts + e.dur, done.ts) - Math.max(e.ts, chosen.ts);
    if (overlap <= 0) continue;
    const key = `${processes.get(e.pid) ?? e.pid} / ${threads.get(`${e.pid}:${e.tid}`) ?? e.tid}`;
    busy.set(key, (busy.get(key) ?? 0) + ((e.tdur ?? 0) * overlap) / e.dur);
  }
  console.log("CPU from the adapter's answer to ready, by thread (ms):");
  for (const [key, cpu] of [...busy].sort((a, b) => b[1] - a[1]).slice(0, 10)) console.log(`  ${ms(cpu).padStart(7)}  ${key}`);
}

/** The name section of a wasm file: function index → name (empty without one). */
function wasmNames(file) {
  const b = readFileSync(file);
  const names = new Map();
  const leb = (at) => {
    let value = 0;
    let shift = 0;
    for (;;) {
      const byte = b[at.i++];
      value += (byte & 0x7f) * 2 ** shift;
      shift += 7;
      if (byte < 0x80) return value;
    }
  };
  const at = { i: 8 };
  while (at.i < b.length) {
    const id = b[at.i++];
    const size = leb(at);
    const end = at.i + size;
    if (id === 0) {
      const nameLength = leb(at);
      if (b.toString("utf8", at.i, at.i + nameLength) === "name") {
        at.i += nameLength;
        while (at.i < end) {
          const sub = b[at.i++];
          const subEnd = leb(at) + at.i;
          if (sub === 1) {
            for (let n = leb(at); n > 0; n -= 1) {
              const index = leb(at);
              const length = leb(at);
              names.set(index, b.toString("utf8", at.i, at.i + length));
              at.i += length;
            }
          }
          at.i = subEnd;
        }
      }
    }
    at.i = end;
  }
  return names;
}

/** One cold load with V8 printing each wasm compile: the TurboFan ones, slowest first. V8
 * prints to the renderer's stdout, which Playwright shows under DEBUG=pw:browser: so this
 * script runs itself again with it, for that load alone. */
async function tierUpLoad() {
  const child = spawnSync(process.execPath, [fileURLToPath(import.meta.url), "--tier-up-child"],
    { env: { ...process.env, DEBUG: "pw:browser" }, encoding: "utf8", maxBuffer: 1 << 28 });
  if (child.status !== 0) throw new Error(`the --tier-up load failed: ${child.stderr.slice(-2000)}`);
  const lines = child.stderr.split("\n");
  const names = wasmNames(path.join(dist, process.env.JACLAB_WASM ?? "jaclab_bg.wasm"));
  const tierUps = lines.flatMap((line) => {
    const m = /#(\d+) using TurboFan, took (\d+) μs.*bodysize (\d+)/.exec(line);
    return m ? [{ index: Number(m[1]), us: Number(m[2]), body: Number(m[3]) }] : [];
  }).sort((a, b) => b.us - a.us);
  console.log(`functions tiered up by TurboFan: ${tierUps.length}, ${ms(tierUps.reduce((s, t) => s + t.us, 0))} ms in all; slowest:`);
  for (const t of tierUps.slice(0, 12)) {
    console.log(`  ${ms(t.us).padStart(7)} ms  ${String(t.body).padStart(6)} B  #${t.index} ${(names.get(t.index) ?? "").slice(0, 100)}`);
  }
}

const { base, stop } = await serveDist();
try {
  if (args.includes("--tier-up-child")) {
    await withFreshProfile(chromium, [...webgpuFlags, "--js-flags=--trace-wasm-compilation-times"],
      { width: 1400, height: 900 }, async (_context, page) => {
        await page.goto(base);
        await ready(page);
        await page.waitForTimeout(1500);
      });
  } else {
    const events = await tracedLoad(base);
    if (out) writeFileSync(out, JSON.stringify(events));
    report(events);
    if (args.includes("--tier-up")) await tierUpLoad();
  }
} finally {
  stop();
}

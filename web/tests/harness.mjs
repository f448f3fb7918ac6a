// What the browser tests share: the Chromium flags of this project (WebGPU on SwiftShader, or
// the WebGL2 fallback without them), a static server for web/dist, a Chromium with a fresh
// profile, course pages on other origins, axe-core, and the ok/FAIL tally.
import { spawn } from "node:child_process";
import { mkdtempSync, readFileSync, rmSync } from "node:fs";
import { tmpdir } from "node:os";
import path from "node:path";
import { fileURLToPath } from "node:url";

export const root = path.resolve(path.dirname(fileURLToPath(import.meta.url)), "..", "..");
/** The built app served (JACLAB_DIST to measure another build). */
export const dist = process.env.JACLAB_DIST ?? path.join(root, "web", "dist");
export const common = ["--no-sandbox", "--no-first-run", "--disable-background-networking",
  "--disable-component-update", "--disable-sync", "--disable-quic"];
export const webgpu = ["--enable-unsafe-webgpu", "--enable-features=Vulkan", "--use-vulkan=swiftshader",
  "--use-angle=swiftshader"];
/** Each backend the tests run on: its name, its flags, what state().backend then says. */
export const backends = [["WebGPU", webgpu, "webgpu"], ["WebGL2", [], "webgl2"]];

/** Where the first joint slider's row is, in CSS pixels, from layout(): under the joints
 * panel's heading (egui's compact rows in the wide class, finger-sized ones otherwise). */
export const firstSlider = (layout) => {
  const [x, y, w] = layout.panels.joints;
  return { x, y: y + (layout.class === "wide" ? 34 : 43), w };
};

let passed = 0;
let failed = 0;

/** Long tasks on an app page's thread after it was ready (`jaclab:ready` mark), over 100 ms, by
 * backend: [ms, page URL, from, to (epoch ms), the page's document id]. A report printed by
 * `finish`, not a check: issue 34 asks that no interaction of a browser test block the page's
 * thread for longer (Long Tasks API). */
const longTasks = new Map();
/** Each app page's start-up by backend, document id → [navigation start, ready] (epoch ms): a
 * long task of one page while another starts (two cores shared with its compiling and first
 * frames) is reported apart. */
const startUps = new Map();
/** In every page of `context`: a Long Tasks observer that logs each long task after `ready`. */
async function probeLongTasks(context, mode) {
  await context.addInitScript(() => {
    try {
      const id = Math.random().toString(36).slice(2);
      // (Said once, at `ready`: the page's later marks are not looked at.)
      const startUp = new PerformanceObserver((list) => {
        const ready = list.getEntriesByName("jaclab:ready")[0];
        if (ready) {
          console.debug(`jaclab:startup ${id} ${performance.timeOrigin} ${performance.timeOrigin + ready.startTime}`);
          startUp.disconnect();
        }
      });
      startUp.observe({ type: "mark" });
      new PerformanceObserver((list) => {
        const ready = performance.getEntriesByName("jaclab:ready")[0]?.startTime;
        if (ready === undefined) return;
        // The tests' own work in the page (axe-core's run, by `axe` below) is not the app's.
        const busy = window.__jaclabTestBusy;
        const tests = window.__jaclabTestWindows ?? [];
        const theTests = (e) => (busy != null && e.startTime + e.duration >= busy) ||
          tests.some(([from, to]) => e.startTime < to && e.startTime + e.duration > from);
        for (const e of list.getEntries()) {
          if (e.startTime >= ready && e.duration > 100 && !theTests(e)) {
            // What the app marked during the task (JACLAB_LONGTASKS=1 prints it).
            const marks = performance.getEntriesByType("mark")
              .filter((m) => m.startTime >= e.startTime && m.startTime <= e.startTime + e.duration)
              .map((m) => m.name.replace(/^jaclab:/, ""));
            // (The frame's own address: an app in an iframe of a page made by setContent would
            // otherwise be reported as that page's about:blank.)
            const from = performance.timeOrigin + e.startTime;
            console.debug(`jaclab:longtask ${Math.round(e.duration)} ${Math.round(e.startTime - ready)} ${id} ${from} ${from + e.duration} ${marks.join(",")} @${location.href}`);
          }
        }
      }).observe({ type: "longtask" });
    } catch { /* no Long Tasks API */ }
  });
  context.on("console", (m) => {
    if (m.type() !== "debug") return;
    const startUp = /^jaclab:startup (\S+) ([\d.]+) ([\d.]+)$/.exec(m.text());
    if (startUp) {
      if (!startUps.has(mode)) startUps.set(mode, new Map());
      startUps.get(mode).set(startUp[1], [Number(startUp[2]), Number(startUp[3])]);
    }
    const found = /^jaclab:longtask (\d+) (-?\d+) (\S+) ([\d.]+) ([\d.]+) ?(.*?) @(.*)$/.exec(m.text());
    if (found) {
      if (!longTasks.has(mode)) longTasks.set(mode, []);
      longTasks.get(mode).push([Number(found[1]), found[7], Number(found[4]), Number(found[5]), found[3]]);
      // (JACLAB_LONGTASKS=1: each one as it happens, among the checks, to see what made it.)
      if (process.env.JACLAB_LONGTASKS) console.log(`  long task ${found[1]} ms at ${found[2]} ms after ready${found[6] ? ` (marks ${found[6]})` : ""}, ${mode} (${found[7]})`);
    }
  });
  return context;
}
/** The backend a set of Chromium flags gives. */
const modeOf = (args) => (args.includes("--enable-unsafe-webgpu") ? "WebGPU" : "WebGL2");
/** In the WebGPU browser, every page of `context` whose address names no backend asks for the
 * WebGPU bundle (`?backend=webgpu`, added before the page's scripts run): the page itself takes
 * the WebGL2 bundle on a software WebGPU adapter (SwiftShader here, web/main.js), and the tests
 * keep testing both bundles. `?backend=auto` leaves the choice to the page (e2e.mjs checks it). */
export async function askForBundle(context, args) {
  if (modeOf(args) !== "WebGPU") return context;
  await context.addInitScript(() => {
    try {
      const url = new URL(location.href);
      if (!url.protocol.startsWith("http") || url.searchParams.has("backend")) return;
      url.searchParams.set("backend", "webgpu");
      history.replaceState(history.state, "", url);
    } catch { /* a frame whose address cannot change */ }
  });
  return context;
}
/** `browser` whose new contexts (and pages made without one) watch their long tasks, and ask
 * for the WebGPU bundle in the WebGPU browser (`askForBundle`). */
export function watchLongTasks(browser, args) {
  const newContext = browser.newContext.bind(browser);
  browser.newContext = async (options) => askForBundle(await probeLongTasks(await newContext(options), modeOf(args)), args);
  browser.newPage = async (options) => (await browser.newContext(options)).newPage();
  return browser;
}
/** Prints the long tasks seen after ready: those while another app page of the same browser
 * was starting (from its navigation to its `ready`) apart from the others. */
function reportLongTasks() {
  const show = (list) => [...list].sort((a, b) => b[0] - a[0]).slice(0, 4)
    .map(([ms, url]) => `${ms} ms (${url.replace(/^https?:\/\/[^/]+\//, "").slice(0, 70) || "/"})`).join(", ");
  for (const [mode, tasks] of longTasks) {
    const others = [...(startUps.get(mode) ?? new Map())];
    const whileStarting = (t) => others.some(([id, [start, ready]]) => id !== t[4] && t[2] < ready && t[3] > start);
    const alone = tasks.filter((t) => !whileStarting(t));
    const shared = tasks.filter(whileStarting);
    console.log(`long tasks after ready over 100 ms, ${mode}: ${alone.length}${alone.length ? `; longest ${show(alone)}` : ""}`
      + (shared.length ? `; and ${shared.length} while another app page started (${show(shared)})` : ""));
  }
  if (longTasks.size === 0) console.log("long tasks after ready over 100 ms: none");
}
/** Counts and prints one check. */
export const check = (ok, what) => {
  if (ok) { passed += 1; console.log(`ok   ${what}`); } else { failed += 1; console.log(`FAIL ${what}`); }
};

/** Serves web/dist on a random local port; returns its base URL and a stop function. */
export async function serveDist() {
  const port = 8000 + Math.floor(Math.random() * 900);
  const base = `http://127.0.0.1:${port}/`;
  const server = spawn("python3", ["-m", "http.server", String(port), "--bind", "127.0.0.1", "--directory", dist],
    { stdio: "ignore" });
  for (let i = 0; i < 100; i += 1) {
    try { if ((await fetch(base)).ok) break; } catch { /* not up yet */ }
    await new Promise((r) => setTimeout(r, 100));
  }
  return { base, stop: () => server.kill() };
}

/** A static server of `dir` on another free local port (a course page on an origin of its
 * own: Chromium's private-network rules keep a page that is not local from framing a local
 * app); its origin and a stop function. `dir` must hold page.html. */
export async function serveDir(dir) {
  const port = 9000 + Math.floor(Math.random() * 900);
  const origin = `http://127.0.0.1:${port}`;
  const server = spawn("python3", ["-m", "http.server", String(port), "--bind", "127.0.0.1", "--directory", dir], { stdio: "ignore" });
  for (let i = 0; i < 100; i += 1) {
    try { if ((await fetch(`${origin}/page.html`)).ok) break; } catch { /* not up yet */ }
    await new Promise((r) => setTimeout(r, 100));
  }
  return { origin, stop: () => server.kill() };
}

/** Runs `body()` as the tests' own work in `target` (a page or a frame): the long tasks it
 * causes there (axe-core's run, the browser building its accessibility tree for CDP) are not
 * counted as the app's (probeLongTasks). Returns what `body` returns. */
export async function asTheTests(target, body) {
  await target.evaluate(() => { window.__jaclabTestBusy = performance.now(); });
  try {
    return await body();
  } finally {
    await target.evaluate(() => {
      (window.__jaclabTestWindows ??= []).push([window.__jaclabTestBusy, performance.now()]);
      window.__jaclabTestBusy = null;
    }).catch(() => {});
  }
}

let axeSource = null;
/** axe-core's WCAG 2.2 A and AA violations in `target` (a page or a frame): "rule (count): where". */
export async function axe(target) {
  axeSource ??= readFileSync(path.join(root, "web", "node_modules", "axe-core", "axe.min.js"), "utf8");
  return asTheTests(target, async () => {
    // (Evaluated by the test's protocol, which the page's Content-Security-Policy does not bind.)
    await target.evaluate(axeSource);
    return target.evaluate(async () => {
      const tags = ["wcag2a", "wcag2aa", "wcag21a", "wcag21aa", "wcag22a", "wcag22aa"];
      const result = await window.axe.run(document, { runOnly: { type: "tag", values: tags } });
      return result.violations.map((v) => `${v.id} (${v.nodes.length}): ${v.nodes.slice(0, 3).map((n) => n.target.join(" ")).join(", ")}`);
    });
  });
}

/** A fresh context and page of `browser` at `viewport`, with the page's console errors and
 * uncaught exceptions collected in `errors`. Close `context` when done. */
export async function pageWithErrors(browser, viewport) {
  const context = await browser.newContext({ viewport });
  const page = await context.newPage();
  const errors = [];
  page.on("console", (m) => { if (m.type() === "error") errors.push(m.text()); });
  page.on("pageerror", (e) => errors.push(`${e}`));
  return { context, page, errors };
}

/** Waits until the page has left `data-status="loading"` (ready, or an error): up to 60 s. */
export const started = (page) =>
  page.waitForFunction(() => document.body.dataset.status !== "loading", null, { timeout: 60000 });

/** Runs `body(context, page)` in a Chromium with a fresh profile (nothing cached: a first
 * visit), the project's flags and the backend's `args`; then closes it and removes the profile.
 * Returns what `body` returns. */
export async function withFreshProfile(chromium, args, viewport, body) {
  const profile = mkdtempSync(path.join(tmpdir(), "jaclab-chromium-"));
  const context = await chromium.launchPersistentContext(profile, {
    executablePath: "/usr/bin/chromium", headless: true, args: [...common, ...args], viewport,
  });
  await probeLongTasks(context, modeOf(args));
  await askForBundle(context, args);
  try {
    return await body(context, context.pages()[0] ?? await context.newPage());
  } finally {
    await context.close();
    rmSync(profile, { recursive: true, force: true });
  }
}

/** Starts a CDP trace of `page` (in `context`) with trace `categories`; `stop()` ends it and
 * returns its events (Perfetto and chrome://tracing open `{traceEvents}`). */
export async function startTrace(context, page, categories) {
  const cdp = await context.newCDPSession(page);
  const events = [];
  cdp.on("Tracing.dataCollected", (e) => events.push(...e.value));
  const complete = new Promise((resolve) => cdp.once("Tracing.tracingComplete", resolve));
  await cdp.send("Tracing.start", { transferMode: "ReportEvents", traceConfig: { includedCategories: categories } });
  return {
    stop: async () => {
      await cdp.send("Tracing.end");
      await complete;
      return events;
    },
  };
}

/** Runs `body`, counts an exception as a failure, prints the tally and exits with it. */
export async function finish(body, cleanup) {
  try {
    await body();
  } catch (e) {
    failed += 1;
    console.log(`FAIL ${e?.stack ?? e}`);
  } finally {
    cleanup();
  }
  reportLongTasks();
  console.log(`${passed} passed, ${failed} failed`);
  process.exit(failed === 0 ? 0 : 1);
}

/** Runs `run(browser, mode)` in a fresh Chromium for each backend, then prints the tally and
 * exits with it (after `cleanup`). */
export async function onEachBackend(chromium, run, cleanup) {
  await finish(async () => {
    for (const [mode, args] of backends) {
      const browser = watchLongTasks(
        await chromium.launch({ executablePath: "/usr/bin/chromium", headless: true, args: [...common, ...args] }), args);
      try {
        await run(browser, mode);
      } finally {
        await browser.close();
      }
    }
  }, cleanup);
}

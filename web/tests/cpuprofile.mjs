// Where the page's thread spends its time while the app answers something: a CPU profile (CDP's
// sampling profiler, 0.1 ms) of an app page from a moment after `ready`, then each busy stretch
// of the page's thread over --busy ms (samples with gaps under 4 ms: about one task, a frame or
// a call of the page's script) with the functions that took the most of it, inclusive (wasm
// functions by their Rust names where the bundle keeps its name section: an unoptimised
// `wasm-bindgen` build as in benches/README.md; web/build.sh's wasm-opt drops them), and the
// whole profile's busiest functions. A diagnostic, not a test (issue 34). The WebGL2 browser:
//   node web/tests/cpuprofile.mjs [--hash '#robot=ur5'] [--size 1400x1000] [--wait 1500: ms after ready]
//     [--eval JS: run in the page when the profile starts] [--drag: a 3 s drag on the first joint slider]
//     [--seconds 1000: ms profiled after the eval] [--busy 40] [--top 25] [--total 30]
// e.g. what set({robot, q, map}) right after ready costs, frame by frame:
//   JACLAB_DIST=/tmp/exp node web/tests/cpuprofile.mjs --hash '' --wait 0 \
//     --eval "jaclab.set({robot: 'ur5', q: [0.3, -1.2, 1.4, -1.6, -1.4, 0.2], map: {joints: [2, 3], size: 128}})"
import { chromium } from "playwright-core";
import { common, firstSlider, serveDist, started } from "./harness.mjs";

const args = process.argv.slice(2);
const arg = (name, fallback) => (args.includes(name) ? args[args.indexOf(name) + 1] : fallback);
const [width, height] = arg("--size", "1400x1000").split("x").map(Number);
const { base, stop } = await serveDist();
const browser = await chromium.launch({ executablePath: "/usr/bin/chromium", headless: true, args: common });
try {
  const context = await browser.newContext({ viewport: { width, height } });
  const page = await context.newPage();
  await page.goto(`${base}${arg("--hash", "#robot=ur5")}`);
  await started(page);
  await page.waitForTimeout(Number(arg("--wait", "1500")));
  const cdp = await context.newCDPSession(page);
  await cdp.send("Profiler.enable");
  await cdp.send("Profiler.setSamplingInterval", { interval: 100 });
  await cdp.send("Profiler.start");
  await page.evaluate(arg("--eval", "0"));
  if (args.includes("--drag")) {
    const slider = firstSlider(await page.evaluate(() => window.jaclab.layout()));
    const x0 = slider.x + 20;
    await page.mouse.move(x0, slider.y);
    await page.mouse.down();
    const t0 = Date.now();
    while (Date.now() - t0 < 3000) {
      await page.mouse.move(x0 + 60 * Math.sin(((Date.now() - t0) / 3000) * 2 * Math.PI), slider.y);
      await page.waitForTimeout(16);
    }
    await page.mouse.up();
  }
  await page.waitForTimeout(Number(arg("--seconds", "1000")));
  const { profile } = await cdp.send("Profiler.stop");
  report(profile);
} finally {
  await browser.close();
  stop();
}

/** Prints the busy stretches of `profile` and its busiest functions. */
function report(profile) {
  const byId = new Map(profile.nodes.map((n) => [n.id, n]));
  const parent = new Map();
  for (const n of profile.nodes) for (const c of n.children ?? []) parent.set(c, n.id);
  const name = (id) => byId.get(id).callFrame.functionName || "(anonymous)";
  // Each function once per sample, however deep it recurs.
  const addStack = (into, id, ms) => {
    const seen = new Set();
    for (let x = id; x !== undefined; x = parent.get(x)) {
      const n = name(x);
      if (!seen.has(n)) into.set(n, (into.get(n) ?? 0) + ms);
      seen.add(n);
    }
  };
  // Frames every stack has (the runner, egui's pass, closures' shims) say nothing.
  const generic = /vtable\.shim|multivalue shim|externref shim|^\(root\)$|^\(anonymous\)$|closures?::|__invoke__|js-to-wasm|^real$|FnOnce|scope_dyn|run_pass|root_ui|run_ui|paint_if_needed|AppRunner::logic|eframe::epi::App/;
  const top = (map, count) => [...map].filter(([n]) => !generic.test(n)).sort((a, b) => b[1] - a[1]).slice(0, count)
    .map(([n, ms]) => `  ${ms.toFixed(1).padStart(7)} ms  ${n.replace(/::h[0-9a-f]{16}/, "").slice(0, 130)}`).join("\n");
  const whole = new Map();
  const stretches = [];
  let at = profile.startTime;
  let stretch = null;
  profile.samples.forEach((id, i) => {
    at += profile.timeDeltas[i];
    const ms = (profile.timeDeltas[i + 1] ?? profile.timeDeltas[i]) / 1000;
    if (name(id) === "(idle)") {
      if (stretch && at / 1000 - stretch.end > 4) stretch = null;
      return;
    }
    if (!stretch) stretches.push(stretch = { start: at / 1000, end: at / 1000, busy: 0, functions: new Map() });
    stretch.end = at / 1000;
    stretch.busy += ms;
    addStack(stretch.functions, id, ms);
    addStack(whole, id, ms);
  });
  const busy = Number(arg("--busy", "40"));
  for (const s of stretches.filter((s) => s.busy > busy)) {
    console.log(`busy ${s.busy.toFixed(1)} ms over ${(s.end - s.start).toFixed(1)} ms, ${(s.start - profile.startTime / 1000).toFixed(0)} ms after the profile began:`);
    console.log(top(s.functions, Number(arg("--top", "25"))));
  }
  const total = [...stretches].reduce((sum, s) => sum + s.busy, 0);
  console.log(`the whole profile: ${total.toFixed(0)} ms busy in ${stretches.length} stretches; the busiest functions:`);
  console.log(top(whole, Number(arg("--total", "30"))));
}

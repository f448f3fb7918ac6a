// End-to-end tests of the web app in Debian's Chromium (playwright-core), once on WebGPU
// (SwiftShader Vulkan) and once on the WebGL2 fallback. Needs web/dist (web/build.sh), the
// CLI binary (target/debug/jaclab, or JACLAB_BIN) to compare numbers with, and the real robot
// descriptions of tests/fetch-descriptions.sh (target/robot-descriptions).
import { chromium } from "playwright-core";
import { execFileSync } from "node:child_process";
import { existsSync, readFileSync, statSync } from "node:fs";
import path from "node:path";
import { backends, check, dist, finish, firstSlider, root, serveDist, started, withFreshProfile } from "./harness.mjs";

const cli = process.env.JACLAB_BIN ?? path.join(root, "target", "debug", "jaclab");
const { base, stop } = await serveDist();

const descriptions = path.join(root, "target", "robot-descriptions");
if (!existsSync(path.join(descriptions, "robots", "ur_description", "urdf", "ur5_robot.urdf"))) {
  console.log(`FAIL the real robot descriptions are not in ${descriptions}: run bash tests/fetch-descriptions.sh`);
  stop();
  process.exit(1);
}
const cliNumbers = (args) => JSON.parse(execFileSync(cli, [...args, "--format", "json"], { stdio: ["ignore", "pipe", "ignore"] }).toString());
const maxDiff = (a, b) => a.reduce((m, row, r) => row.reduce((n, x, c) => Math.max(n, Math.abs(x - b[r][c])), m), 0);

/** How many times the page set the performance mark `jaclab:${name}`. */
const markCount = (page, name) => page.evaluate((n) => performance.getEntriesByName(`jaclab:${n}`).length, name);
/** Each wasm file the page fetched: [name, bytes, ms its last byte came after the bundle was
 * chosen (negative: before)]. */
const wasmFetched = (page) => page.evaluate(() => {
  const chosen = performance.getEntriesByName("jaclab:bundle-chosen")[0]?.startTime ?? Infinity;
  return performance.getEntriesByType("resource")
    .map((e) => [new URL(e.name).pathname.split("/").pop(), e.encodedBodySize, Math.round(e.responseEnd - chosen)])
    .filter(([name]) => name.endsWith(".wasm"));
});
/** How long after the abort bytes already on their way may still arrive (ms). From a local
 * server the WebGPU bundle's download often ends about when the adapter answers (its last byte
 * 61 ms before to 1 ms after the choice in eight loads, and once later, whole: a failure), while
 * a whole bundle takes 50-130 ms to arrive after it. */
const IN_FLIGHT_MS = 50;
/** The wasm files of `wasm` (wasmFetched) fetched whole that count: the chosen `bundle`, and any
 * other one that arrived well after the adapter's answer, when its download could have been
 * aborted (from a local server a dropped bundle has sometimes all arrived before, or while the
 * abort was sent). Only `bundle` is right. */
const fetchedWhole = (wasm, bundle) => wasm
  .filter(([name, bytes, after]) => bytes === statSync(path.join(dist, name)).size && (name === bundle || after > IN_FLIGHT_MS))
  .map(([name]) => name);

const q = [0.1, 0.5, -0.3, 0.2, 0.4, 0.1];
const expected = JSON.parse(execFileSync(cli, ["jacobian", "--robot", "puma560", "--q", q.join(","),
  "--kind", "geometric", "--format", "json"]).toString());

async function run(mode, args, backend) {
  const errors = [];
  await withFreshProfile(chromium, args, { width: 1400, height: 900 }, async (context, page) => {
    page.on("console", (m) => { if (m.type() === "error") errors.push(m.text()); });
    page.on("pageerror", (e) => errors.push(String(e)));
    // egui_glow's shaders say whether they dither (`#define DITHERING 0|1`): seen as they are compiled.
    await context.addInitScript(() => {
      window.__jaclabDithering = [];
      const source = WebGL2RenderingContext.prototype.shaderSource;
      WebGL2RenderingContext.prototype.shaderSource = function (shader, text) {
        const m = /#define DITHERING (\d)/.exec(text);
        if (m) window.__jaclabDithering.push(m[1]);
        return source.call(this, shader, text);
      };
    });
    const start = Date.now();
    await page.goto(`${base}#robot=puma560&q=${q.join(",")}&kind=geometric`);
    await started(page);
    const sawStatus = Date.now();
    const layoutAtReady = await page.evaluate(() => window.jaclab.layout());
    const status = await page.evaluate(() => document.body.dataset.status);
    const origin = await page.evaluate(() => performance.timeOrigin);
    // Start-up phases, from the page's performance marks (milliseconds since navigation start).
    const marks = await page.evaluate(() => Object.fromEntries(performance.getEntriesByType("mark")
      .map((m) => [m.name.replace("jaclab:", ""), Math.round(m.startTime)])));
    // Where the time from the test's goto call goes: before the navigation starts (the browser
    // process), the page's own start-up (its marks), and after `ready` until the test sees it.
    const preNavigation = Math.round(origin - start);
    const postReady = Math.round(sawStatus - (origin + (marks[status] ?? 0)));
    console.log(`     ${mode}: navigation to ${status} in ${marks[status] ?? "?"} ms (wasm started ${marks["wasm-started"]}, ` +
      `GPU ready ${marks["gpu-ready"]}; ${sawStatus - start} ms from the test's goto call: ${preNavigation} ms before the ` +
      `navigation started, ${postReady} ms after ready until the test saw it)`);
    const shown = status === "ready" ? "" : await page.evaluate(() => document.getElementById("jaclab_error").textContent);
    check(status === "ready", `${mode}: status ready${shown ? ` (page says: ${shown})` : ""}${errors.length ? ` console: ${errors.join(" | ").slice(0, 1500)}` : ""}`);
    if (status !== "ready") return;
    const state = await page.evaluate(() => window.jaclab.state());
    check(state.backend === backend, `${mode}: backend ${state.backend} (expected ${backend})`);
    // web/main.js compiles egui-wgpu's shader with its filtering branch fixed (issue 34): a
    // WebGPU page does it once; a later egui whose shader reads differently fails here.
    const specialised = await markCount(page, "egui-shader-specialised");
    check(specialised === (backend === "webgpu" ? 1 : 0),
      `${mode}: egui's shader compiled with its filtering branch fixed ${specialised} time(s) (${backend === "webgpu" ? "once" : "never: WebGL2"})`);
    // A software WebGPU adapter (SwiftShader here) draws one frame at a time: web/main.js makes
    // the app's next frame wait until the last one is drawn. WebGL2 is never paced.
    // (On a GPU's adapter nothing is paced.)
    const software = state.display.quality.software_renderer;
    const paced = await markCount(page, "frames-paced");
    // (The page's own choice of WebGL2 on a software WebGPU adapter is not made here: the
    // WebGPU browser's tests ask for WebGPU, the WebGL2 browser has no adapter. Where no backend
    // is asked for and WebGL2 draws in software, as in the WebGL2 browser, the page takes the
    // WebGL2 bundle without asking for an adapter.)
    const instead = await markCount(page, "webgl2-for-software-webgpu");
    check(instead === 0, `${mode}: the page kept the backend asked for (webgl2-for-software-webgpu marked ${instead} times)`);
    const noAdapter = await markCount(page, "webgl2-draws-in-software");
    const hasWebgpu = await page.evaluate(() => "gpu" in navigator);
    check(noAdapter === (backend === "webgl2" && software && hasWebgpu ? 1 : 0),
      `${mode}: WebGL2 taken without asking for a WebGPU adapter ${noAdapter} time(s) (${backend === "webgl2" ? "once: WebGL2 draws in software here" : "never: WebGPU asked for"})`);
    // Where WebGL2 draws in software, egui's dithering is off (src/app/web.rs, web_options).
    if (backend === "webgl2") {
      const dithering = await page.evaluate(() => window.__jaclabDithering);
      check(dithering.length > 0 && dithering.every((d) => d === (software ? "0" : "1")),
        `${mode}: egui's shaders dither ${software ? "never: WebGL2 draws in software" : "always: a GPU"} (${dithering.join(", ") || "no egui shader seen"})`);
    }
    check(paced === (backend === "webgpu" && software ? 1 : 0),
      `${mode}: frames paced to one in flight ${paced} time(s) (${backend === "webgpu" ? (software ? "once: a fallback adapter" : "never: a GPU's adapter") : "never: WebGL2"})`);
    // One bundle fetched: WebGPU's where the browser has an adapter, the WebGL2 one elsewhere.
    // (Where the browser has navigator.gpu, as Chromium here without the WebGPU flags, the WebGPU
    // one is requested first, then dropped when WebGL2 is found to draw in software.)
    // A dropped bundle counts only if its download could still be aborted: it had not all
    // arrived when the adapter's answer came (the bundle-chosen mark); from a local server it
    // sometimes has.
    const wasm = await wasmFetched(page);
    const bundle = backend === "webgpu" ? "jaclab_bg.wasm" : "jaclab_webgl_bg.wasm";
    const whole = fetchedWhole(wasm, bundle);
    check(whole.length === 1 && whole[0] === bundle,
      `${mode}: fetched all of ${bundle} and of no other wasm after the adapter's answer (${wasm.map(([name, bytes, after]) => `${name} ${bytes} bytes, the last ${after} ms after the answer`).join(", ")})`);
    check(state.robot === "puma560" && JSON.stringify(state.q) === JSON.stringify(q), `${mode}: URL fragment applied`);
    let worst = 0;
    for (let r = 0; r < 6; r += 1) {
      for (let c = 0; c < 6; c += 1) worst = Math.max(worst, Math.abs(state.jacobian[r][c] - expected.jacobian[r][c]));
    }
    check(worst <= 1e-12, `${mode}: state().jacobian matches the CLI (max difference ${worst})`);
    check(JSON.stringify(state.rows) === JSON.stringify(expected.rows), `${mode}: rows ${state.rows}`);

    // The kinematics kernels in WebAssembly, next to the native figures of benches/README.md.
    const timings = await page.evaluate(() => window.jaclab.benchmark());
    const ids = timings.map((t) => t.id).join(",");
    check(ids === "jacobian/spatial/ur5,jacobian/spatial/panda,forward/ur5,analyze/ur5,analyze/panda" &&
      timings.every((t) => t.ns_per_call > 0 && t.calls >= 256), `${mode}: jaclab.benchmark() timed every kernel (${ids})`);
    console.log(`     ${mode}: wasm kernels ${timings.map((t) => `${t.id} ${Math.round(t.ns_per_call)} ns`).join(", ")}`);

    // Where a moving view is reduced (a software renderer, as here), a still view draws its
    // reduced picture once, unseen, so the first drag finds its target made (app/viewport.rs).
    const warmed = () => markCount(page, "moving-view-warmed");
    if (state.display.quality.reduces_while_moving) {
      await page.waitForFunction(() => performance.getEntriesByName("jaclab:moving-view-warmed").length > 0, null, { timeout: 10000 }).catch(() => {});
    }
    // (Once for each size of the view: the right panel settles its width after the first second.)
    const warmedBefore = await warmed();
    // The page shows its panels and view at their settled sizes from the first frame: a side
    // panel that takes its content's width is laid out again before it is shown (app/layout.rs).
    const settledLayout = await page.evaluate(() => window.jaclab.layout());
    const moved = ["robot", "jacobian", "singularities"].filter((k) => JSON.stringify(layoutAtReady.panels[k]) !== JSON.stringify(settledLayout.panels[k]));
    check(moved.length === 0 && layoutAtReady.view.every((x, i) => Math.abs(x - settledLayout.view[i]) < 0.5),
      `${mode}: the layout at ready is the settled one${moved.length ? ` (${moved.map((k) => `${k} ${JSON.stringify(layoutAtReady.panels[k])} → ${JSON.stringify(settledLayout.panels[k])}`).join(", ")})` : ""}`);
    check(state.display.quality.reduces_while_moving ? warmedBefore >= 1 && warmedBefore <= 3 : warmedBefore === 0,
      `${mode}: the still view drew its reduced picture unseen ${warmedBefore} time(s) (reduced while moving: ${state.display.quality.reduces_while_moving})`);

    // Drag the q1 slider (the first row under the joints panel's heading, found by layout()):
    // the pose and the picture change.
    const slider = firstSlider(await page.evaluate(() => window.jaclab.layout()));
    const before = await page.screenshot();
    await page.mouse.move(slider.x + 22, slider.y);
    await page.mouse.down();
    await page.mouse.move(slider.x + 87, slider.y, { steps: 8 });
    await page.mouse.up();
    await page.waitForFunction((q1) => window.jaclab.state().q[0] !== q1, q[0], { timeout: 10000 }).catch(() => {});
    await page.waitForTimeout(200);
    const dragged = await page.evaluate(() => window.jaclab.state());
    const after = await page.screenshot();
    check(dragged.q[0] !== q[0], `${mode}: slider drag moved q1 (${q[0]} -> ${dragged.q[0]})`);
    check(!before.equals(after), `${mode}: the picture changed`);
    // On WebGL2 with a software renderer the full picture after the drag is drawn between two
    // frames (app/view_webgl_between.rs), so that no frame's task waits for it; elsewhere in
    // its frame.
    const between = backend === "webgl2" && software;
    if (between) {
      await page.waitForFunction(() => performance.getEntriesByName("jaclab:picture-between-frames").length > 0, null, { timeout: 10000 }).catch(() => {});
    } else {
      await page.waitForTimeout(600);
    }
    const drawnBetween = await markCount(page, "picture-between-frames");
    check(drawnBetween === (between ? 1 : 0),
      `${mode}: the settled picture was drawn between frames ${drawnBetween ? "(marked)" : "never"} (${between ? "WebGL2 on a software renderer" : backend === "webgl2" ? "WebGL2 on a GPU" : "WebGPU"})`);

    // A software WebGL2 canvas is desynchronized (app/web.rs, make_webgl2_context): Chromium
    // then does not hold the page's thread to copy each frame back. A GPU's stays synchronized.
    const desynchronized = await markCount(page, "canvas-desynchronized");
    check(desynchronized === (between ? 1 : 0),
      `${mode}: the canvas desynchronized ${desynchronized} time(s) (${between ? "once: WebGL2 on a software renderer" : backend === "webgl2" ? "never: WebGL2 on a GPU" : "never: WebGPU"})`);

    // window.jaclab.set, then a reload keeps the pose (it lives in the URL fragment).
    await page.evaluate(() => window.jaclab.set({ q: [0.3, 0.2, -0.1, 0.4, 0.5, 0.6] }));
    await page.waitForFunction(() => window.location.hash.includes("q=0.3,0.2,-0.1,0.4,0.5,0.6"), null, { timeout: 10000 })
      .catch(() => {});
    await page.reload();
    await page.waitForFunction(() => document.body.dataset.status === "ready", null, { timeout: 60000 });
    const reloaded = await page.evaluate(() => window.jaclab.state());
    check(JSON.stringify(reloaded.q) === JSON.stringify([0.3, 0.2, -0.1, 0.4, 0.5, 0.6]), `${mode}: reload keeps the pose`);

    // Exports carry the CLI's text; downloads arrive with their names (the PNG after an
    // asynchronous GPU readback).
    const cliJson = execFileSync(cli, ["jacobian", "--robot", "puma560", "--q", "0.3,0.2,-0.1,0.4,0.5,0.6",
      "--kind", "geometric", "--format", "json"]).toString();
    const exported = await page.evaluate(() => window.jaclab.export("json"));
    check(exported === cliJson, `${mode}: export("json") is the CLI's text byte for byte`);
    const download = async (what) => {
      const [file] = await Promise.all([page.waitForEvent("download", { timeout: 30000 }),
        page.evaluate((w) => window.jaclab.download(w), what)]);
      return { name: file.suggestedFilename(), bytes: readFileSync(await file.path()) };
    };
    const csv = await download("csv");
    check(csv.name === "jaclab-puma560-geometric.csv" && csv.bytes.toString().startsWith("row,q1,q2,q3,q4,q5,q6\nvx,"),
      `${mode}: CSV download ${csv.name}`);
    const png = await download("png");
    const signature = png.bytes.subarray(0, 8).equals(Buffer.from([137, 80, 78, 71, 13, 10, 26, 10]));
    const width = png.bytes.readUInt32BE(16);
    check(png.name === "jaclab-puma560.png" && signature && width > 300, `${mode}: PNG download ${png.name}, ${width} px wide`);

    // Your own robot: a .zip through the file input, a folder through the folder input, a
    // dropped .zip; each equal to the CLI on the same files. A broken file keeps the robot.
    const zip = path.join(root, "tests", "data", "meshbot.zip");
    const cliZip = JSON.parse(execFileSync(cli, ["jacobian", "--robot", zip, "--q", "0,0,0", "--kind", "geometric",
      "--format", "json"]).toString());
    const opened = async (robot) => {
      await page.waitForFunction((r) => window.jaclab.state().robot === r, robot, { timeout: 20000 }).catch(() => {});
      return page.evaluate(() => window.jaclab.state());
    };
    const sameAsCli = (st) => st.jacobian.every((row, r) => row.every((x, c) => Math.abs(x - cliZip.jacobian[r][c]) <= 1e-12));
    await page.setInputFiles("#jaclab_files", zip);
    let up = await opened("upload:meshbot.zip");
    check(up.robot === "upload:meshbot.zip" && up.q.length === 3 && sameAsCli(up), `${mode}: .zip opened (${up.robot})`);
    await page.evaluate(() => window.jaclab.set({ robot: "puma560" }));
    await page.setInputFiles("#jaclab_folder", path.join(root, "tests", "data", "meshbot"));
    up = await opened("upload:meshbot");
    check(up.robot === "upload:meshbot" && sameAsCli(up), `${mode}: folder opened (${up.robot})`);
    await page.evaluate(() => window.jaclab.set({ robot: "puma560" }));
    await page.evaluate((b64) => {
      const bytes = Uint8Array.from(atob(b64), (ch) => ch.charCodeAt(0));
      const data = new DataTransfer();
      data.items.add(new File([bytes], "meshbot.zip"));
      window.dispatchEvent(new DragEvent("drop", { dataTransfer: data, bubbles: true, cancelable: true }));
    }, readFileSync(zip).toString("base64"));
    up = await opened("upload:meshbot.zip");
    check(up.robot === "upload:meshbot.zip", `${mode}: dropped .zip opened (${up.robot})`);
    // A URDF picked together with its mesh files (no folders): the meshes are found.
    const meshbot = path.join(root, "tests", "data", "meshbot");
    await page.setInputFiles("#jaclab_files", ["urdf/meshbot.urdf", "meshes/base.stl", "meshes/link.obj",
      "meshes/hand.dae"].map((p) => path.join(meshbot, p)));
    up = await opened("upload:meshbot.urdf");
    check(up.robot === "upload:meshbot.urdf" && up.missing_meshes.length === 0 && sameAsCli(up),
      `${mode}: a URDF with loose mesh files opened (missing meshes: ${JSON.stringify(up.missing_meshes)})`);
    await page.setInputFiles("#jaclab_files", path.join(root, "tests", "data", "bad", "malformed.urdf"));
    await page.waitForTimeout(500);
    const kept = await page.evaluate(() => ({ robot: window.jaclab.state().robot, status: document.body.dataset.status }));
    check(kept.robot === "upload:meshbot.urdf" && kept.status === "ready", `${mode}: a malformed URDF keeps the robot`);

    // A real ROS description folder (Universal Robots' ur_description: 9 URDFs, tips ee_link and
    // tool0), by the folder input and as a .zip: it opens with the default chain, set() switches
    // URDF and tip, and the numbers are the CLI's on the same files, to the bit.
    const ur = path.join(descriptions, "robots", "ur_description");
    const urQ = [0.3, -1.2, 1.4, -1.6, -1.4, 0.2];
    const opensAs = async (robot) => {
      await page.waitForFunction((r) => window.jaclab.state().robot === r, robot, { timeout: 60000 }).catch(() => {});
      return page.evaluate(() => window.jaclab.state());
    };
    const switchTo = async (update) => {
      const error = await page.evaluate((u) => { try { window.jaclab.set(u); return null; } catch (e) { return String(e); } }, update);
      return { error, state: await page.evaluate(() => window.jaclab.state()) };
    };
    for (const [how, robot, spec] of [["folder", "upload:ur_description", ur],
      [".zip", "upload:ur_description.zip", path.join(descriptions, "ur_description.zip")]]) {
      if (how === "folder") await page.setInputFiles("#jaclab_folder", ur);
      else await page.setInputFiles("#jaclab_files", spec);
      let st = await opensAs(robot);
      check(st.robot === robot && st.urdfs.length === 9 && st.tip === "tool0" && st.notes.some((n) => n.includes("several links end a longest chain (ee_link, tool0)")),
        `${mode}: ur_description by ${how} opens (URDF ${st.urdf}, tip ${st.tip}, ${st.urdfs.length} URDFs)`);
      for (const [urdf, tip] of [["urdf/ur5_robot.urdf", "tool0"], ["urdf/ur3_robot.urdf", "ee_link"]]) {
        const { error, state } = await switchTo({ urdf, tip, q: urQ, kind: "geometric" });
        const expected = cliNumbers(["jacobian", "--robot", spec, "--urdf", urdf, "--tip", tip, "--q", urQ.join(","), "--kind", "geometric"]);
        const diff = error ? Infinity : maxDiff(state.jacobian, expected.jacobian);
        check(!error && state.urdf.endsWith(urdf) && state.tip === tip && diff === 0 && state.tips.includes("ee_link"),
          `${mode}: set({urdf: ${urdf}, tip: ${tip}}) by ${how} equals the CLI (max difference ${diff}${error ? `, ${error}` : ""})`);
      }
      await page.waitForFunction(() => window.jaclab.state().missing_meshes.length === 0, null, { timeout: 30000 }).catch(() => {});
      st = await page.evaluate(() => window.jaclab.state());
      check(st.missing_meshes.length === 0, `${mode}: ur_description by ${how}: every mesh found (missing: ${JSON.stringify(st.missing_meshes)})`);
      const before = JSON.stringify(st.q);
      const bad = await switchTo({ tip: "no_such_link" });
      check(bad.error?.includes("no link 'no_such_link'") && bad.state.robot === robot && JSON.stringify(bad.state.q) === before,
        `${mode}: an unknown link is a readable error and nothing changes (${bad.error})`);
    }

    // A robot by link: the sample description served beside the app, meshes fetched after the
    // first frame; the URL then carries it (what copy link copies).
    const sample = "robots/jaclab_sample_description/urdf/two_arms.urdf";
    await page.goto("about:blank");
    await page.goto(`${base}#urdf=${sample}&tip=right_tool0&q=0.1,0.2,0.3,0.4`);
    await page.waitForFunction(() => document.body.dataset.status === "ready", null, { timeout: 60000 });
    await page.waitForFunction(() => window.jaclab.state().loading === 0, null, { timeout: 30000 }).catch(() => {});
    let linked = await page.evaluate(() => ({ state: window.jaclab.state(), hash: location.hash }));
    const sampleCli = cliNumbers(["jacobian", "--robot", path.join(root, "web", "robots", "jaclab_sample_description"),
      "--urdf", "urdf/two_arms.urdf", "--tip", "right_tool0", "--q", "0.1,0.2,0.3,0.4", "--kind", "geometric"]);
    check(linked.state.robot === `url:${sample}` && linked.state.tip === "right_tool0" && linked.state.loading === 0 &&
      linked.state.missing_meshes.length === 0 && maxDiff(linked.state.jacobian, sampleCli.jacobian) === 0,
      `${mode}: #urdf= opens the served sample with every mesh (missing ${JSON.stringify(linked.state.missing_meshes)}, error ${linked.state.error})`);
    check(linked.hash.startsWith(`#urdf=${sample}&base=world&tip=right_tool0&q=0.1,0.2,0.3,0.4`), `${mode}: the link carries the robot by link (${linked.hash.slice(0, 90)}…)`);
    // A URL that is not there: the app says which and why, the robot stays.
    const seen = errors.length;
    await page.evaluate(() => { location.hash = "#urdf=robots/no_such.urdf"; });
    await page.reload();
    await page.waitForFunction(() => document.body.dataset.status === "ready", null, { timeout: 60000 });
    linked = await page.evaluate(() => window.jaclab.state());
    check(linked.robot === "puma560" && linked.error?.includes("robots/no_such.urdf") && linked.error.includes("HTTP 404"),
      `${mode}: a missing URDF URL is named with its status (${linked.error})`);
    // (Chromium logs the 404 itself as a console error; that one was asked for.)
    errors.splice(seen, errors.length - seen, ...errors.slice(seen).filter((e) => !e.includes("404")));
    check(errors.length === 0, `${mode}: no console errors${errors.length ? `: ${errors.join(" | ")}` : ""}`);
  });
}

// On a slow link (the network throttled to 2 MB/s, as a student's first visit on a weak
// connection) the page says how much of the bundle has come, then starts.
async function throttled() {
  await withFreshProfile(chromium, [], { width: 1000, height: 700 }, async (context, page) => {
    const cdp = await context.newCDPSession(page);
    await cdp.send("Network.enable");
    await cdp.send("Network.emulateNetworkConditions",
      { offline: false, latency: 40, downloadThroughput: 2e6, uploadThroughput: 1e6 });
    const texts = new Set();
    const navigation = page.goto(`${base}#robot=planar2r`);
    let status = "loading";
    for (let i = 0; i < 600 && status === "loading"; i += 1) {
      const seen = await page.evaluate(() => [document.body?.dataset.status ?? "loading",
        document.getElementById("jaclab_loading")?.textContent ?? ""]).catch(() => ["loading", ""]);
      status = seen[0];
      if (seen[1]) texts.add(seen[1]);
      await page.waitForTimeout(50);
    }
    await navigation;
    const shown = [...texts];
    const partial = shown.filter((t) => /of [\d.]+ MB \((\d+) %\)/.test(t) && !t.includes("(100 %)"));
    check(status === "ready" && partial.length >= 2,
      `throttled to 2 MB/s: the loading line showed the download's progress (${partial.length} steps: ${shown.slice(0, 3).join(" | ")} … ${shown.slice(-2).join(" | ")})`);
  });
}

// ?backend=webgl2 takes the WebGL2 bundle where WebGPU would work (a browser whose WebGPU
// misbehaves, or a comparison of the two).
async function forcedWebgl2() {
  await withFreshProfile(chromium, backends[0][1], { width: 1000, height: 700 }, async (context, page) => {
    await page.goto(`${base}?backend=webgl2#robot=planar2r`);
    await started(page);
    const status = await page.evaluate(() => document.body.dataset.status);
    const state = status === "ready" ? await page.evaluate(() => window.jaclab.state()) : {};
    check(status === "ready" && state.backend === "webgl2" && state.robot === "planar2r",
      `?backend=webgl2 in a browser with WebGPU: ${status}, backend ${state.backend}`);
  });
}

// With no backend asked for (?backend=auto, as a student's link), a browser whose WebGPU adapter
// is the software fallback (SwiftShader here) gets the WebGL2 bundle: its drag measured 50 ms a
// frame against 72-83 ms through the WebGPU bundle on the same renderer (benches/README.md).
// The other tests ask for ?backend=webgpu in this browser (harness.mjs, askForBundle).
async function softwareWebgpuTakesWebgl2() {
  // Where WebGL2 draws in software (SwiftShader here), the page takes the WebGL2 bundle without
  // asking for an adapter. Where WebGL2 says it has a GPU (its renderer's name made one here, for
  // the page's own check only) and WebGPU's adapter is software, it asks, then takes WebGL2.
  const cases = [
    ["WebGL2 draws in software", null, "[1,0,0,0]"],
    ["WebGL2 on a GPU, a software WebGPU adapter", "ANGLE (NVIDIA, NVIDIA GeForce RTX 3060 Direct3D11 vs_5_0 ps_5_0, D3D11)", "[0,1,0,0]"],
  ];
  for (const [what, renderer, marks] of cases) {
    await withFreshProfile(chromium, backends[0][1], { width: 1000, height: 700 }, async (context, page) => {
      if (renderer) {
        // (Only the page's script sees this name: main.js's check, before the app starts.)
        await context.addInitScript((name) => {
          const original = WebGL2RenderingContext.prototype.getParameter;
          let told = false;
          WebGL2RenderingContext.prototype.getParameter = function (p) {
            if (p === 0x9246 && !told) { told = true; return name; }
            return original.call(this, p);
          };
        }, renderer);
      }
      await page.goto(`${base}?backend=auto#robot=planar2r`);
      await started(page);
      const status = await page.evaluate(() => document.body.dataset.status);
      const state = status === "ready" ? await page.evaluate(() => window.jaclab.state()) : {};
      const names = ["webgl2-draws-in-software", "webgl2-for-software-webgpu", "frames-paced", "egui-shader-specialised"];
      const marked = [];
      for (const m of names) marked.push(await markCount(page, m));
      // (The WebGPU bundle, fetched from the start, is dropped once WebGL2 is chosen.)
      const wasm = await wasmFetched(page);
      const whole = fetchedWhole(wasm, "jaclab_webgl_bg.wasm");
      check(status === "ready" && state.backend === "webgl2" && state.robot === "planar2r" && state.display.quality.software_renderer &&
          JSON.stringify(marked) === marks && whole.length === 1 && whole[0] === "jaclab_webgl_bg.wasm",
        `${what}, no backend asked for: the WebGL2 bundle (${status}, backend ${state.backend}, ` +
        `software ${state.display?.quality?.software_renderer}, marks ${names.join("/")} ${marked.join("/")}, ` +
        `wasm ${wasm.map(([n, b, after]) => `${n} ${b} (the last ${after} ms after the choice)`).join(", ")})`);
    });
  }
}

// The two renderers (wgpu on WebGPU, and render::webgl on WebGL2) draw the same picture: the
// view's PNG of one state from each bundle, in one browser, compared pixel by pixel in the
// page (the rasterisers differ at edges only). A different pose is far outside the tolerance.
async function samePictureOnBothBackends() {
  const scene = "#robot=puma560&q=0.1,0.5,-0.3,0.2,0.4,0.1&show=arm,axes,frames,screws,ellipsoids";
  await withFreshProfile(chromium, backends[0][1], { width: 1200, height: 800 }, async (context, page) => {
    const picture = async (query, hash) => {
      await page.goto(`${base}${query}${hash}`);
      await page.waitForFunction(() => document.body.dataset.status === "ready", null, { timeout: 60000 });
      await page.waitForTimeout(500);
      const backend = await page.evaluate(() => window.jaclab.state().backend);
      const [file] = await Promise.all([page.waitForEvent("download", { timeout: 30000 }),
        page.evaluate(() => window.jaclab.download("png"))]);
      const [x, y, width, height] = (await page.evaluate(() => window.jaclab.layout())).view;
      const shown = (await page.screenshot({ clip: { x, y, width, height } })).toString("base64");
      return { backend, png: readFileSync(await file.path()).toString("base64"), shown };
    };
    const webgpu = await picture("", scene);
    const webgl = await picture("?backend=webgl2", scene);
    const moved = await picture("?backend=webgl2&moved", scene.replace("q=0.1,0.5", "q=0.6,0.2"));
    if (process.env.JACLAB_PICTURES) {
      const { writeFileSync } = await import("node:fs");
      for (const [name, p] of [["webgpu", webgpu], ["webgl2", webgl], ["moved", moved]]) {
        writeFileSync(path.join(process.env.JACLAB_PICTURES, `${name}.png`), Buffer.from(p.png, "base64"));
      }
    }
    const compare = (a, b) => page.evaluate(async ([a, b]) => {
      const pixels = async (base64) => {
        const bytes = Uint8Array.from(atob(base64), (c) => c.charCodeAt(0));
        const image = await createImageBitmap(new Blob([bytes], { type: "image/png" }));
        const canvas = new OffscreenCanvas(image.width, image.height);
        const ctx = canvas.getContext("2d");
        ctx.drawImage(image, 0, 0);
        return { width: image.width, height: image.height, data: ctx.getImageData(0, 0, image.width, image.height).data };
      };
      const [p, q] = [await pixels(a), await pixels(b)];
      if (p.width !== q.width || p.height !== q.height) return { size: `${p.width}×${p.height} vs ${q.width}×${q.height}` };
      let sum = 0;
      let far = 0;
      for (let i = 0; i < p.data.length; i += 4) {
        let worst = 0;
        for (let c = 0; c < 3; c += 1) {
          const d = Math.abs(p.data[i + c] - q.data[i + c]);
          sum += d;
          worst = Math.max(worst, d);
        }
        if (worst > 48) far += 1;
      }
      const n = p.data.length / 4;
      return { size: `${p.width}×${p.height}`, mean: sum / (3 * n), far: far / n };
    }, [a, b]);
    const within = (r) => r.mean !== undefined && r.mean < 1.5 && r.far < 0.01;
    const told = (r) => `${r.size}, mean difference ${r.mean?.toFixed(3)} of 255, ${((r.far ?? 1) * 100).toFixed(2)} % of pixels off by more than 48`;
    const same = await compare(webgpu.png, webgl.png);
    check(webgpu.backend === "webgpu" && webgl.backend === "webgl2" && within(same),
      `the view's PNG is the same picture on WebGPU (wgpu) and WebGL2 (render::webgl): ${told(same)}`);
    const shown = await compare(webgpu.shown, webgl.shown);
    check(within(shown), `…and so is the view on the page (egui's texture; the WebGL2 compositor): ${told(shown)}`);
    const other = await compare(webgl.png, moved.png);
    check(!within(other), `…and a different pose is not: ${told(other)}`);
  });
}

await finish(async () => {
  for (const [mode, args, backend] of backends) await run(mode, args, backend);
  await forcedWebgl2();
  await softwareWebgpuTakesWebgl2();
  await samePictureOnBothBackends();
  await throttled();
}, stop);

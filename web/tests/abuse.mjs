// Browser tests of the page under abuse, on both backends: the GPU taken away (WebGL2:
// WEBGL_lose_context; WebGPU: the device destroyed) restarts the view with everything kept
// (an uploaded robot with its meshes, the pose, the kind: the same picture as before); losing
// it again and again ends in a readable message with a Reload button; a deliberate panic (the
// test-only trigger of a page opened with ?jaclab-test) in a frame or in a call from the page
// shows its message, sets data-status="error", and Reload brings the app back; meshes of a robot
// by link still being fetched when the GPU goes arrive in the restarted app.
import path from "node:path";
import { readFileSync } from "node:fs";
import { chromium } from "playwright-core";
import { check, onEachBackend, root, serveDist } from "./harness.mjs";

const { base, stop } = await serveDist();
const ready = (page) => page.waitForFunction(() => document.body.dataset.status === "ready", null, { timeout: 60000 });
const status = (page) => page.evaluate(() => document.body.dataset.status);

// Every WebGPU device the page asks for, so that the test can take the current one away.
const keepDevices = () => {
  window.__jaclabDevices = [];
  const adapter = globalThis.GPUAdapter?.prototype;
  if (!adapter) return;
  const request = adapter.requestDevice;
  adapter.requestDevice = async function (...args) {
    const device = await request.apply(this, args);
    window.__jaclabDevices.push(device);
    return device;
  };
};

/** Takes the GPU away the way the backend loses it; returns what was done. */
const loseGpu = (page) => page.evaluate(() => {
  if (window.jaclab.state().backend === "webgpu") {
    window.__jaclabDevices.at(-1).destroy();
    return "GPUDevice.destroy()";
  }
  const gl = document.getElementById("jaclab_canvas").getContext("webgl2");
  gl.getExtension("WEBGL_lose_context").loseContext();
  return "WEBGL_lose_context.loseContext()";
});

async function run(browser, mode) {
  const context = await browser.newContext({ viewport: { width: 1400, height: 1000 }, acceptDownloads: true });
  await context.addInitScript(keepDevices);
  const page = await context.newPage();
  const download = async (what) => {
    const [file] = await Promise.all([page.waitForEvent("download", { timeout: 30000 }),
      page.evaluate((w) => window.jaclab.download(w), what)]);
    return readFileSync(await file.path());
  };
  try {
    // An uploaded robot with meshes, posed and with another kind: all of it must survive.
    await page.goto(base);
    await ready(page);
    await page.setInputFiles("#jaclab_files", path.join(root, "tests", "data", "meshbot.zip"));
    await page.waitForFunction(() => window.jaclab.state().robot === "upload:meshbot.zip", null, { timeout: 20000 });
    await page.evaluate(() => window.jaclab.set({ q: [0.4, -0.3, 0.2], kind: "body", map: { joints: [1, 2], size: 64 } }));
    await page.waitForFunction(() => window.jaclab.state().map?.progress === 1, null, { timeout: 30000 });
    await page.waitForTimeout(300);
    const before = await page.evaluate(() => window.jaclab.state());
    const pictureBefore = await download("png");
    const mapShot = async () => {
      const [x, y, width, height] = (await page.evaluate(() => window.jaclab.layout())).map;
      return page.screenshot({ clip: { x, y, width, height } });
    };
    const mapBefore = await mapShot();
    const how = await loseGpu(page);
    await page.waitForFunction(() => window.jaclab.state()?.gpu_restarts === 1 &&
      document.body.dataset.status === "ready", null, { timeout: 30000 }).catch(() => {});
    const after = await page.evaluate(() => window.jaclab.state());
    check(after?.gpu_restarts === 1 && (await status(page)) === "ready",
      `${mode}: after ${how} the view started again (gpu_restarts ${after?.gpu_restarts}, status ${await status(page)})`);
    const same = (key) => JSON.stringify(after?.[key]) === JSON.stringify(before[key]);
    check(["robot", "urdf", "q", "kind", "jacobian", "missing_meshes", "map"].every(same) && after.backend === before.backend,
      `${mode}: the uploaded robot, its pose, kind and Jacobian are kept (${after?.robot}, q ${after?.q}, ${after?.kind})`);
    const pictureAfter = await download("png");
    if (process.env.JACLAB_ABUSE_PNGS) {
      const { writeFileSync } = await import("node:fs");
      writeFileSync(`/tmp/abuse-${mode}-before.png`, pictureBefore);
      writeFileSync(`/tmp/abuse-${mode}-after.png`, pictureAfter);
    }
    check(pictureAfter.equals(pictureBefore),
      `${mode}: the view after the restart is the same picture as before, meshes included (${pictureAfter.length} bytes)`);
    check((await mapShot()).equals(mapBefore), `${mode}: the manipulability map window shows the same picture again`);
    // The app goes on working: a slider edit through set() and its picture.
    await page.evaluate(() => window.jaclab.set({ q: [0.1, 0.1, 0.1] }));
    await page.waitForTimeout(300);
    const moved = await page.evaluate(() => window.jaclab.state());
    check(JSON.stringify(moved.q) === "[0.1,0.1,0.1]" && !(await download("png")).equals(pictureAfter),
      `${mode}: after the restart the arm still moves and is drawn`);

    // Lost again and again: the page stops trying and says so, with Reload.
    await page.evaluate(() => window.jaclab.set({ robot: "ur5", q: [0.3, -1.2, 1.4, -1.6, -1.4, 0.2] }));
    await page.waitForTimeout(300);
    for (let n = 2; n <= 4; n += 1) {
      await loseGpu(page);
      await page.waitForFunction((n) => document.body.dataset.status === "error" ||
        (window.jaclab.state()?.gpu_restarts === n && document.body.dataset.status === "ready"), n, { timeout: 30000 })
        .catch(() => {});
    }
    const message = await page.evaluate(() => document.getElementById("jaclab_error_text").textContent);
    check((await status(page)) === "error" && /lost its GPU 4 times within a minute/.test(message) &&
      await page.isVisible("#jaclab_reload"), `${mode}: the fourth loss in a minute shows "${message.slice(0, 70)}…" and Reload`);
    await page.click("#jaclab_reload");
    await ready(page);
    const reloaded = await page.evaluate(() => window.jaclab.state());
    check(reloaded.robot === "ur5" && JSON.stringify(reloaded.q) === "[0.3,-1.2,1.4,-1.6,-1.4,0.2]" && reloaded.gpu_restarts === 0,
      `${mode}: Reload brings back the robot and pose from the address (${reloaded.robot}, q ${reloaded.q})`);

    // A robot by link whose meshes are still on their way when the GPU goes: they reach the
    // restarted app and are drawn, with no input needed (the fetch asks the new renderer to
    // repaint).
    await page.route("**/meshes/**", async (route) => {
      await new Promise((r) => setTimeout(r, 2500));
      await route.continue();
    });
    await page.goto(`${base}?case=link#urdf=robots/jaclab_sample_description/urdf/two_arms.urdf`);
    await ready(page);
    const due = (await page.evaluate(() => window.jaclab.state())).loading;
    await loseGpu(page);
    await page.waitForFunction(() => window.jaclab.state()?.gpu_restarts === 1 && window.jaclab.state().loading === 0,
      null, { timeout: 30000 }).catch(() => {});
    const linked = await page.evaluate(() => window.jaclab.state());
    check(due > 0 && linked.gpu_restarts === 1 && linked.loading === 0 && linked.missing_meshes.length === 0 && linked.error === null,
      `${mode}: meshes of a robot by link still on their way (${due}) when the GPU went arrive after the restart (loading ${linked.loading}, missing ${JSON.stringify(linked.missing_meshes)})`);
    await page.unroute("**/meshes/**");

    // A panic in a frame, then one in a call from the page.
    for (const [where, words] of [["frame", "in a frame"], ["call", "in a call from the page"]]) {
      await page.goto(`${base}?jaclab-test&panic=${where}#robot=ur5`);
      await ready(page);
      const thrown = await page.evaluate((w) => { try { window.jaclabTest.panic(w); return null; } catch (e) { return `${e}`; } }, where);
      await page.waitForFunction(() => document.body.dataset.status === "error", null, { timeout: 10000 }).catch(() => {});
      const text = await page.evaluate(() => document.getElementById("jaclab_error_text").textContent);
      check((await status(page)) === "error" && text.includes(`a deliberate test panic (${words})`) &&
        text.includes("Reload the page") && await page.isVisible("#jaclab_reload"),
        `${mode}: a panic ${words} shows "${text.slice(0, 90)}…" with Reload (status ${await status(page)}${thrown ? `; the call threw ${thrown}` : ""})`);
      const state = await page.evaluate(() => { try { return window.jaclab.state(); } catch (e) { return `threw ${e}`; } });
      check(state === null, `${mode}: after the panic state() is null (${JSON.stringify(state)?.slice(0, 40)})`);
      await page.waitForTimeout(300);
      check((await status(page)) === "error", `${mode}: the status stays "error"`);
    }
    await page.click("#jaclab_reload");
    await ready(page);
    check((await page.evaluate(() => window.jaclab.state())).robot === "ur5", `${mode}: Reload after a panic starts the app again`);
    const plain = await context.newPage();
    await plain.goto(base);
    await ready(plain);
    check(await plain.evaluate(() => window.jaclabTest === undefined), `${mode}: without ?jaclab-test the page has no test trigger`);
    await plain.close();
  } finally {
    await context.close();
  }
}

await onEachBackend(chromium, run, stop);

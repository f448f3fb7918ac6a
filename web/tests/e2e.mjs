// End-to-end tests of the web app in Debian's Chromium (playwright-core), once on WebGPU
// (SwiftShader Vulkan) and once on the WebGL2 fallback. Needs web/dist (web/build.sh) and the
// CLI binary (target/debug/jaclab, or JACLAB_BIN) to compare numbers with.
import { chromium } from "playwright-core";
import { spawn, execFileSync } from "node:child_process";
import { mkdtempSync, readFileSync, rmSync } from "node:fs";
import { tmpdir } from "node:os";
import path from "node:path";
import { fileURLToPath } from "node:url";

const root = path.resolve(path.dirname(fileURLToPath(import.meta.url)), "..", "..");
const dist = path.join(root, "web", "dist");
const cli = process.env.JACLAB_BIN ?? path.join(root, "target", "debug", "jaclab");
const port = 8000 + Math.floor(Math.random() * 900);
const base = `http://127.0.0.1:${port}/`;
const common = ["--no-sandbox", "--no-first-run", "--disable-background-networking",
  "--disable-component-update", "--disable-sync", "--disable-quic"];
const webgpu = ["--enable-unsafe-webgpu", "--enable-features=Vulkan", "--use-vulkan=swiftshader",
  "--use-angle=swiftshader"];

let passed = 0;
let failed = 0;
const check = (ok, what) => {
  if (ok) { passed += 1; console.log(`ok   ${what}`); } else { failed += 1; console.log(`FAIL ${what}`); }
};

const server = spawn("python3", ["-m", "http.server", String(port), "--bind", "127.0.0.1", "--directory", dist],
  { stdio: "ignore" });
for (let i = 0; i < 100; i += 1) {
  try { if ((await fetch(base)).ok) break; } catch { /* not up yet */ }
  await new Promise((r) => setTimeout(r, 100));
}

const q = [0.1, 0.5, -0.3, 0.2, 0.4, 0.1];
const expected = JSON.parse(execFileSync(cli, ["jacobian", "--robot", "puma560", "--q", q.join(","),
  "--kind", "geometric", "--format", "json"]).toString());

async function run(mode, args, backend) {
  const profile = mkdtempSync(path.join(tmpdir(), "jaclab-chromium-"));
  const context = await chromium.launchPersistentContext(profile, {
    executablePath: "/usr/bin/chromium", headless: true, args: [...common, ...args],
    viewport: { width: 1400, height: 900 },
  });
  const errors = [];
  try {
    const page = context.pages()[0] ?? await context.newPage();
    page.on("console", (m) => { if (m.type() === "error") errors.push(m.text()); });
    page.on("pageerror", (e) => errors.push(String(e)));
    const start = Date.now();
    await page.goto(`${base}#robot=puma560&q=${q.join(",")}&kind=geometric`);
    await page.waitForFunction(() => document.body.dataset.status !== "loading", null, { timeout: 60000 });
    const status = await page.evaluate(() => document.body.dataset.status);
    // Start-up phases, from the page's performance marks (milliseconds since navigation start).
    const marks = await page.evaluate(() => Object.fromEntries(performance.getEntriesByType("mark")
      .map((m) => [m.name.replace("jaclab:", ""), Math.round(m.startTime)])));
    console.log(`     ${mode}: navigation to ${status} in ${marks[status] ?? "?"} ms (wasm started ${marks["wasm-started"]}, ` +
      `GPU ready ${marks["gpu-ready"]}; ${Date.now() - start} ms from the test's goto call)`);
    const shown = status === "ready" ? "" : await page.evaluate(() => document.getElementById("jaclab_error").textContent);
    check(status === "ready", `${mode}: status ready${shown ? ` (page says: ${shown})` : ""}${errors.length ? ` console: ${errors.join(" | ").slice(0, 1500)}` : ""}`);
    if (status !== "ready") return;
    const state = await page.evaluate(() => window.jaclab.state());
    check(state.backend === backend, `${mode}: backend ${state.backend} (expected ${backend})`);
    check(state.robot === "puma560" && JSON.stringify(state.q) === JSON.stringify(q), `${mode}: URL fragment applied`);
    let worst = 0;
    for (let r = 0; r < 6; r += 1) {
      for (let c = 0; c < 6; c += 1) worst = Math.max(worst, Math.abs(state.jacobian[r][c] - expected.jacobian[r][c]));
    }
    check(worst <= 1e-12, `${mode}: state().jacobian matches the CLI (max difference ${worst})`);
    check(JSON.stringify(state.rows) === JSON.stringify(expected.rows), `${mode}: rows ${state.rows}`);

    // Drag the q1 slider: the pose and the picture change.
    const before = await page.screenshot();
    await page.mouse.move(30, 292);
    await page.mouse.down();
    await page.mouse.move(95, 292, { steps: 8 });
    await page.mouse.up();
    await page.waitForFunction((q1) => window.jaclab.state().q[0] !== q1, q[0], { timeout: 10000 }).catch(() => {});
    await page.waitForTimeout(200);
    const dragged = await page.evaluate(() => window.jaclab.state());
    const after = await page.screenshot();
    check(dragged.q[0] !== q[0], `${mode}: slider drag moved q1 (${q[0]} -> ${dragged.q[0]})`);
    check(!before.equals(after), `${mode}: the picture changed`);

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
    check(errors.length === 0, `${mode}: no console errors${errors.length ? `: ${errors.join(" | ")}` : ""}`);
  } finally {
    await context.close();
    rmSync(profile, { recursive: true, force: true });
  }
}

try {
  await run("WebGPU", webgpu, "webgpu");
  await run("WebGL2", [], "webgl2");
} catch (e) {
  failed += 1;
  console.log(`FAIL ${e}`);
} finally {
  server.kill();
}
console.log(`${passed} passed, ${failed} failed`);
process.exit(failed === 0 ? 0 : 1);

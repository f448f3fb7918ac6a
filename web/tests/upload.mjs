// Measures opening Universal Robots' description (tests/fetch-descriptions.sh: 25 MB in 42 mesh
// files, 7.9 MB as a .zip) through the page's folder and file inputs on each backend: how long
// until the robot is shown with every mesh (`state().loading` 0), the page's long tasks
// meanwhile ([start after the upload, duration] in ms, Long Tasks API) and the longest gap
// between animation frames. Prints numbers (issue 34; figures in benches/README.md); run by
// hand after bash web/build.sh: node web/tests/upload.mjs [--backend webgpu|webgl2]
import { chromium } from "playwright-core";
import { existsSync } from "node:fs";
import path from "node:path";
import { askForBundle, backends, common, root, serveDist, started } from "./harness.mjs";

const descriptions = path.join(root, "target", "robot-descriptions");
const folder = path.join(descriptions, "robots", "ur_description");
if (!existsSync(folder)) {
  console.log(`the real robot descriptions are not in ${descriptions}: run bash tests/fetch-descriptions.sh`);
  process.exit(1);
}
const only = process.argv.includes("--backend") ? process.argv[process.argv.indexOf("--backend") + 1] : null;
const { base, stop } = await serveDist();
try {
  for (const [mode, args] of backends.filter(([, , name]) => !only || name === only)) {
    const browser = await chromium.launch({ executablePath: "/usr/bin/chromium", headless: true, args: [...common, ...args] });
    // (The WebGPU browser's page asks for the WebGPU bundle, as the tests' do.)
    const page = await (await askForBundle(await browser.newContext({ viewport: { width: 1366, height: 800 } }), args)).newPage();
    await page.goto(`${base}#robot=ur5`);
    await started(page);
    await page.waitForTimeout(1000);
    for (const [how, robot] of [["zip", "upload:ur_description.zip"], ["folder", "upload:ur_description"]]) {
      await page.evaluate(() => {
        window.__upload = { tasks: [], gaps: [], start: performance.now(), running: true };
        new PerformanceObserver((list) => {
          for (const e of list.getEntries()) window.__upload.tasks.push([Math.round(e.startTime - window.__upload.start), Math.round(e.duration)]);
        }).observe({ type: "longtask" });
        let last = performance.now();
        const tick = () => {
          const now = performance.now();
          window.__upload.gaps.push(now - last);
          last = now;
          if (window.__upload.running) requestAnimationFrame(tick);
        };
        requestAnimationFrame(tick);
      });
      if (how === "zip") await page.setInputFiles("#jaclab_files", path.join(descriptions, "ur_description.zip"));
      else await page.setInputFiles("#jaclab_folder", folder);
      await page.waitForFunction((r) => window.jaclab.state().robot === r && window.jaclab.state().loading === 0, robot, { timeout: 60000 })
        .catch(() => {});
      const shown = await page.evaluate(() => Math.round(performance.now() - window.__upload.start));
      // The frames after: the full picture, drawn once the scene is complete.
      await page.waitForTimeout(1500);
      const r = await page.evaluate(() => {
        window.__upload.running = false;
        const s = window.jaclab.state();
        // (The observer reports each task once per document it saw; distinct ones kept.)
        const tasks = [...new Map(window.__upload.tasks.map((t) => [t.join(), t])).values()];
        return { tasks, worstGap: Math.round(Math.max(...window.__upload.gaps)), robot: s.robot, missing: s.missing_meshes.length, error: s.error };
      });
      const durations = r.tasks.map((t) => t[1]);
      console.log(`${mode} ${how}: ${r.robot} shown with every mesh after ${shown} ms (missing ${r.missing}, error ${r.error}); ` +
        `${durations.length} long tasks, ${durations.filter((d) => d > 100).length} over 100 ms, longest ${Math.max(0, ...durations)} ms; ` +
        `longest frame gap ${r.worstGap} ms; tasks ${JSON.stringify(r.tasks)}`);
    }
    await browser.close();
  }
} finally {
  stop();
}

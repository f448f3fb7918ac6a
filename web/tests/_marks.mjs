import { chromium } from "playwright-core";
import { backends, serveDist, withFreshProfile } from "./harness.mjs";
const { base, stop } = await serveDist();
try {
  for (const [name, args] of backends) for (let i = 0; i < 3; i++) {
    await withFreshProfile(chromium, args, { width: 1400, height: 900 }, async (context, page) => {
      await page.goto(base);
      await page.waitForFunction(() => document.body.dataset.status !== "loading", null, { timeout: 60000 });
      const m = await page.evaluate(() => performance.getEntriesByType("mark").map((m) => `${m.name.replace("jaclab:", "")} ${Math.round(m.startTime)}`).join(", "));
      console.log(name, m);
    });
  }
} finally { stop(); }

// Browser tests of the layouts by width class, on both backends: a phone in portrait (touch,
// devicePixelRatio 3), 1024×768, 1366×768, 1920×1080, and the app in a 640×400 iframe of a
// course page. window.jaclab.layout() is checked (class, view size, every shown panel inside
// the window), a tab tap and a touch drag on a joint slider change what is shown, a touch
// drag in the view orbits, and a resize from wide to narrow keeps the state.
import { chromium } from "playwright-core";
import { backends, check, common, finish, firstSlider, serveDist, watchLongTasks } from "./harness.mjs";

const { base, stop } = await serveDist();
const q = [0.3, -1.2, 1.4, -1.6, -1.4, 0.2];
const link = `${base}#robot=ur5&q=${q.join(",")}`;

const ready = (target) => target.waitForFunction(() => document.body?.dataset.status === "ready", null, { timeout: 60000 });
/** The next frames have been drawn (the layout reported is the live size's). */
const settle = (page) => page.waitForTimeout(400);
/** Waits until layout() reports the window's new size (a resize lays out in the next frame). */
const laidOutAt = (target, width, height) => target.waitForFunction(([w, h]) => {
  const layout = window.jaclab?.layout();
  return layout?.width === w && layout?.height === h;
}, [width, height], { timeout: 20000 }).catch(() => {});

/** Checks a layout() answer against the window: class, view share, shown panels inside it. */
function checkLayout(where, layout, width, height, expected) {
  check(layout.class === expected && layout.width === width && layout.height === height,
    `${where}: class ${layout.class} at ${layout.width}×${layout.height} (expected ${expected} at ${width}×${height})`);
  const [vx, vy, vw, vh] = layout.view;
  const shown = Object.entries(layout.panels).filter(([, r]) => r !== null);
  const outside = shown.filter(([, [x, y, w, h]]) => x < 0 || y < 0 || x + w > width + 0.5 || y + h > height + 0.5);
  check(outside.length === 0 && vx >= 0 && vy >= 0 && vx + vw <= width + 0.5 && vy + vh <= height + 0.5,
    `${where}: the view and every shown panel are inside the window${outside.length ? ` (outside: ${JSON.stringify(outside)})` : ""}`);
  const big = expected === "narrow" ? vh >= 0.45 * height && vw >= width - 1
    : expected === "medium" ? vw >= 0.6 * width && vh >= 0.8 * height
      : vw >= 0.35 * width && vh >= 0.8 * height;
  check(big, `${where}: the view is big enough (${Math.round(vw)}×${Math.round(vh)})`);
  const names = shown.map(([name]) => name);
  check(expected === "wide" ? names.includes("robot") && names.includes("jacobian") : names.length === 1,
    `${where}: panels shown: ${names.join(", ")}`);
}

/** A one-finger drag through the DevTools protocol (real touch events, as a phone sends). */
async function touchDrag(page, from, to) {
  const cdp = await page.context().newCDPSession(page);
  const point = (p) => [{ x: p.x, y: p.y, id: 1 }];
  await cdp.send("Input.dispatchTouchEvent", { type: "touchStart", touchPoints: point(from) });
  for (let i = 1; i <= 8; i += 1) {
    const t = i / 8;
    await cdp.send("Input.dispatchTouchEvent", {
      type: "touchMove", touchPoints: point({ x: from.x + (to.x - from.x) * t, y: from.y + (to.y - from.y) * t }),
    });
    await page.waitForTimeout(30);
  }
  await cdp.send("Input.dispatchTouchEvent", { type: "touchEnd", touchPoints: [] });
  await cdp.detach();
}

const center = ([x, y, w, h]) => ({ x: x + w / 2, y: y + h / 2 });

/** Runs `body` on a new page of a fresh browser context with `options`, then closes it. */
async function withPage(browser, options, body) {
  const context = await browser.newContext(options);
  try {
    await body(await context.newPage());
  } finally {
    await context.close();
  }
}

async function phone(browser, mode) {
  const options = { viewport: { width: 390, height: 844 }, deviceScaleFactor: 3, isMobile: true, hasTouch: true };
  await withPage(browser, options, async (page) => {
    await page.goto(link);
    await ready(page);
    await laidOutAt(page, 390, 844);
    let layout = await page.evaluate(() => window.jaclab.layout());
    checkLayout(`${mode} phone 390×844`, layout, 390, 844, "narrow");
    const canvas = await page.evaluate(() => {
      const c = document.getElementById("jaclab_canvas");
      return { width: c.width, css: c.clientWidth, dpr: window.devicePixelRatio };
    });
    check(canvas.dpr === 3 && canvas.width === canvas.css * 3,
      `${mode} phone: drawn at the device's pixel ratio (${canvas.width} px for ${canvas.css} CSS px, dpr ${canvas.dpr})`);
    // Chromium's emulation sizes the canvas at one pixel per CSS pixel first (the app puts it
    // right: jaclab:canvas-resized); no frame is laid out for that size (a ninth of the screen).
    const marks = await page.evaluate(() => performance.getEntriesByType("mark").map((m) => [m.name, m.startTime]));
    const resized = marks.filter(([n]) => n === "jaclab:canvas-resized").map(([, t]) => t);
    const laidOut = marks.filter(([n]) => n === "jaclab:first-ui" || n === "jaclab:ready").map(([, t]) => t);
    check(laidOut.length >= 2 && laidOut.every((t) => resized.every((r) => t > r)),
      `${mode} phone: no frame laid out before the canvas had its size (canvas resized ${resized.length} time(s), at ${resized.map(Math.round)} ms; first UI and ready at ${laidOut.map(Math.round)} ms)`);
    const tabs = Object.entries(layout.tabs);
    check(tabs.length === 5 && tabs.every(([, [, , w, h]]) => w >= 32 && h >= 32),
      `${mode} phone: five tabs, each at least 32 px (${tabs.map(([n, r]) => `${n} ${Math.round(r[2])}×${Math.round(r[3])}`).join(", ")})`);

    // A tap on a tab shows its panel, only that one.
    const tap = center(layout.tabs.jacobian);
    await page.touchscreen.tap(tap.x, tap.y);
    await settle(page);
    layout = await page.evaluate(() => window.jaclab.layout());
    const shown = Object.entries(layout.panels).filter(([, r]) => r !== null).map(([n]) => n);
    check(shown.length === 1 && shown[0] === "jacobian", `${mode} phone: a tap on the Jacobian tab shows it (${shown})`);
    const back = center(layout.tabs.joints);
    await page.touchscreen.tap(back.x, back.y);
    await settle(page);
    layout = await page.evaluate(() => window.jaclab.layout());

    // A touch drag along the first joint slider moves the joint.
    const slider = firstSlider(layout);
    const before = await page.evaluate(() => window.jaclab.state().q[0]);
    await touchDrag(page, { x: slider.x + 30, y: slider.y }, { x: slider.x + 150, y: slider.y });
    await settle(page);
    const after = await page.evaluate(() => window.jaclab.state().q[0]);
    check(after !== before, `${mode} phone: a touch drag on the slider moved q1 (${before} -> ${after})`);

    // One finger in the view orbits: the picture changes, the pose does not.
    const view = layout.view;
    const clip = { x: view[0], y: view[1], width: view[2], height: view[3] };
    const shot = await page.screenshot({ clip });
    const pose = await page.evaluate(() => JSON.stringify(window.jaclab.state().q));
    await touchDrag(page, { x: view[0] + view[2] * 0.3, y: view[1] + view[3] * 0.5 },
      { x: view[0] + view[2] * 0.7, y: view[1] + view[3] * 0.5 });
    await settle(page);
    const orbited = await page.screenshot({ clip });
    const samePose = await page.evaluate(() => JSON.stringify(window.jaclab.state().q));
    check(!shot.equals(orbited) && pose === samePose, `${mode} phone: a one-finger drag in the view orbits the camera`);
  });
}

async function desktop(browser, mode) {
  await withPage(browser, { viewport: { width: 1366, height: 768 } }, async (page) => {
    await page.goto(link);
    await ready(page);
    for (const [width, height, expected] of [[1366, 768, "wide"], [1920, 1080, "wide"], [1024, 768, "medium"]]) {
      await page.setViewportSize({ width, height });
      await laidOutAt(page, width, height);
      checkLayout(`${mode} ${width}×${height}`, await page.evaluate(() => window.jaclab.layout()), width, height, expected);
    }
    // Wide to narrow and back: the robot, the pose and the kind stay.
    await page.setViewportSize({ width: 1366, height: 768 });
    await page.evaluate(() => window.jaclab.set({ q: [0.1, -1.0, 1.2, -1.5, -1.3, 0.4], kind: "body" }));
    await settle(page);
    const wide = await page.evaluate(() => window.jaclab.state());
    await page.setViewportSize({ width: 390, height: 844 });
    await laidOutAt(page, 390, 844);
    const narrow = await page.evaluate(() => ({ layout: window.jaclab.layout(), state: window.jaclab.state() }));
    check(narrow.layout.class === "narrow" && JSON.stringify(narrow.state.q) === JSON.stringify(wide.q) &&
      narrow.state.kind === "body" && narrow.state.robot === "ur5",
      `${mode}: a resize from wide to narrow keeps the state (${narrow.layout.class}, q ${narrow.state.q})`);
  });
}

async function iframe(browser, mode) {
  await withPage(browser, { viewport: { width: 900, height: 600 } }, async (page) => {
    await page.setContent(`<!doctype html><h1 style="font:16px sans-serif">Lecture 4: the Jacobian</h1>
      <iframe id="lab" src="${link}" width="640" height="400" style="border:0"></iframe>`);
    const frame = await (await page.waitForSelector("#lab")).contentFrame();
    await ready(frame);
    await laidOutAt(frame, 640, 400);
    checkLayout(`${mode} iframe 640×400`, await frame.evaluate(() => window.jaclab.layout()), 640, 400, "narrow");
  });
}

await finish(async () => {
  for (const [mode, args] of backends) {
    const browser = watchLongTasks(
      await chromium.launch({ executablePath: "/usr/bin/chromium", headless: true, args: [...common, ...args] }), args);
    try {
      await phone(browser, mode);
      await desktop(browser, mode);
      await iframe(browser, mode);
    } finally {
      await browser.close();
    }
  }
}, stop);

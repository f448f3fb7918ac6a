// Browser tests of accessibility, on both backends, reading what Chromium gives a screen reader
// (CDP Accessibility.getFullAXTree, with --force-renderer-accessibility) and driving the page by
// the keyboard alone (no mouse event at all):
// - the default screen: every focusable node of the tree has a role and a name; the joint
//   sliders' values equal state().q; the matrix is a table whose cells equal state().jacobian
//   to the digits shown, with the rows [v; ω] as row headers and the joints as column headers;
//   the view has a description that follows the state;
// - a singular pose is announced by the polite live region ("rank 5 of 6 …");
// - a keyboard-only walk through the note lesson: Tab to the answer field, type, Enter, the
//   verdict; Alt+→ to the next step; Tab to a joint slider, ArrowRight moves it; Tab to the 3-D
//   view, ArrowLeft orbits it; Escape and ? (the shortcuts window);
// - a lesson whose text holds markup (<img src=x onerror=…>) shows it as text: no element, no
//   script ran;
// - the page declares a Content-Security-Policy, and no violation is reported;
// - inside a course page's <iframe>, Tab leaves the app at its end (no keyboard trap);
// - axe-core (npm) finds no violation of the WCAG 2.2 A/AA rules on the default screen, a
//   lesson step, an embedded lesson and the phone layout;
// - browser zoom at 200 % and 400 % reflows to the narrow layout with no sideways scrolling and
//   no control of the 100 % screen lost;
// - prefers-reduced-motion, prefers-contrast: more and forced-colors start reduced motion (a
//   snap jumps) and the high-contrast theme.
import { chromium } from "playwright-core";
import { asTheTests, axe, check, onEachBackend, pageWithErrors, serveDist } from "./harness.mjs";

const { base, stop } = await serveDist();
const ready = (target) => target.waitForFunction(() => document.body?.dataset.status === "ready", null, { timeout: 90000 });
const settle = (page, ms = 400) => page.waitForTimeout(ms);
/** Waits (up to 15 s: a software-rendered WebGPU frame can take half a second) for `test` of
 * `state()` to hold; returns the state then. */
const until = async (page, test, arg) => {
  await page.waitForFunction(test, arg, { timeout: 15000 }).catch(() => {});
  return page.evaluate(() => window.jaclab.state());
};
const cellText = (x) => { const v = Math.abs(x) < 5e-5 ? 0 : x; return `${v >= 0 ? "+" : "-"}${Math.abs(v).toFixed(4)}`; };

/** The accessibility tree's nodes as a screen reader gets them: role, name, value, and whether
 * the node is focusable. */
async function axTree(page) {
  // (The browser builds the tree on the page's thread: the tests' work, not the app's.)
  const nodes = await asTheTests(page, async () => {
    const client = await page.context().newCDPSession(page);
    await client.send("Accessibility.enable");
    const { nodes } = await client.send("Accessibility.getFullAXTree");
    await client.detach();
    return nodes;
  });
  const prop = (n, name) => n.properties?.find((p) => p.name === name)?.value?.value;
  return nodes.filter((n) => !n.ignored).map((n) => ({
    role: n.role?.value, name: n.name?.value ?? "", value: n.value?.value, description: n.description?.value,
    focusable: prop(n, "focusable") === true, valuetext: prop(n, "valuetext"),
  }));
}

/** Presses `key` until the focused mirror element matches `want` (up to `limit` presses). */
async function tabTo(page, want, limit = 80, key = "Tab") {
  for (let i = 0; i < limit; i += 1) {
    await page.keyboard.press(key);
    await settle(page, 60);
    const here = await page.evaluate(() => {
      const e = document.activeElement;
      return { role: e?.getAttribute("role"), label: e?.getAttribute("aria-label") ?? e?.textContent, tag: e?.tagName,
        valuetext: e?.getAttribute("aria-valuetext") ?? "" };
    });
    if (want(here)) return here;
  }
  return null;
}

async function at(browser, url, body, viewport = { width: 1400, height: 900 }) {
  const { context, page, errors } = await pageWithErrors(browser, viewport);
  // No mouse: any pointer event on the page fails the keyboard walk.
  await page.addInitScript(() => {
    window.__pointer = 0;
    window.__csp = [];
    for (const t of ["mousedown", "mouseup", "click", "pointerdown"]) {
      window.addEventListener(t, (e) => { if (e.isTrusted && e.detail > 0) window.__pointer += 1; }, true);
    }
    document.addEventListener("securitypolicyviolation", (e) => window.__csp.push(`${e.violatedDirective} ${e.blockedURI}`));
  });
  try {
    // (Not waiting for `load` or even `DOMContentLoaded`: with the accessibility tree forced on,
    // a busy machine held them past playwright's 30 s; `ready` is what counts.)
    await page.goto(url, { waitUntil: "commit" });
    await ready(page);
    await settle(page, 600);
    await body(page, errors);
  } finally {
    await context.close();
  }
}

/** The mirror's Tab stops, as "role:name". */
const controls = (page) => page.evaluate(() => [...document.querySelectorAll("#jaclab_a11y [tabindex='0']")]
  .map((e) => `${e.getAttribute("role") ?? e.tagName.toLowerCase()}:${(e.getAttribute("aria-label") ?? e.textContent).trim()}`));

/** A page at `url` in a new context with `options` (viewport, zoom, media), once it is ready. */
async function opened(browser, url, options) {
  const context = await browser.newContext(options);
  const page = await context.newPage();
  const errors = [];
  page.on("pageerror", (e) => errors.push(`${e}`));
  await page.goto(url, { waitUntil: "commit" });
  await ready(page);
  await settle(page, 600);
  return { context, page, errors };
}

/** Browser zoom at 200 % and 400 % of a 1280 × 800 window (the CSS viewport shrinks, the
 * device pixel ratio grows): the page reflows to the narrow layout with no sideways scrolling,
 * and every control of the 100 % screen is still there, behind the tabs. */
async function zoomed(browser, mode) {
  const url = `${base}#robot=ur5`;
  const at100 = await opened(browser, url, { viewport: { width: 1280, height: 800 } });
  const all = new Set(await controls(at100.page));
  await at100.context.close();
  for (const zoom of [2, 4]) {
    const { context, page } = await opened(browser, url,
      { viewport: { width: 1280 / zoom, height: 800 / zoom }, deviceScaleFactor: zoom });
    const layout = await page.evaluate(() => window.jaclab.layout());
    const seen = new Set(await controls(page));
    const tabs = { Robot: "robot", Joints: "joints", Jacobian: "jacobian", Singular: "singularities", Move: "move" };
    for (const [title, key] of Object.entries(tabs)) {
      const found = await page.evaluate((t) => {
        const tab = [...document.querySelectorAll("#jaclab_a11y [tabindex='0']")].find((e) => e.getAttribute("aria-label") === t);
        tab?.click();
        return tab !== undefined;
      }, title);
      if (found) {
        // Until the tab's panel is shown, and a pass more for the mirror to follow.
        await page.waitForFunction((k) => window.jaclab.layout().panels[k] !== null, key, { timeout: 15000 }).catch(() => {});
        await settle(page, 400);
        for (const c of await controls(page)) seen.add(c);
      }
    }
    // (The wide layout's panel divider has no counterpart in the tabs.)
    const lost = [...all].filter((c) => !seen.has(c) && c !== "separator:Resize panel");
    const sideways = await page.evaluate(() => document.documentElement.scrollWidth > window.innerWidth);
    check(layout.class === "narrow" && !sideways && lost.length === 0 && all.size > 30,
      `${mode}: at ${zoom * 100} % zoom (${layout.width}×${layout.height} CSS px, ${layout.class}) the page reflows without sideways scrolling and all ${all.size} controls of the 100 % screen are reachable${lost.length ? `; lost: ${lost.join(", ")}` : ""}`);
    await context.close();
  }
}

/** The browser's preferences: reduced motion and more contrast start the app with reduced
 * motion and the high-contrast theme (a snap then jumps, with no pose in between), forced
 * colours too; with no preference the app follows the system's light or dark. */
async function preferences(browser, mode) {
  const url = `${base}#robot=planar2r&q=0.3,0.4`;
  const reduced = await opened(browser, url, { viewport: { width: 1400, height: 900 }, reducedMotion: "reduce", contrast: "more" });
  const { page } = reduced;
  const display = (await page.evaluate(() => window.jaclab.state())).display;
  check(display.reduced_motion === true && display.theme === "high-contrast" && display.high_contrast === true,
    `${mode}: prefers-reduced-motion and prefers-contrast: more start reduced motion and the high-contrast theme (${JSON.stringify(display)})`);
  await page.evaluate(() => {
    window.__t = [];
    window.__poll = setInterval(() => { const t = window.jaclab.state().snap?.t; if (t !== undefined) window.__t.push(t); }, 10);
    [...document.querySelectorAll("#jaclab_a11y [tabindex='0']")].find((e) => e.getAttribute("aria-label") === "snap to nearest singularity")?.click();
  });
  const landed = await until(page, () => window.jaclab.state().snap?.t === 1);
  await settle(page, 300);
  const seen = await page.evaluate(() => { clearInterval(window.__poll); return [...new Set(window.__t)]; });
  check(landed.snap?.t === 1 && Math.abs(landed.q[1]) < 1e-9 && seen.every((t) => t === 0 || t === 1),
    `${mode}: with reduced motion a snap jumps to the singular pose (q2 ${landed.q[1]}), no pose in between (t seen: ${seen.join(", ")})`);
  check(reduced.errors.length === 0, `${mode}: no page errors with the preferences${reduced.errors.length ? `: ${reduced.errors.join(" | ")}` : ""}`);
  await reduced.context.close();
  const forced = await opened(browser, url, { viewport: { width: 1000, height: 700 }, forcedColors: "active" });
  const forcedDisplay = (await forced.page.evaluate(() => window.jaclab.state())).display;
  await forced.context.close();
  const plain = await opened(browser, url, { viewport: { width: 1000, height: 700 }, colorScheme: "light" });
  const plainDisplay = (await plain.page.evaluate(() => window.jaclab.state())).display;
  await plain.context.close();
  check(forcedDisplay.high_contrast === true && plainDisplay.theme === "system" && plainDisplay.reduced_motion === false
    && plainDisplay.dark === false && plainDisplay.high_contrast === false,
    `${mode}: forced colours start high contrast too; with no preference the app follows the system (light here): ${JSON.stringify(plainDisplay)}`);
}

// `node web/tests/access.mjs low-vision` runs only the zoom and preference checks.
const onlyLowVision = process.argv[2] === "low-vision";

async function run(browser, mode) {
  await zoomed(browser, mode);
  await preferences(browser, mode);
  if (onlyLowVision) return;
  // The default screen (UR5), read as a screen reader gets it.
  await at(browser, `${base}#robot=ur5`, async (page, errors) => {
    const tree = await axTree(page);
    // (The canvas and eframe's text agent are out of the Tab order, tabindex -1, and hidden.)
    const focusable = tree.filter((n) => n.focusable && !["RootWebArea", "main", "Canvas"].includes(n.role));
    const unnamed = focusable.filter((n) => !n.role || !n.name.trim());
    check(focusable.length > 30 && unnamed.length === 0,
      `${mode}: ${focusable.length} focusable nodes in the accessibility tree, each with a role and a name${unnamed.length ? `; unnamed: ${JSON.stringify(unnamed.slice(0, 5))}` : ""}`);
    const state = await page.evaluate(() => window.jaclab.state());
    const sliders = tree.filter((n) => n.role === "slider");
    const all = await page.evaluate(() => Array.from(document.querySelectorAll("#jaclab_a11y [role=slider]"),
      (e) => [e.getAttribute("aria-label"), Number(e.getAttribute("aria-valuenow")), e.getAttribute("aria-valuetext")]));
    // The joint sliders say "name value unit" (the robot's parameters come before them).
    const dom = all.filter(([label, , text]) => / (rad|m)$/.test(text ?? "") && text.startsWith(`${label} `));
    const names = state.q.map((_, i) => dom[i]?.[0]);
    const joint = (name) => dom.find(([label]) => label === name);
    check(sliders.length >= 6 && names.every((n, i) => n && joint(n)[1] === state.q[i]),
      `${mode}: the joint sliders are sliders named by their joints, valuenow = state().q (${dom.slice(0, 6).map((d) => d[1]).join(", ")})`);
    check(names[0] === "shoulder_pan" && joint(names[0])?.[2] === `shoulder_pan ${state.q[0].toFixed(2)} rad`,
      `${mode}: a slider's value text says name, value and unit ("${joint(names[0])?.[2]}")`);
    const table = await page.evaluate(() => {
      const t = document.querySelector("#jaclab_a11y [role=table]");
      if (!t) return null;
      const rows = Array.from(t.querySelectorAll("[role=row]"), (r) => Array.from(r.querySelectorAll("[role=cell],[role=rowheader],[role=columnheader]"), (c) => [c.getAttribute("role"), c.textContent]));
      return { label: t.getAttribute("aria-label"), rows };
    });
    const headerRow = table?.rows[0] ?? [];
    const body = table?.rows.slice(1, 7) ?? [];
    const entriesMatch = body.length === 6 && body.every((row, r) => row[0][0] === "rowheader" && row[0][1] === state.rows[r] &&
      row.slice(1).every(([role, text], c) => role === "cell" && text === cellText(state.jacobian[r][c])));
    check(table && headerRow.filter(([role]) => role === "columnheader").length === 6 && entriesMatch,
      `${mode}: the matrix is a table (${table?.label}): rows ${body.map((r) => r[0]?.[1]).join(" ")} as row headers, the joints as column headers, every entry = state().jacobian to the digits shown`);
    const axTable = tree.filter((n) => n.role === "table").length;
    const axCells = tree.filter((n) => n.role === "cell" || n.role === "gridcell").length;
    check(axTable >= 1 && axCells >= 36, `${mode}: the accessibility tree has the table (${axTable}) and its ${axCells} cells`);
    const view = tree.find((n) => n.role === "application");
    check(view && /3-D view of ur5/i.test(view.description ?? "") && /Tool at x/.test(view.description ?? ""),
      `${mode}: the 3-D view is described: "${(view?.description ?? "").slice(0, 120)}…"`);
    const texts = tree.map((n) => n.name).join(" | ");
    check(/rank 6 of 6/.test(texts) && /manipulability/.test(texts) && /condition number/.test(texts),
      `${mode}: the rank, manipulability and condition number are text in the tree`);
    check(!/\^\{/.test(texts), `${mode}: no raw formula markup (^{…}) in the tree`);
    // A singular pose (wrist: q5 = 0) is announced politely.
    await page.evaluate(() => window.jaclab.set({ q: [0, -1.2, 1.4, -0.4, 0, 0.3] }));
    await page.waitForFunction(() => /rank 5 of 6/.test(document.querySelector("#jaclab_a11y [role=status]")?.textContent ?? ""), null, { timeout: 10000 }).catch(() => {});
    const live = await page.evaluate(() => {
      const s = document.querySelector("#jaclab_a11y [role=status]");
      return s && { text: s.textContent, live: s.getAttribute("aria-live") };
    });
    check(live?.live === "polite" && /^rank 5 of 6: joints \d/.test(live.text),
      `${mode}: the live region says "${live?.text}"`);
    const csp = await page.evaluate(() => ({
      meta: document.querySelector('meta[http-equiv="Content-Security-Policy"]')?.content ?? "",
      violations: window.__csp,
      inline: document.querySelectorAll("script:not([src])").length,
    }));
    check(/script-src 'self' 'wasm-unsafe-eval'/.test(csp.meta) && csp.violations.length === 0 && csp.inline === 0,
      `${mode}: the page runs under its Content-Security-Policy with no inline script and no violation${csp.violations.length ? `: ${csp.violations.join(", ")}` : ""}`);
    check(errors.length === 0, `${mode}: no console errors${errors.length ? `: ${errors.join(" | ")}` : ""}`);
    const violations = await axe(page);
    check(violations.length === 0, `${mode}: axe-core, the default screen: no WCAG 2.2 A/AA violation${violations.length ? `: ${violations.join("; ")}` : ""}`);
  });
  for (const [what, url, viewport] of [
    ["a lesson step", "#lesson=note&step=3", { width: 1400, height: 900 }],
    ["the phone layout", "#lesson=note&step=4", { width: 390, height: 844 }],
  ]) {
    await at(browser, `${base}${url}`, async (page) => {
      const violations = await axe(page);
      check(violations.length === 0, `${mode}: axe-core, ${what}: no WCAG 2.2 A/AA violation${violations.length ? `: ${violations.join("; ")}` : ""}`);
    }, viewport);
  }

  // The keyboard alone: the note lesson's first question, the next step, a joint, the view.
  await at(browser, `${base}#lesson=note&step=1`, async (page) => {
    const field = await tabTo(page, (h) => h.tag === "INPUT" && /your answer/.test(h.label ?? ""));
    check(field !== null, `${mode}: Tab reaches the answer field ("${field?.label}")`);
    await page.keyboard.type("4");
    await page.waitForFunction(() => document.activeElement?.value === "4", null, { timeout: 15000 }).catch(() => {});
    await settle(page, 300);
    await page.keyboard.press("Enter");
    await page.waitForFunction(() => /Correct|Not right/.test(document.querySelector("#jaclab_a11y [role=status]")?.textContent ?? ""), null, { timeout: 15000 }).catch(() => {});
    const verdict = await page.evaluate(() => document.querySelector("#jaclab_a11y [role=status]")?.textContent ?? "");
    check(/^Correct\./.test(verdict), `${mode}: typing 4 and Enter answers the question, and the live region says "${verdict.slice(0, 80)}"`);
    await page.keyboard.press("Alt+ArrowRight");
    await until(page, () => window.jaclab.lesson()?.step === 2);
    const lesson = await page.evaluate(() => window.jaclab.lesson());
    check(lesson.step === 2, `${mode}: Alt+→ goes to the next step (step ${lesson.step})`);
    const before = (await page.evaluate(() => window.jaclab.state())).q;
    // A joint's slider (its value text is "name value unit"; the robot's parameters come first).
    const slider = await tabTo(page, (h) => h.role === "slider" && / (rad|m)$/.test(h.valuetext) && h.valuetext.startsWith(`${h.label} `));
    // The focused slider is in view (WCAG 2.4.11): egui scrolls its panel to a widget focused
    // through the mirror when the widget lies out of the window (app/access/web_mirror.rs).
    // Where its widget is: the offsets the mirror gives each element (a box the browser has
    // scrolled to show a focused child moves that child's rectangle, not the widget).
    const widget = () => {
      const e = document.activeElement;
      let top = 0;
      for (let n = e; n && n.id !== "jaclab_a11y"; n = n.offsetParent) top += n.offsetTop;
      return e ? [Math.round(top), Math.round(top + e.offsetHeight), window.innerHeight] : null;
    };
    let box = null;
    for (let i = 0; i < 50; i += 1) {
      box = await page.evaluate(widget);
      if (box !== null && box[0] >= 0 && box[1] <= box[2]) break;
      await settle(page, 100);
    }
    check(box !== null && box[0] >= 0 && box[1] <= box[2],
      `${mode}: the focused slider "${slider?.label}" is in the window (top ${box?.[0]}, bottom ${box?.[1]} of ${box?.[2]} px)`);
    await page.keyboard.press("ArrowRight");
    const after = (await until(page, (q) => window.jaclab.state().q.some((x, i) => x !== q[i]), before)).q;
    const moved = after.findIndex((q, i) => q !== before[i]);
    check(slider !== null && moved >= 0 && after[moved] > before[moved],
      `${mode}: Tab to the slider "${slider?.label}", ArrowRight moves joint ${moved + 1}: ${before[moved]} → ${after[moved]}`);
    // The mirror's cost as the joint moves (reported, not a timed check: benches/README.md).
    const costs = [];
    for (let i = 0; i < 10; i += 1) {
      await page.keyboard.press("ArrowRight");
      await settle(page, 150);
      const m = (await page.evaluate(() => window.jaclab.state())).accessibility_mirror;
      if (m) costs.push(m.update_ms);
    }
    costs.sort((a, b) => a - b);
    const mirror = (await page.evaluate(() => window.jaclab.state())).accessibility_mirror;
    check(mirror?.elements > 100 && costs.length === 10,
      `${mode}: the mirror shows ${mirror?.elements} elements; its update while a joint moves by keys: median ${costs[5]?.toFixed(2)} ms, max ${costs[9]?.toFixed(2)} ms`);
    await page.keyboard.press("End");
    const end = (await until(page, ([i, x]) => window.jaclab.state().q[i] > x, [moved, after[moved]])).q[moved];
    check(end > after[moved], `${mode}: End sends the slider to its upper limit (${end})`);
    const camera = (await page.evaluate(() => window.jaclab.state())).camera;
    const view = await tabTo(page, (h) => h.role === "application", 250);
    await page.keyboard.press("ArrowLeft");
    await page.keyboard.press("ArrowLeft");
    const orbited = (await until(page, (yaw) => window.jaclab.state().camera.yaw < yaw, camera.yaw)).camera;
    check(view !== null && orbited.yaw < camera.yaw, `${mode}: Tab to the 3-D view, ← orbits it (yaw ${camera.yaw.toFixed(2)} → ${orbited.yaw.toFixed(2)})`);
    await page.keyboard.press("0");
    const reset = await until(page, (yaw) => window.jaclab.state().camera.yaw === yaw, camera.yaw);
    check(reset.camera.yaw === camera.yaw, `${mode}: 0 resets the camera`);
    // The window lists the shortcuts ("Tab / Shift+Tab": "next / previous control").
    const shown = () => document.querySelector("#jaclab_a11y")?.textContent.includes("next / previous control");
    await page.keyboard.press("?");
    await page.waitForFunction(shown, null, { timeout: 15000 }).catch(() => {});
    const shortcuts = await page.evaluate(shown);
    await page.keyboard.press("Escape");
    await page.waitForFunction(() => !document.querySelector("#jaclab_a11y")?.textContent.includes("next / previous control"), null, { timeout: 15000 }).catch(() => {});
    const closed = !(await page.evaluate(shown));
    check(shortcuts && closed, `${mode}: ? opens the shortcuts window, Escape closes it`);
    const pointer = await page.evaluate(() => window.__pointer);
    check(pointer === 0, `${mode}: the walk used no mouse event (${pointer})`);
  });

  // A lesson by link with markup in its text: shown as text, never as an element.
  await at(browser, `${base}#robot=ur5`, async (page) => {
    await page.route("**/evil.json", (route) => route.fulfill({ contentType: "application/json", body: JSON.stringify({
      version: 1, title: "<b>Bold</b> title", steps: [
        { title: "<img src=x onerror=window.__pwned=1>", text: "Text <img src=x onerror=window.__pwned=2> <script>window.__pwned=3</script>", robot: "ur5" },
      ] }) }));
    await page.evaluate(() => window.jaclab.set({ lesson: "lessons/evil.json" }));
    await page.waitForFunction(() => window.jaclab.lesson()?.title?.includes("Bold"), null, { timeout: 15000 }).catch(() => {});
    await settle(page, 800);
    const seen = await page.evaluate(() => ({
      imgs: document.querySelectorAll("#jaclab_a11y img, #jaclab_a11y script, #jaclab_a11y b").length,
      text: document.querySelector("#jaclab_a11y")?.textContent ?? "",
      pwned: window.__pwned ?? null,
    }));
    check(seen.imgs === 0 && seen.pwned === null && seen.text.includes("<img src=x onerror=window.__pwned=2>"),
      `${mode}: a lesson's markup stays text in the mirror (no element made, no script ran)`);
  });

  // Embedded in a course page: Tab leaves the app at its end.
  const context = await browser.newContext({ viewport: { width: 1100, height: 800 } });
  const page = await context.newPage();
  await page.setContent(`<!doctype html><button id="before">before</button>
    <iframe id="app" src="${base}#lesson=note&step=3&embed=1" width="1000" height="640" title="Jacobian Lab lesson"></iframe>
    <button id="after">after the app</button>`, { waitUntil: "domcontentloaded" });
  const frame = await (await page.waitForSelector("#app")).contentFrame();
  await ready(frame);
  const embedded = await axe(frame);
  check(embedded.length === 0, `${mode}: axe-core, an embedded lesson: no WCAG 2.2 A/AA violation${embedded.length ? `: ${embedded.join("; ")}` : ""}`);
  await page.focus("#before");
  let left = false;
  for (let i = 0; i < 120 && !left; i += 1) {
    await page.keyboard.press("Tab");
    left = await page.evaluate(() => document.activeElement?.id === "after");
  }
  check(left, `${mode}: inside an <iframe>, Tab goes through the app and leaves it at its end`);
  await context.close();
}

await onEachBackend({
  launch: (options) => chromium.launch({ ...options, args: [...options.args, "--force-renderer-accessibility"] }),
}, run, stop);

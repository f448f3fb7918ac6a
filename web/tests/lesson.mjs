// Browser tests of lessons, on both backends: #lesson=note&step=K for several K (the step's
// robot, pose and kind in state(), lesson() answering), answer() right and wrong, set({lesson,
// step}) and set({step}), &embed=1 inside a course page's <iframe> (only the lesson and the
// view), the lesson as a tab on a phone and embedded in a narrow frame, a teacher's lesson
// fetched by URL from the served site, and a malformed lesson file giving a readable error
// while the app keeps running.
import fs from "node:fs";
import path from "node:path";
import { chromium } from "playwright-core";
import { check, dist, onEachBackend, pageWithErrors, serveDist } from "./harness.mjs";

// A malformed lesson beside the example one (step 2 gives the SCARA three joint values).
fs.mkdirSync(path.join(dist, "lessons"), { recursive: true });
fs.writeFileSync(path.join(dist, "lessons", "broken.json"), JSON.stringify({
  version: 1, title: "Broken", steps: [
    { title: "a", text: "fine", robot: "scara" },
    { title: "b", text: "three values for four joints", q: [0, 1, 2] },
  ],
}));

const { base, stop } = await serveDist();
const ready = (target) => target.waitForFunction(() => document.body?.dataset.status === "ready", null, { timeout: 60000 });

/** Runs `body` on a fresh page of `browser` at `url` once it is ready, collecting console errors. */
async function at(browser, url, body, viewport = { width: 1400, height: 900 }) {
  const { context, page, errors } = await pageWithErrors(browser, viewport);
  try {
    await page.goto(url);
    await ready(page);
    await body(page, errors);
  } finally {
    await context.close();
  }
}

async function run(browser, mode) {
  // The note at several steps: each step's state is what lesson() and state() say.
  for (const k of [1, 5, 12]) {
    await at(browser, `${base}#lesson=note&step=${k}`, async (page, errors) => {
      const lesson = await page.evaluate(() => window.jaclab.lesson());
      const state = await page.evaluate(() => window.jaclab.state());
      check(lesson?.name === "note" && lesson.step === k && lesson.steps >= 20 && typeof lesson.step_title === "string",
        `${mode}: #lesson=note&step=${k} opens step ${k} of ${lesson?.steps} ("${lesson?.step_title}")`);
      check(state.lesson === "note" && state.step === k && Array.isArray(state.jacobian) && state.error === null,
        `${mode}: step ${k} shows ${state.robot} (${state.kind}) without an error`);
      check(errors.length === 0, `${mode}: step ${k}: no console errors${errors.length ? `: ${errors.join(" | ")}` : ""}`);
    });
  }

  // Questions: find one that is computed and answer it right, then wrong.
  await at(browser, `${base}#lesson=note`, async (page) => {
    const steps = (await page.evaluate(() => window.jaclab.lesson())).steps;
    let asked = null;
    for (let k = 1; k <= steps && !asked; k += 1) {
      await page.evaluate((step) => window.jaclab.set({ step }), k);
      const lesson = await page.evaluate(() => window.jaclab.lesson());
      if (lesson.question?.kind === "numeric") asked = lesson;
    }
    check(asked !== null && asked.question.answered === false && asked.question.correct === null,
      `${mode}: step ${asked?.step} asks a numeric question, not yet answered: "${asked?.question.prompt}"`);
    const probe = await page.evaluate(() => window.jaclab.answer(-12345));
    const key = Number(/the answer is (−?-?[0-9.e+-]+|∞)/.exec(probe.explanation)?.[1]?.replace("−", "-"));
    check(probe.correct === false && typeof probe.explanation === "string",
      `${mode}: answer(-12345) is wrong: "${probe.explanation}"`);
    const right = await page.evaluate((value) => window.jaclab.answer(value), key);
    check(right.correct === true, `${mode}: answer(${key}) is right: "${right.explanation}"`);
    const after = await page.evaluate(() => window.jaclab.lesson());
    check(after.question.answered === true && after.question.correct === true, `${mode}: lesson() says answered and correct`);
    let refused = null;
    try { await page.evaluate(() => window.jaclab.answer({ nonsense: true })); } catch (e) { refused = `${e}`; }
    check(refused !== null, `${mode}: a nonsense answer is refused: ${refused?.slice(0, 80)}`);
    // set({lesson, step}) moves; a step past the end is refused and nothing moves.
    await page.evaluate(() => window.jaclab.set({ lesson: "note", step: 2 }));
    check((await page.evaluate(() => window.jaclab.lesson())).step === 2, `${mode}: set({lesson: "note", step: 2}) moves to step 2`);
    let tooFar = null;
    try { await page.evaluate((n) => window.jaclab.set({ step: n + 1 }), steps); } catch (e) { tooFar = `${e}`; }
    check(tooFar?.includes("no step") && (await page.evaluate(() => window.jaclab.lesson())).step === 2,
      `${mode}: set({step: ${steps + 1}}) is refused and the step stays: ${tooFar}`);
  });

  // Embedded in a course page.
  const context = await browser.newContext({ viewport: { width: 1000, height: 700 } });
  try {
    const page = await context.newPage();
    await page.setContent(`<!doctype html><h1 style="font:16px sans-serif">Week 3: Jacobians</h1>
      <iframe id="lab" src="${base}#lesson=note&step=2&embed=1" width="900" height="560" style="border:0"></iframe>`);
    const frame = await (await page.waitForSelector("#lab")).contentFrame();
    await ready(frame);
    await frame.waitForTimeout(300);
    const layout = await frame.evaluate(() => window.jaclab.layout());
    const shown = Object.entries(layout.panels).filter(([, r]) => r !== null).map(([n]) => n);
    check(shown.length === 1 && shown[0] === "lesson" && layout.view[2] > 300,
      `${mode}: &embed=1 in an iframe shows the lesson and the view only (panels: ${shown.join(", ")}; view ${Math.round(layout.view[2])} wide)`);
    check((await frame.evaluate(() => window.jaclab.lesson())).embed === true, `${mode}: lesson().embed is true`);
  } finally {
    await context.close();
  }

  // On a phone: the lesson is a tab of its own (first), and embedded in a narrow iframe the
  // view sits above the lesson.
  await at(browser, `${base}#lesson=note&step=4`, async (page) => {
    const layout = await page.evaluate(() => window.jaclab.layout());
    const shown = Object.entries(layout.panels).filter(([, r]) => r !== null).map(([n]) => n);
    const tabs = Object.keys(layout.tabs);
    check(layout.class === "narrow" && tabs[0] === "lesson" && tabs.length === 6 && shown.join() === "lesson"
      && Object.values(layout.tabs).every(([, , w, h]) => w >= 32 && h >= 32),
      `${mode}: on a phone the lesson opens as the first of six tabs (${tabs.join(", ")}), and only it is shown`);
  }, { width: 390, height: 844 });
  await at(browser, `${base}#lesson=note&step=4&embed=1`, async (page) => {
    const layout = await page.evaluate(() => window.jaclab.layout());
    const [, vy, vw, vh] = layout.view;
    const [, ly] = layout.panels.lesson;
    check(vw >= 399 && vh >= 0.4 * 600 && ly >= vy + vh - 1,
      `${mode}: embedded 400 px wide, the view is on top (${Math.round(vw)}×${Math.round(vh)}) and the lesson below it (y ${Math.round(ly)})`);
  }, { width: 400, height: 600 });

  // A teacher's own lesson by URL, and a malformed one.
  await at(browser, `${base}#lesson=lessons/scara-columns.json&step=2`, async (page) => {
    const lesson = await page.evaluate(() => window.jaclab.lesson());
    const state = await page.evaluate(() => window.jaclab.state());
    check(lesson?.name === "lessons/scara-columns.json" && lesson.step === 2 && state.robot === "scara" && state.build_step === 2,
      `${mode}: #lesson=lessons/scara-columns.json is fetched from the site and opens at step 2 (${lesson?.title})`);
  });
  await at(browser, `${base}#lesson=lessons/broken.json`, async (page) => {
    const state = await page.evaluate(() => window.jaclab.state());
    check(state.error?.includes("step 2, field 'q'") && state.lesson === null && state.robot === "puma560",
      `${mode}: a malformed lesson says which step and field ("${state.error}"), the app keeps its robot`);
    await page.evaluate(() => window.jaclab.set({ q: [0, 0.5, -0.3, 0.2, 0.4, 0.1] }));
    check((await page.evaluate(() => window.jaclab.state())).q[1] === 0.5, `${mode}: the app still runs after the bad lesson`);
  });
  await at(browser, `${base}#lesson=lessons/missing.json`, async (page) => {
    const state = await page.evaluate(() => window.jaclab.state());
    check(state.error?.includes("404") && state.lesson === null, `${mode}: a missing lesson names its HTTP status: "${state.error}"`);
  });
}

await onEachBackend(chromium, run, stop);

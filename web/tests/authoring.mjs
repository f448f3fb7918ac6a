// Browser test of lessons written by lecturers (issue 33 §1, §2), on both backends:
// - a lesson on the course's own robot by link (web/lessons/our-arm.json, its URDF in
//   robots/ beside it), embedded in a course page on another origin: the robot is fetched
//   relative to the lesson (not the page), its meshes follow, and the answers reach the page;
// - the lesson editor by its controls (the accessibility mirror, as a keyboard or screen-reader
//   user reaches them): the view recorded as a step, no axe-core WCAG 2.2 A/AA violation with
//   the editor open, the lesson downloaded as JSON that reads back in set({lesson});
// - a `#lessondata=` link round-trips: the lesson it holds opens in a fresh page at its step.
import { mkdtempSync, readFileSync, rmSync, writeFileSync } from "node:fs";
import { tmpdir } from "node:os";
import path from "node:path";
import { chromium } from "playwright-core";
import { axe, check, onEachBackend, serveDir, serveDist } from "./harness.mjs";

const { base, stop } = await serveDist();

const pages = mkdtempSync(path.join(tmpdir(), "jaclab-authoring-"));
writeFileSync(path.join(pages, "page.html"), "");
const courseServer = await serveDir(pages);
const lessonUrl = `${base}lessons/our-arm.json`;
writeFileSync(path.join(pages, "page.html"), `<!doctype html><html lang="en"><title>Course</title>
<script>window.events = []; addEventListener("message", (e) => events.push(e.data));</script>
<iframe id="app" src="${base}#lesson=lessons/our-arm.json&embed=1&host=${courseServer.origin}" width="1000" height="700" title="Jacobian Lab lesson"></iframe></html>`);

const ready = (target) => target.waitForFunction(() => document.body?.dataset.status === "ready", null, { timeout: 90000 });
const until = (target, test, arg) => target.waitForFunction(test, arg, { timeout: 30000 }).catch(() => {});
/** Clicks the mirror element named `name` (what a keyboard or screen-reader user reaches). */
const press = async (page, name) => {
  await until(page, (n) => [...document.querySelectorAll("#jaclab_a11y [aria-label]")].some((e) => e.getAttribute("aria-label") === n), name);
  return page.evaluate((n) => {
    const e = [...document.querySelectorAll("#jaclab_a11y [aria-label]")].find((x) => x.getAttribute("aria-label") === n);
    e?.click();
    return Boolean(e);
  }, name);
};

async function run(browser, mode) {
  const context = await browser.newContext({ viewport: { width: 1400, height: 900 }, acceptDownloads: true });

  // 1. The course's own arm, by link, from a course page elsewhere.
  const coursePage = await context.newPage();
  await coursePage.goto(`${courseServer.origin}/page.html`, { waitUntil: "commit" });
  const frame = await (await coursePage.waitForSelector("#app")).contentFrame();
  await ready(frame);
  await until(frame, () => window.jaclab.state().loading === 0);
  const shown = await frame.evaluate(() => ({ state: window.jaclab.state(), lesson: window.jaclab.lesson() }));
  const urdf = `${base}robots/jaclab_sample_description/urdf/one_arm.urdf`;
  check(shown.state.robot === `url:${urdf}` && shown.state.q.length === 6 && shown.lesson.steps === 3 && shown.state.tip === "tool0",
    `${mode}: the lesson's robot by link is fetched beside the lesson, not the course page (${shown.state.robot})`);
  check(shown.state.missing_meshes.length === 0 && !shown.state.error,
    `${mode}: its meshes arrive from the package folder the lesson names (${shown.state.missing_meshes.length} missing)`);
  const sigma = shown.state.singular_values[shown.state.singular_values.length - 1];
  const verdict = await frame.evaluate((x) => window.jaclab.answer(Number(x.toPrecision(3))), sigma);
  check(verdict.correct, `${mode}: σ_min to 3 significant figures (${sigma.toPrecision(3)}) is right`);
  await until(coursePage, () => window.events.some((e) => e.type === "jaclab:answer"));
  const answer = await coursePage.evaluate(() => window.events.find((e) => e.type === "jaclab:answer"));
  check(answer?.correct === true && answer.lesson === lessonUrl && answer.statement?.object?.id === `${lessonUrl}#step=1`,
    `${mode}: the answer reaches the course page (${answer?.statement?.object?.id})`);
  await frame.evaluate(() => window.jaclab.set({ step: 2 }));
  await until(frame, () => window.jaclab.state().q[4] === 0);
  const pattern = await frame.evaluate(() => window.jaclab.answer([2, 3, 4, 6]));
  check(pattern.correct, `${mode}: step 2's joints question checks the detected pattern (${pattern.explanation})`);
  await coursePage.close();

  // 2. The editor, by its controls: record the view, download the JSON.
  const page = await context.newPage();
  await page.goto(`${base}#robot=planar2r&q=0.3,1.1`, { waitUntil: "commit" });
  await ready(page);
  check(await press(page, "write a lesson…"), `${mode}: the editor opens from its button`);
  await press(page, "add this view as a step");
  await until(page, () => [...document.querySelectorAll("#jaclab_a11y [aria-label]")].some((e) => e.getAttribute("aria-label") === "1. Step 1"));
  const violations = await axe(page);
  check(violations.length === 0, `${mode}: axe-core, the lesson editor open with a step: no WCAG 2.2 A/AA violation${violations.length ? `: ${violations.join("; ")}` : ""}`);
  const downloaded = page.waitForEvent("download", { timeout: 20000 }).catch(() => null);
  await press(page, "download lesson JSON");
  const file = await downloaded;
  const where = file && await file.path();
  const text = where ? readFileSync(where, "utf8") : "";
  let json = null;
  try { json = JSON.parse(text); } catch { /* checked below */ }
  check(file?.suggestedFilename() === "A_new_lesson.json" && json?.version === 1 && json.steps?.length === 1
    && json.steps[0].robot === "planar2r" && JSON.stringify(json.steps[0].q) === "[0.3,1.1]",
    `${mode}: the recorded step downloads as lesson JSON (${file?.suggestedFilename()}, q ${JSON.stringify(json?.steps?.[0]?.q)})`);

  // 3. The downloaded lesson through set({lesson}), then its #lessondata= link in a fresh page.
  if (json) {
    json.steps.push({ title: "A second step", text: "**bold** stays text: <b>not markup</b>", q: [0.5, 0.2],
      question: { kind: "numeric", prompt: "How many joints?", compute: "dof" } });
  }
  await page.evaluate((lesson) => window.jaclab.set({ lesson, step: 2 }), json);
  await until(page, () => window.jaclab.lesson()?.step === 2 && location.hash.includes("lessondata="));
  const link = await page.evaluate(() => location.href);
  const set = await page.evaluate(() => window.jaclab.lesson());
  check(set?.steps === 2 && set.step === 2 && /lessondata=[A-Za-z0-9_-]+/.test(link) && link.length < 8000 + base.length + 200,
    `${mode}: set({lesson}) opens a lesson object, and the page's link holds it (${link.length} characters)`);
  const fresh = await context.newPage();
  await fresh.goto(link, { waitUntil: "commit" });
  await ready(fresh);
  const again = await fresh.evaluate(() => ({ lesson: window.jaclab.lesson(), q: window.jaclab.state().q }));
  check(again.lesson?.title === "A new lesson" && again.lesson.step === 2 && again.lesson.steps === 2 && JSON.stringify(again.q) === "[0.5,0.2]",
    `${mode}: the #lessondata= link opens the same lesson at its step in a fresh page (step ${again.lesson?.step}, q ${JSON.stringify(again.q)})`);
  const marked = await fresh.evaluate(() => document.querySelectorAll("#jaclab_a11y b, body > b").length);
  check(marked === 0, `${mode}: a lesson's text from a link stays text (no element made)`);
  await context.close();
}

await onEachBackend(chromium, run, () => {
  stop();
  courseServer.stop();
  rmSync(pages, { recursive: true, force: true });
});

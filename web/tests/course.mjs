// Browser test of a lesson embedded in a course page (issue 33 §3), on both backends: a course
// page on another origin (a second local server: Chromium's private-network rules keep a page
// that is not local from framing a local app) embeds the app with `&host=` that origin and
// records its postMessage events through a three-step lesson
// with a right and a wrong answer (jaclab:ready, jaclab:step, jaclab:answer with an xAPI
// statement, jaclab:completed); the page's jaclab:goto moves the lesson, a bad one is answered
// by jaclab:error; a page on an origin the link does not allow is told nothing and its commands
// are ignored; the progress survives a reload of the course page.
import { mkdtempSync, rmSync, writeFileSync } from "node:fs";
import { tmpdir } from "node:os";
import path from "node:path";
import { chromium } from "playwright-core";
import { check, onEachBackend, serveDir, serveDist } from "./harness.mjs";

const { base, stop } = await serveDist();
const lesson = "lessons/scara-columns.json";

// The course page, served from two more origins: the one the link allows, and another.
const pages = mkdtempSync(path.join(tmpdir(), "jaclab-course-"));
writeFileSync(path.join(pages, "page.html"), "");
const allowedServer = await serveDir(pages);
let otherServer = await serveDir(pages);
while (otherServer.origin === allowedServer.origin) { otherServer.stop(); otherServer = await serveDir(pages); }
const allowed = allowedServer.origin;
const elsewhere = otherServer.origin;
const app = `${base}#lesson=${lesson}&embed=1&host=${allowed}`;
writeFileSync(path.join(pages, "page.html"), `<!doctype html><html lang="en"><title>Course</title>
<script>window.events = []; addEventListener("message", (e) => events.push({ origin: e.origin, data: e.data }));</script>
<iframe id="app" src="${app}" width="1000" height="700" title="Jacobian Lab lesson"></iframe></html>`);

/** The course page at `origin` with the app in its iframe, ready. */
async function course(context, origin) {
  const page = await context.newPage();
  await page.goto(`${origin}/page.html`, { waitUntil: "commit" });
  const frame = await (await page.waitForSelector("#app")).contentFrame();
  await frame.waitForFunction(() => document.body?.dataset.status === "ready", null, { timeout: 90000 });
  return { page, frame };
}

const events = (page) => page.evaluate(() => window.events.map((e) => ({ origin: e.origin, ...e.data })));
const post = (page, message) => page.evaluate((m) => document.querySelector("#app").contentWindow.postMessage(m, "*"), message);
const until = (target, test, arg) => target.waitForFunction(test, arg, { timeout: 20000 }).catch(() => {});

async function run(browser, mode) {
  const context = await browser.newContext({ viewport: { width: 1100, height: 800 } });
  const { page, frame } = await course(context, allowed);
  await until(page, () => window.events.some((e) => e.data.type === "jaclab:ready"));
  let seen = await events(page);
  const ready = seen.find((e) => e.type === "jaclab:ready");
  check(ready?.origin === new URL(base).origin && ready.version === 1 && ready.lesson === `${base}${lesson}`
    && ready.step === 1 && ready.steps === 3,
    `${mode}: jaclab:ready reaches the course page from the app's origin (${JSON.stringify(ready)})`);

  // The course page moves the lesson; the student answers step 2 right and step 3 wrong.
  await post(page, { type: "jaclab:goto", step: 2 });
  await until(frame, () => window.jaclab.lesson().step === 2);
  const entry = await frame.evaluate(() => window.jaclab.state().jacobian[0][1]);
  await frame.evaluate((x) => window.jaclab.answer(x), entry);
  await frame.evaluate(() => window.jaclab.set({ step: 3 }));
  await frame.evaluate(() => window.jaclab.answer([1]));
  await post(page, { type: "jaclab:goto", step: 9 });
  await until(page, () => window.events.some((e) => e.data.type === "jaclab:completed") && window.events.some((e) => e.data.type === "jaclab:error"));
  seen = await events(page);
  const types = seen.map((e) => e.type);
  const answers = seen.filter((e) => e.type === "jaclab:answer");
  check(JSON.stringify(types.filter((t) => t !== "jaclab:error")) === JSON.stringify(["jaclab:ready", "jaclab:step", "jaclab:answer", "jaclab:step", "jaclab:answer", "jaclab:completed"]),
    `${mode}: the walk's events in order: ${types.join(", ")}`);
  check(answers.length === 2 && answers[0].correct === true && answers[0].question === "numeric" && answers[1].correct === false
    && answers[1].value === "[1]" && answers[0].statement?.verb?.id === "http://adlnet.gov/expapi/verbs/answered"
    && answers[0].statement?.object?.id === `${base}${lesson}#step=2` && answers[0].statement?.result?.success === true,
    `${mode}: each answer says its step, kind, value and verdict, with an xAPI statement (${JSON.stringify(answers[1].statement?.result)})`);
  const done = seen.find((e) => e.type === "jaclab:completed");
  check(done?.right === 1 && done.asked === 2 && done.statement?.result?.score?.scaled === 0.5 && done.statement?.verb?.id === "http://adlnet.gov/expapi/verbs/completed",
    `${mode}: jaclab:completed once every step is seen: ${done?.right} of ${done?.asked} right`);
  const refused = seen.find((e) => e.type === "jaclab:error");
  check(/no step 9/.test(refused?.message ?? "") && (await frame.evaluate(() => window.jaclab.lesson().step)) === 3,
    `${mode}: a bad jaclab:goto is refused and said (${refused?.message})`);
  check(seen.every((e) => !JSON.stringify(e).match(/userAgent|cookie|Mozilla/)), `${mode}: the events carry no personal data`);

  // A page on an origin the link does not allow: told nothing, obeyed in nothing.
  const other = await course(context, elsewhere);
  await other.page.waitForTimeout(1500);
  const before = await other.frame.evaluate(() => ({ step: window.jaclab.lesson().step, q: window.jaclab.state().q }));
  await post(other.page, { type: "jaclab:goto", step: before.step === 1 ? 2 : 1 });
  await post(other.page, { type: "jaclab:set", set: { q: [0, 0, 0, 0] } });
  await other.page.waitForTimeout(1500);
  const stolen = await events(other.page);
  const after = await other.frame.evaluate(() => ({ step: window.jaclab.lesson().step, q: window.jaclab.state().q }));
  check(stolen.length === 0 && after.step === before.step && JSON.stringify(after.q) === JSON.stringify(before.q),
    `${mode}: a page on another origin gets no event (${stolen.length}) and its jaclab:goto and jaclab:set are ignored (step ${after.step})`);
  await other.page.close();

  // Progress survives a reload of the course page: the link has no step, the student resumes.
  await page.reload({ waitUntil: "commit" });
  const again = await (await page.waitForSelector("#app")).contentFrame();
  await again.waitForFunction(() => document.body?.dataset.status === "ready", null, { timeout: 90000 });
  const progress = await again.evaluate(() => ({ step: window.jaclab.lesson().step, course: window.jaclab.state().course }));
  check(progress.step === 3 && JSON.stringify(progress.course.progress.seen) === "[1,2,3]" && progress.course.progress.answers["2"]?.correct === true,
    `${mode}: after a reload the lesson resumes at step ${progress.step} with steps ${JSON.stringify(progress.course.progress.seen)} seen and the answers kept`);
  await context.close();
}

await onEachBackend(chromium, run, () => {
  stop();
  allowedServer.stop();
  otherServer.stop();
  rmSync(pages, { recursive: true, force: true });
});

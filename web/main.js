// The page's script (a module file, not inline: index.html's Content-Security-Policy allows no
// inline script). Chooses the bundle (WebGPU, else WebGL2), starts it, and sets up
// window.jaclab, the page's public contract.
document.getElementById("jaclab_reload").addEventListener("click", () => location.reload());
// The first failure's message stays: the app's own (a panic, a lost GPU) comes before the
// browser's echo of it ("RuntimeError: unreachable").
const fail = (message) => {
  if (document.body.dataset.status === "error") return;
  document.body.dataset.status = "error";
  document.getElementById("jaclab_error_text").textContent = message;
  document.getElementById("jaclab_error").hidden = false;
};
window.addEventListener("error", (e) => fail(`Jacobian Lab: ${e.message}`));
window.addEventListener("unhandledrejection", (e) => fail(`Jacobian Lab: ${e.reason}`));
// The bundle with a progress line in #jaclab_loading (bytes so far of Content-Length), the
// bytes passed on as they come so the browser still compiles while they stream in.
const loading = document.getElementById("jaclab_loading");
const withProgress = async (url, signal) => {
  const response = await fetch(url, { credentials: "same-origin", signal });
  if (!response.ok || !response.body) return response;
  // A compressed transfer's Content-Length counts compressed bytes: then only the bytes show.
  const encoded = (response.headers.get("Content-Encoding") ?? "identity") !== "identity";
  const total = encoded ? 0 : Number(response.headers.get("Content-Length")) || 0;
  const mb = (n) => (n / 1e6).toFixed(1);
  const reader = response.body.getReader();
  let received = 0;
  const stream = new ReadableStream({
    async pull(controller) {
      const { done, value } = await reader.read();
      if (done) {
        loading.textContent = "Starting Jacobian Lab…";
        controller.close();
        return;
      }
      received += value.byteLength;
      loading.textContent = total && received <= total
        ? `Loading Jacobian Lab… ${mb(received)} of ${mb(total)} MB (${Math.floor((100 * received) / total)} %)`
        : `Loading Jacobian Lab… ${mb(received)} MB`;
      controller.enqueue(value);
    },
    cancel: (reason) => reader.cancel(reason),
  });
  // (Compiled as wasm whatever type the server gave it.)
  return new Response(stream, { status: response.status, headers: { "Content-Type": "application/wasm" } });
};
// Two bundles of the same app (web/build.sh): jaclab.js draws through wgpu on the browser's
// WebGPU, jaclab_webgl.js through WebGL2 itself (egui by glow, the view by render::webgl).
// The WebGL2 one is loaded where WebGL2 draws on the CPU (no adapter is then asked for), where
// WebGPU gives no adapter (the test eframe's start-up made when one bundle held both backends),
// where WebGPU's adapter draws on the CPU and WebGL2 is there (below), or on ?backend=webgl2;
// ?backend=webgpu takes the WebGPU one wherever an adapter comes, and ?backend=auto (or none)
// lets the page choose. Where the browser has WebGPU at all, its bundle is fetched and compiled
// while the adapter is asked for (the first request can take half a second while the browser
// starts its GPU process), and dropped if none comes or it is not chosen. The wasm is compiled
// while it streams in.
const fetchBundle = (name) => {
  const abort = new AbortController();
  const compiled = WebAssembly.compileStreaming(withProgress(new URL(`./${name}_bg.wasm`, import.meta.url), abort.signal));
  const module = import(`./${name}.js`);
  // A dropped bundle is no failure (the chosen one's are awaited below, and reported).
  compiled.catch(() => {});
  module.catch(() => {});
  return { compiled, module, abort };
};
const asked = new URLSearchParams(location.search).get("backend")?.toLowerCase() ?? null;
// The names of a software rasteriser (those of src/app/render_quality.rs, names_software_renderer).
const softwareNames = /swiftshader|llvmpipe|lavapipe|softpipe|software|basic render driver/i;
// WebGL2's renderer, from a throwaway context given back at once: its unmasked name, "" where
// the browser hides it, null where WebGL2 cannot be had.
const webgl2Renderer = () => {
  try {
    const gl = document.createElement("canvas").getContext("webgl2");
    if (!gl) return null;
    const info = gl.getExtension("WEBGL_debug_renderer_info");
    const renderer = info ? `${gl.getParameter(info.UNMASKED_RENDERER_WEBGL) ?? ""}` : "";
    gl.getExtension("WEBGL_lose_context")?.loseContext();
    return renderer;
  } catch { return null; }
};
const early = asked !== "webgl2" && navigator.gpu ? fetchBundle("jaclab") : null;
// Where WebGL2 itself draws on the CPU (SwiftShader, llvmpipe: no GPU, or a blocklisted one),
// WebGPU's adapter would too, and the WebGL2 bundle is taken (below) without asking for one:
// the request waits until the browser's GPU process has started its software Vulkan (0.5-0.6 s
// when the link starts the browser here), and the WebGPU bundle compiled meanwhile takes one of
// the machine's cores from the WebGL2 one (web/tests/startup.mjs, benches/README.md). Unless
// the address asks for WebGPU.
// (Read once: also where the adapter turns out software, below, as whether WebGL2 is there.)
const renderer = early !== null && asked !== "webgpu" ? webgl2Renderer() : null;
const softwareWebgl2 = softwareNames.test(renderer ?? "");
const adapter = early === null || softwareWebgl2 ? null : await (async () => {
  // (An adapter request that hangs counts as none after 3 s.)
  const timeout = new Promise((resolve) => setTimeout(() => resolve(null), 3000));
  try { return await Promise.race([navigator.gpu.requestAdapter(), timeout]); } catch { return null; }
})();
// A WebGPU adapter that draws on the CPU: the browser's fallback adapter (SwiftShader in
// Chromium, where a GPU is missing or blocklisted), or one that names a software rasteriser.
const softwareAdapter = adapter !== null && (adapter.info?.isFallbackAdapter === true ||
  softwareNames.test(`${adapter.info?.vendor} ${adapter.info?.architecture} ${adapter.info?.device} ${adapter.info?.description}`));
// There the WebGL2 bundle is taken unless the address asks for WebGPU: measured on SwiftShader
// (web/tests/smooth.mjs, benches/README.md) a slider drag's frames come every 72-83 ms through
// the WebGPU bundle and every 50-67 ms through the WebGL2 one in the same browser, and where
// WebGPU is blocklisted the browser's WebGL2 may still run on the GPU. (Only if a WebGL2
// context can be had at all.)
const webgpu = Boolean(adapter) && !(softwareAdapter && asked !== "webgpu" && renderer !== null);
if (softwareWebgl2) performance.mark("jaclab:webgl2-draws-in-software");
if (adapter && !webgpu) performance.mark("jaclab:webgl2-for-software-webgpu");
if (!webgpu) early?.abort.abort();
const chosen = webgpu ? early : fetchBundle("jaclab_webgl");
performance.mark("jaclab:bundle-chosen");
// The app owns a touch gesture that starts on it (a slider drag, orbiting the view): eframe
// listens for touchmove and touchend on the document and cancels them there, but Chrome treats
// a document's touch listeners that do not say otherwise as passive, ignores the cancel and
// logs "Unable to preventDefault inside passive event listener". Touch listeners on the
// document that do not say are registered with passive: false (the page never scrolls: its body does not overflow).
{
  const add = Document.prototype.addEventListener;
  Document.prototype.addEventListener = function (type, listener, options) {
    const touch = type === "touchstart" || type === "touchmove" || type === "touchend" || type === "touchcancel";
    if (touch && (options === undefined || options === null || typeof options === "boolean")) {
      return add.call(this, type, listener, { capture: options === true, passive: false });
    }
    if (touch && typeof options === "object" && !("passive" in options)) {
      return add.call(this, type, listener, { ...options, passive: false });
    }
    return add.call(this, type, listener, options);
  };
}
// egui-wgpu's fragment shader chooses at run time, by a uniform, between the GPU's texture
// filtering and a manual four-tap one (RendererOptions::predictable_texture_filtering, for
// kittest's snapshots; eframe's web painter leaves it off). A renderer on the CPU (SwiftShader,
// llvmpipe) runs both sides of such a branch for every pixel, masked: egui's pixels cost three
// times what the side taken costs (a full-screen quad 150 ms against 50 ms a frame here). The
// page compiles that module with the branch fixed to the side the web painter takes: the same
// picture, the same pixels. The mark jaclab:egui-shader-specialised tells the tests it happened;
// a later egui whose shader reads differently is left as it is (and web/tests/e2e.mjs fails).
// One frame in flight where the browser draws on the CPU. The app's next frame (eframe asks
// for it by requestAnimationFrame as a frame ends) waits until the GPU process has done the
// work it is given (`drawing`, a promise; a frame waits at most a second for it, and then no
// later frame waits for it), then for the next animation frame. The picture and the app are the same; only when frames start changes. The page's
// other requestAnimationFrame callbacks are paced the same way (the page has no others; a
// test's measurement takes the browser's own function before this script runs).
let drawing = null;
const gpuWork = (promise) => {
  // (Work announced while other work is pending adds to it: the frame waits for both.)
  const all = drawing === null ? promise : Promise.all([drawing, promise]);
  drawing = all;
  all.then(() => { if (drawing === all) drawing = null; });
};
const request = window.requestAnimationFrame.bind(window);
// Whether an animation frame's callback is running (for work that must start after its commit).
let inFrame = false;
const framed = (callback) => (time) => {
  inFrame = true;
  try { callback(time); } finally { inFrame = false; }
};
const paceFrames = () => {
  const cancel = window.cancelAnimationFrame.bind(window);
  // Our id → the browser's (undefined while waiting for the GPU); ids count down from -1 so
  // they never meet the browser's own.
  const waiting = new Map();
  let next = -1;
  window.requestAnimationFrame = (callback) => {
    if (drawing === null) return request(framed(callback));
    const id = next;
    next -= 1;
    waiting.set(id, undefined);
    // (Never more than a second: a device lost or a browser that never answers does not stop
    // the app's frames, and the recovery's new device is not kept waiting on the old one.)
    const awaited = drawing;
    Promise.race([awaited, new Promise((resolve) => setTimeout(resolve, 1000))]).then(() => {
      if (drawing === awaited) drawing = null;
      if (!waiting.has(id)) return;
      waiting.set(id, request(framed((time) => { waiting.delete(id); callback(time); })));
    });
    return id;
  };
  window.cancelAnimationFrame = (id) => {
    if (id >= 0) return cancel(id);
    const browsers = waiting.get(id);
    waiting.delete(id);
    if (browsers !== undefined) cancel(browsers);
  };
};
// WebGPU on a software adapter (SwiftShader's fallback adapter, asked for by ?backend=webgpu or
// where WebGL2 is missing): the browser lets the page submit two or three
// frames ahead of what the GPU process has drawn (submitted work done 110-210 ms after the
// submit during a drag, frames 50-65 ms apart), so every input waited behind the frames
// already queued before its own could be drawn. Each frame waits for the last submit's
// GPUQueue.onSubmittedWorkDone. On a GPU, where a frame's work is done well within a display
// frame, nothing is changed.
if (webgpu && softwareAdapter) {
  const submit = GPUQueue.prototype.submit;
  GPUQueue.prototype.submit = function (buffers) {
    const result = submit.call(this, buffers);
    gpuWork(this.onSubmittedWorkDone().catch(() => {}));
    return result;
  };
  paceFrames();
  performance.mark("jaclab:frames-paced");
}
// WebGL2 on a software renderer: the app draws a changed full picture between frames, into a
// target of its own (src/app/view_webgl_between.rs), and takes its loading steps there too (an
// upload unpacked, mesh files read: src/app/loading.rs); it announces each with the window's
// jaclab-gpu-work event: {work, start}, the promise of that work (sent, then its fence passed)
// and the function that begins it. It begins in a task after the commit of the animation frame
// that asked for it (when an input event's handler asked, after the next frame's), so that no
// frame's task waits for the GPU process when Chromium copies the canvas back to the CPU (a task
// of 100-200 ms otherwise); the app's next frame waits for the work. On a GPU the app sends no
// such event.
if (!webgpu) {
  window.addEventListener("jaclab-gpu-work", (event) => {
    const { work, start } = event.detail ?? {};
    if (!(work instanceof Promise) || typeof start !== "function") return;
    event.preventDefault();
    gpuWork(work.catch(() => {}));
    if (inFrame) setTimeout(start, 0);
    else request(() => setTimeout(start, 0));
  });
  paceFrames();
}
if (typeof GPUDevice !== "undefined") {
  const create = GPUDevice.prototype.createShaderModule;
  const branch = "if r_locals.predictable_texture_filtering == 0 {";
  GPUDevice.prototype.createShaderModule = function (descriptor) {
    const code = descriptor?.code;
    if (typeof code === "string" && code.includes(branch) && code.includes("fn fs_main_gamma_framebuffer")) {
      performance.mark("jaclab:egui-shader-specialised");
      return create.call(this, { ...descriptor, code: code.replace(branch, "if true {") });
    }
    return create.call(this, descriptor);
  };
}
try {
  const { default: init, jaclab_state, jaclab_layout, jaclab_set, jaclab_lesson, jaclab_answer, jaclab_open_files, jaclab_open_lesson, jaclab_export, jaclab_download, jaclab_report, jaclab_test_panic, jaclab_benchmark } =
    await chosen.module;
  await init({ module_or_path: await chosen.compiled });
  performance.mark("jaclab:wasm-started");
  // Hands [{path, file}] to the app as one upload named `name`. Only files that can matter
  // to a robot are read (the rule of robots::files::is_robot_file, hidden folders skipped), and the size limit is
  // checked before anything is read.
  const LIMIT = 256 * 1024 * 1024;
  const isRobotFile = (p) => {
    const parts = p.split("/");
    const name = parts[parts.length - 1].toLowerCase();
    return !parts.some((part) => part.startsWith(".")) &&
      [".urdf", ".stl", ".dae", ".obj", ".mtl", ".zip", ".xacro", ".json", ".urdf.xml"].some((e) => name.endsWith(e));
  };
  const open = async (name, all) => {
    const entries = all.filter((e) => isRobotFile(e.path));
    if (!entries.length) throw new Error(`${name}: no .urdf, mesh, robot .json or .zip file among ${all.length} files`);
    const total = entries.reduce((n, e) => n + e.file.size, 0);
    if (total > LIMIT) throw new Error(`${name}: the robot files add up to ${total} bytes, more than ${LIMIT}`);
    const data = new Uint8Array(total);
    const lengths = [];
    let at = 0;
    for (const e of entries) {
      const bytes = new Uint8Array(await e.file.arrayBuffer());
      data.set(bytes, at);
      at += bytes.byteLength;
      lengths.push([e.path, bytes.byteLength]);
    }
    jaclab_open_files(name, JSON.stringify(lengths), data);
  };
  // Errors reach the app's error line, never the page-wide error box: the app keeps running.
  // (A string is the app's own refusal, which it already shows.)
  const report = (e) => {
    if (typeof e === "string") return;
    try { jaclab_report(`could not open the files: ${e?.message ?? e}`); } catch { console.warn(`${e}`); }
  };
  const fromList = (list) => Array.from(list, (file) => ({ path: file.webkitRelativePath || file.name, file }));
  // A folder is named by its top folder; loose files by their URDF.
  const uploadName = (entries) => {
    if (entries.length === 1) return entries[0].path;
    if (entries[0].path.includes("/")) return entries[0].path.split("/")[0];
    return (entries.find((e) => e.path.toLowerCase().endsWith(".urdf")) ?? entries[0]).path;
  };
  const openList = (entries) => entries.length ? open(uploadName(entries), entries) : Promise.resolve();
  for (const id of ["jaclab_files", "jaclab_folder"]) {
    const input = document.getElementById(id);
    input.addEventListener("change", () => {
      const entries = fromList(input.files);
      input.value = "";
      openList(entries).catch(report);
    });
  }
  const lessonInput = document.getElementById("jaclab_lesson_file");
  lessonInput.addEventListener("change", () => {
    const file = lessonInput.files[0];
    lessonInput.value = "";
    if (!file) return;
    if (file.size > 4 * 1024 * 1024) { report(new Error(`${file.name} is larger than a lesson may be (4 MiB)`)); return; }
    file.text().then((text) => jaclab_open_lesson(file.name, text)).catch(report);
  });
  // Drops, folders included (walked with the entries API), reach the app here rather than
  // through egui, which sees single files only.
  const walk = async (entry, out, depth) => {
    if (entry.isFile) {
      if (isRobotFile(entry.name)) {
        out.push({ path: entry.fullPath.replace(/^\//, ""), file: await new Promise((ok, no) => entry.file(ok, no)) });
      }
    } else if (entry.isDirectory && depth < 8 && !entry.name.startsWith(".")) {
      const reader = entry.createReader();
      for (;;) {
        const batch = await new Promise((ok, no) => reader.readEntries(ok, no));
        if (!batch.length) break;
        for (const child of batch) await walk(child, out, depth + 1);
      }
    }
  };
  const dropHint = document.getElementById("jaclab_drop");
  const carriesFiles = (e) => Array.from(e.dataTransfer?.types ?? []).includes("Files");
  window.addEventListener("dragover", (e) => {
    if (!carriesFiles(e)) return;
    e.preventDefault(); e.stopPropagation(); dropHint.hidden = false;
  }, true);
  window.addEventListener("dragleave", (e) => { if (!e.relatedTarget) dropHint.hidden = true; }, true);
  window.addEventListener("drop", (e) => {
    if (!carriesFiles(e)) return;
    e.preventDefault(); e.stopPropagation(); dropHint.hidden = true;
    // Everything is taken from the event now: it is emptied once the handler awaits.
    const items = Array.from(e.dataTransfer.items, (item) => ({ entry: item.webkitGetAsEntry?.(), file: item.getAsFile() }));
    (async () => {
      const entries = [];
      for (const { entry, file } of items) {
        if (entry) await walk(entry, entries, 0);
        else if (file) entries.push({ path: file.name, file });
      }
      if (!entries.length) throw new Error("nothing that looks like a robot was dropped");
      await open(uploadName(entries), entries);
    })().catch(report);
  }, true);
  // Public contract for embedding pages and tests: state() (robot, q, kind, rows, jacobian,
  // …, urdf, urdfs, base, tip, tips), set({lesson, step, robot, urdf, base, tip, q, kind,
  // build_step, row_order}), layout() ({width, height, class, view, panels} in CSS pixels,
  // plus tabs and drawer), lesson() ({name, title, step, steps, step_title, question} or
  // null) and answer(value) ({correct, explanation}).
  window.jaclab = {
    state: () => JSON.parse(jaclab_state()),
    layout: () => JSON.parse(jaclab_layout()),
    benchmark: () => JSON.parse(jaclab_benchmark()),
    set: (update) => jaclab_set(JSON.stringify(update)),
    lesson: () => JSON.parse(jaclab_lesson()),
    answer: (value) => JSON.parse(jaclab_answer(JSON.stringify(value))),
    // Extensions: open a robot from File objects (a .urdf with its meshes, or a .zip); the
    // text of an export ("json", "csv", "latex", "analysis"); a download as the buttons
    // give it ("png" or one of those).
    open: (files) => openList(fromList(files ?? [])),
    export: (what) => jaclab_export(what),
    download: (what) => jaclab_download(what),
  };
  // Test only, on a page opened with ?jaclab-test: a deliberate panic in a call ("call")
  // or in the next frame ("frame"), for web/tests/abuse.mjs.
  if (new URLSearchParams(location.search).has("jaclab-test")) {
    window.jaclabTest = { panic: (where) => jaclab_test_panic(where) };
  }
} catch (e) {
  fail(`Jacobian Lab could not start: ${e}`);
}

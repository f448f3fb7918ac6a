#!/usr/bin/env bash
# Builds the static web app into web/dist/ (index.html with main.js and style.css, jaclab.js and jaclab_bg.wasm for WebGPU,
# jaclab_webgl.js and jaclab_webgl_bg.wasm for the WebGL2 fallback, and the
# sample description robots/jaclab_sample_description/, the example lesson lessons/; relative paths, deployable as-is to any
# static host). Installs the wasm target and the wasm-bindgen CLI
# matching Cargo.lock when they are missing.
set -euo pipefail
cd "$(dirname "$0")/.."

if ! rustup target list --installed | grep -q '^wasm32-unknown-unknown$'; then
  rustup target add wasm32-unknown-unknown
fi
version=$(grep -A1 '^name = "wasm-bindgen"$' Cargo.lock | sed -n 's/^version = "\(.*\)"$/\1/p')
if ! wasm-bindgen --version 2>/dev/null | grep -q " ${version}$"; then
  echo "== installing wasm-bindgen-cli ${version} (a few minutes, once)"
  cargo install wasm-bindgen-cli --version "${version}"
fi

if [ ! -x web/node_modules/.bin/wasm-opt ]; then
  npm ci --prefix web --no-audit --no-fund
fi

# Two bundles of the same app: jaclab.js + jaclab_bg.wasm draw through wgpu on the browser's
# WebGPU, jaclab_webgl.js + jaclab_webgl_bg.wasm (`--no-default-features --features webgl`)
# through WebGL2 itself (egui by glow, the view by src/render/webgl.rs; wgpu's own GL path would
# bring wgpu-core and naga, 0.65 MB gzipped) for browsers where WebGPU has no adapter or only a
# software one. main.js asks for an adapter and loads one of them.
rm -rf web/dist
mkdir -p web/dist
cargo build --locked --lib --profile web --target wasm32-unknown-unknown
wasm-bindgen --target web --no-typescript --out-dir web/dist \
  target/wasm32-unknown-unknown/web/jaclab.wasm
cargo build --locked --lib --profile web --target wasm32-unknown-unknown --no-default-features --features webgl
wasm-bindgen --target web --no-typescript --out-dir web/dist --out-name jaclab_webgl \
  target/wasm32-unknown-unknown/web/jaclab.wasm
# Size: binaryen's optimiser (npm binaryen@132; Debian's older binaryen breaks the externref table).
# It takes minutes (both bundles at once); JACLAB_WASM_OPT=0 skips it for quick local rebuilds (a
# larger bundle).
# `-imcbs 4096`: binaryen inlines no function into another where the result passes 4 kB (its
# default is 400 kB, and every function with one caller goes in). Unbounded, it made 44–54 kB
# functions of egui's text layout and shaping (2.4 kB and 0.7 kB before), which the browser's
# optimising compiler took 150–270 ms each to tier up during the first frame, on the cores the
# page and the GPU process need (340–370 ms of CPU in all during a cold start, 120–140 ms now);
# the page's part of the start is 70–140 ms shorter, the bundle 6 kB smaller (benches/README.md).
if [ "${JACLAB_WASM_OPT:-1}" != "0" ]; then
  pids=()
  for wasm in web/dist/jaclab_bg.wasm web/dist/jaclab_webgl_bg.wasm; do
    web/node_modules/.bin/wasm-opt -Oz -imcbs 4096 --enable-bulk-memory --enable-nontrapping-float-to-int \
      --enable-reference-types --enable-sign-ext --enable-mutable-globals --enable-simd \
      "$wasm" -o "$wasm" &
    pids+=($!)
  done
  for pid in "${pids[@]}"; do wait "$pid"; done
fi
cp web/index.html web/main.js web/style.css web/dist/
# A sample description beside the app, so that robots by link (#urdf=robots/…) work out of the box.
cp -r web/robots web/dist/robots
# An example lesson of a teacher's own, beside the app (#lesson=lessons/scara-columns.json).
rm -rf web/dist/lessons
cp -r web/lessons web/dist/lessons
ls -l web/dist
gz() { gzip -9 -c "$1" | wc -c; }
page=$(( $(gz web/dist/index.html) + $(gz web/dist/main.js) + $(gz web/dist/style.css) ))
webgpu_wasm=$(gz web/dist/jaclab_bg.wasm)
webgl_wasm=$(gz web/dist/jaclab_webgl_bg.wasm)
webgpu=$(( page + $(gz web/dist/jaclab.js) + webgpu_wasm ))
webgl=$(( page + $(gz web/dist/jaclab_webgl.js) + webgl_wasm ))
echo "gzipped wasm: ${webgpu_wasm} bytes (WebGPU), ${webgl_wasm} bytes (WebGL2)"
echo "gzipped bundle (index.html, main.js, style.css, the JavaScript, the wasm): ${webgpu} bytes (WebGPU), ${webgl} bytes (WebGL2)"
# JACLAB_BUNDLE_BUDGET=BYTES (CI: issue 13's 2 000 000) fails the build when either bundle is
# larger; not checked for a JACLAB_WASM_OPT=0 build, which skipped the size optimisation.
if [ -n "${JACLAB_BUNDLE_BUDGET:-}" ] && [ "${JACLAB_WASM_OPT:-1}" != "0" ]; then
  for bundle in "WebGPU ${webgpu}" "WebGL2 ${webgl}"; do
    set -- $bundle
    if [ "$2" -gt "$JACLAB_BUNDLE_BUDGET" ]; then
      echo "FAIL the $1 bundle is $2 bytes gzipped, over the budget of ${JACLAB_BUNDLE_BUDGET} (issue 13, benches/README.md)"
      exit 1
    fi
  done
fi

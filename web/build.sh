#!/usr/bin/env bash
# Builds the static web app into web/dist/ (index.html, jaclab.js, jaclab_bg.wasm, and the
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

cargo build --locked --lib --profile web --target wasm32-unknown-unknown
rm -rf web/dist
mkdir -p web/dist
wasm-bindgen --target web --no-typescript --out-dir web/dist \
  target/wasm32-unknown-unknown/web/jaclab.wasm
# Size: binaryen's optimiser (npm binaryen@132; Debian's older binaryen breaks the externref table).
# It takes minutes; JACLAB_WASM_OPT=0 skips it for quick local rebuilds (a larger bundle).
if [ "${JACLAB_WASM_OPT:-1}" != "0" ]; then
  web/node_modules/.bin/wasm-opt -Oz --enable-bulk-memory --enable-nontrapping-float-to-int \
    --enable-reference-types --enable-sign-ext --enable-mutable-globals --enable-simd \
    web/dist/jaclab_bg.wasm -o web/dist/jaclab_bg.wasm
fi
cp web/index.html web/dist/index.html
# A sample description beside the app, so that robots by link (#urdf=robots/…) work out of the box.
cp -r web/robots web/dist/robots
# An example lesson of a teacher's own, beside the app (#lesson=lessons/scara-columns.json).
rm -rf web/dist/lessons
cp -r web/lessons web/dist/lessons
ls -l web/dist
echo "gzipped wasm: $(gzip -9 -c web/dist/jaclab_bg.wasm | wc -c) bytes"

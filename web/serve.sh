#!/usr/bin/env bash
# Builds the web app and serves it on http://127.0.0.1:8080 (a secure context, so WebGPU works
# where the browser offers it; otherwise the same page falls back to WebGL2).
set -euo pipefail
cd "$(dirname "$0")/.."
bash web/build.sh
echo "Jacobian Lab: http://127.0.0.1:8080/"
exec python3 -m http.server 8080 --bind 127.0.0.1 --directory web/dist

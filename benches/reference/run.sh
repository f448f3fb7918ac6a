#!/usr/bin/env bash
# Reference benchmark: Pinocchio (C++) Jacobians and Eigen SVDs on jaclab's UR5 and Panda.
#
#   bash benches/reference/run.sh            # baseline x86-64 (-O3, no -march=native)
#   bash benches/reference/run.sh --native   # also a -march=native build, labelled /march-native
#
# Idempotent: creates the venv if missing, installs the pinned wheels if they are not there,
# compiles only when reference.cpp or the flags change (binaries are cached under $BUILD_DIR,
# keyed by a hash), then runs. Nothing is written inside the repository.
#
# Environment: JACLAB_REF_VENV (default /tmp/pinvenv), JACLAB_REF_BUILD (default
# /tmp/jaclab-reference), JACLAB_BIN (a jaclab binary for the sanity check; default: the
# repository's target/release/jaclab, else target/debug/jaclab; skipped if none).
set -euo pipefail

HERE="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
REPO="$(cd "$HERE/../.." && pwd)"
VENV="${JACLAB_REF_VENV:-/tmp/pinvenv}"
BUILD_DIR="${JACLAB_REF_BUILD:-/tmp/jaclab-reference}"

# Pinned versions (PyPI, cmeel wheels). `pin` brings libpinocchio (headers + .so), Boost and
# the rest; Eigen's headers come from cmeel-eigen (only a build extra of the wheels).
PIN_VERSION=4.1.0
CMEEL_EIGEN_VERSION=3.4.1

NATIVE=0
for arg in "$@"; do
    case "$arg" in
        --native) NATIVE=1 ;;
        *) echo "usage: $0 [--native]" >&2; exit 2 ;;
    esac
done

log() { echo "# $*"; }

# --- compiler -------------------------------------------------------------------------------
if ! command -v g++ >/dev/null 2>&1; then
    if [ "$(id -u)" = 0 ] && command -v apt-get >/dev/null 2>&1; then
        log "g++ missing: apt-get install -y g++"
        apt-get install -y g++ >/dev/null
    else
        echo "g++ not found (Debian: apt-get install -y g++)" >&2
        exit 1
    fi
fi

# --- venv with the pinned wheels ------------------------------------------------------------
if [ ! -x "$VENV/bin/python" ]; then
    log "creating venv $VENV"
    python3 -m venv "$VENV"
fi
installed() { "$VENV/bin/python" -m pip show "$1" 2>/dev/null | sed -n 's/^Version: //p'; }
if [ "$(installed pin)" != "$PIN_VERSION" ] || [ "$(installed cmeel-eigen)" != "$CMEEL_EIGEN_VERSION" ]; then
    log "pip install pin==$PIN_VERSION cmeel-eigen==$CMEEL_EIGEN_VERSION into $VENV"
    "$VENV/bin/python" -m pip install -q "pin==$PIN_VERSION" "cmeel-eigen==$CMEEL_EIGEN_VERSION"
fi
SITE="$("$VENV/bin/python" -c 'import sysconfig; print(sysconfig.get_paths()["purelib"])')"
PREFIX="$SITE/cmeel.prefix"
for f in "$PREFIX/include/pinocchio/algorithm/jacobian.hpp" "$PREFIX/include/eigen3/Eigen/SVD" \
    "$PREFIX/lib/libpinocchio_default.so"; do
    [ -e "$f" ] || { echo "missing after install: $f" >&2; exit 1; }
done

EIGEN_VERSION="$(sed -n 's/^#define EIGEN_\(WORLD\|MAJOR\|MINOR\)_VERSION \([0-9]*\)/\2/p' \
    "$PREFIX/include/eigen3/Eigen/src/Core/util/Macros.h" | paste -sd.)"
GXX_VERSION="$(g++ -dumpfullversion)"
log "pin $PIN_VERSION (libpinocchio $(installed libpinocchio)), Eigen $EIGEN_VERSION (cmeel-eigen $CMEEL_EIGEN_VERSION), g++ $GXX_VERSION, $(uname -m), $(nproc) cores"
log "cpu: $(sed -n 's/^model name[[:space:]]*: //p' /proc/cpuinfo | head -1)"

# --- build (cached) -------------------------------------------------------------------------
mkdir -p "$BUILD_DIR"
# Pinocchio's exported compile definitions (lib/cmake/pinocchio/pinocchioTargets.cmake).
COMMON=(-std=c++17 -O3 -DNDEBUG
    -DBOOST_MPL_LIMIT_LIST_SIZE=30 -DBOOST_MPL_LIMIT_VECTOR_SIZE=30
    -DBOOST_MPL_CFG_NO_PREPROCESSED_HEADERS -DBOOST_FUSION_INVOKE_MAX_ARITY=12
    -I"$PREFIX/include" -I"$PREFIX/include/eigen3")
LIB=(-DPINOCCHIO_ENABLE_TEMPLATE_INSTANTIATION -L"$PREFIX/lib" -lpinocchio_default -Wl,-rpath,"$PREFIX/lib")

# build NAME FLAGS... : compiles reference.cpp to $BUILD_DIR/NAME-<hash> unless it exists;
# prints the binary's path. One g++ at a time (a header-only Pinocchio TU takes ~2 min here).
build() {
    local name="$1"; shift
    local key
    key="$( { cat "$HERE/reference.cpp"; printf '%s\n' "$@" "$GXX_VERSION" "$PREFIX"; } | sha256sum | cut -c1-16)"
    local bin="$BUILD_DIR/$name-$key"
    if [ ! -x "$bin" ]; then
        echo "# compiling $name (first run or reference.cpp changed; 1.5-2.5 min)..." >&2
        local t0=$SECONDS
        nice g++ "$HERE/reference.cpp" -o "$bin.tmp" "$@"
        mv "$bin.tmp" "$bin"
        echo "# compiled $name in $((SECONDS - t0)) s" >&2
    fi
    echo "$bin"
}

# Baseline x86-64 (SSE2), header-only: every algorithm compiled here with -O3.
HDR="$(build hdr "${COMMON[@]}" -march=x86-64 -mtune=generic)"
# Baseline, calling the wheel's prebuilt libpinocchio_default.so.
LIBBIN="$(build lib "${COMMON[@]}" -march=x86-64 -mtune=generic "${LIB[@]}")"
if [ "$NATIVE" = 1 ]; then
    NAT="$(build native "${COMMON[@]}" -march=native '-DREF_LABEL_SUFFIX="/march-native"')"
fi

# --- sanity check against jaclab ------------------------------------------------------------
"$HDR" --sanity "$BUILD_DIR/sanity.json"
JACLAB_BIN="${JACLAB_BIN:-}"
if [ -z "$JACLAB_BIN" ]; then
    for b in "$REPO/target/release/jaclab" "$REPO/target/debug/jaclab"; do
        if [ -x "$b" ]; then JACLAB_BIN="$b"; break; fi
    done
fi
if [ -n "$JACLAB_BIN" ]; then
    log "sanity check against $JACLAB_BIN"
    "$VENV/bin/python" "$HERE/compare.py" "$BUILD_DIR/sanity.json" "$JACLAB_BIN" ||
        log "WARNING: Pinocchio and jaclab disagree (see above)"
else
    log "no jaclab binary found (set JACLAB_BIN): sanity comparison skipped; $BUILD_DIR/sanity.json written"
fi

# --- measurements ---------------------------------------------------------------------------
log "load average: $(cut -d' ' -f1-3 /proc/loadavg) (the figures are only meaningful on a quiet machine)"
"$HDR"
"$LIBBIN" --pinocchio-only
if [ "$NATIVE" = 1 ]; then
    "$NAT"
fi

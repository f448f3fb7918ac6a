#!/usr/bin/env bash
# Installs the real robot descriptions the tests use: example-robot-data 6.0.0 from PyPI (ROS
# description packages with URDFs and meshes: Universal Robots, Franka, Kinova, Baxter, iCub,
# Romeo, …), unpacked into target/robot-descriptions/robots/. Every URDF is kept (the parse
# sweep of tests/real_robots.rs); meshes only for the packages the tests open with them. Also
# writes target/robot-descriptions/ur_description.zip for the browser tests. Run by .ci/test
# before the tests; safe to run again (it checks what is there).
set -euo pipefail
cd "$(dirname "$0")/.."

version=6.0.0
sha256=424092a8093411ac2cd4ccc0572382bfc6b5eb4833aa984ef5e671dd67cd0a6e
dest=target/robot-descriptions
stamp="$dest/.example-robot-data-$version"
if [ -f "$stamp" ]; then exit 0; fi

mkdir -p "$dest/wheel"
wheel="$dest/wheel/example_robot_data-$version-0-py3-none-any.whl"
if [ ! -f "$wheel" ] || ! echo "$sha256  $wheel" | sha256sum -c --quiet -; then
  echo "== downloading example-robot-data $version (131 MB, from PyPI)"
  python3 -m pip download --quiet --no-deps --only-binary=:all: "example-robot-data==$version" -d "$dest/wheel"
fi
echo "$sha256  $wheel" | sha256sum -c --quiet -

python3 - "$wheel" "$dest" <<'PY'
import os, sys, zipfile
wheel, dest = sys.argv[1], sys.argv[2]
prefix = "cmeel.prefix/share/example-robot-data/robots/"
with_meshes = ("ur_description/", "panda_description/")
with zipfile.ZipFile(wheel) as z:
    for info in z.infolist():
        if not info.filename.startswith(prefix) or info.is_dir():
            continue
        rel = info.filename[len(prefix):]
        if rel.endswith(".urdf") or rel.startswith(with_meshes):
            target = os.path.join(dest, "robots", rel)
            os.makedirs(os.path.dirname(target), exist_ok=True)
            with z.open(info) as src, open(target, "wb") as out:
                out.write(src.read())
# The UR package as a zip, the way a user downloads one.
root = os.path.join(dest, "robots")
with zipfile.ZipFile(os.path.join(dest, "ur_description.zip"), "w", zipfile.ZIP_DEFLATED) as z:
    for folder, _, files in os.walk(os.path.join(root, "ur_description")):
        for name in sorted(files):
            path = os.path.join(folder, name)
            z.write(path, os.path.relpath(path, root))
PY
touch "$stamp"
echo "== robot descriptions in $dest/robots ($(find "$dest/robots" -name '*.urdf' | wc -l) URDFs)"

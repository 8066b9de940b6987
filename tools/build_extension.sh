#!/usr/bin/env bash
# build_extension.sh PYTHON  ->  dist/quaternion_flight-<version>.zip, built and then
# validated by Blender's own extension tool. With BLENDER set, the real binary's
# `blender --command extension build/validate` is used; otherwise the same tool, which
# ships inside the bpy wheel and runs without bpy (blender-api-notes.md section 7).
set -euo pipefail
py=$1
root=$(cd "$(dirname "$0")/.." && pwd)
mkdir -p "$root/dist"
version=$(sed -n 's/^version = "\(.*\)"/\1/p' "$root/blender_manifest.toml")
zip="$root/dist/quaternion_flight-$version.zip"
rm -f "$zip"
if [ -n "${BLENDER:-}" ]; then
  "$BLENDER" --factory-startup --command extension build --source-dir "$root" --output-dir "$root/dist"
  "$BLENDER" --factory-startup --command extension validate "$zip"
else
  cli=$("$py" - <<'PY'
import glob, os, sysconfig
hits = glob.glob(os.path.join(sysconfig.get_paths()["purelib"], "bpy", "*", "scripts",
                              "addons_core", "bl_pkg", "cli", "blender_ext.py"))
print(hits[0] if hits else "")
PY
)
  [ -n "$cli" ] || { echo "blender_ext.py not found in the bpy wheel of $py" >&2; exit 1; }
  "$py" "$cli" build --source-dir "$root" --output-dir "$root/dist"
  "$py" "$cli" validate "$zip"
fi
echo "$zip"

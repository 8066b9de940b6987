#!/usr/bin/env bash
# run_blender_binary_tests.sh /path/to/blender  Runs tests/blender inside a real Blender
# in background mode, with an isolated user directory and pytest/hypothesis installed
# for Blender's bundled Python 3.11 under .venvs/blender-binary-site.
set -u
blender=$1
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"
site=".venvs/blender-binary-site"
if [ ! -f "$site/.ready" ]; then
  rm -rf "$site"
  "${PYTHON:-python3.11}" -m pip install -q --disable-pip-version-check --target "$site" \
      -r requirements/blender.txt || exit 1
  touch "$site/.ready"
fi
user=$(mktemp -d -t qflight_bl_user_XXXX)
echo "=== Blender binary $blender ==="
BLENDER_USER_RESOURCES="$user" PYTHONPATH="$root/$site${PYTHONPATH:+:$PYTHONPATH}" \
  timeout --kill-after=10 "${QFLIGHT_TEST_TIMEOUT:-900}" \
  "$blender" -b --factory-startup --python-exit-code 1 --python tests/blender/run_in_blender.py -- \
  ${PYTEST_OPTS:--q} tests/blender
rc=$?
rm -rf "$user"
[ $rc -eq 0 ] && echo "Blender binary: passed" || echo "Blender binary: FAILED (rc $rc)"
exit $rc

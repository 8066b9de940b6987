#!/usr/bin/env bash
# run_blender_tests.sh VERSION...  Runs tests/blender once per Blender version, each in
# its own bpy-wheel venv and process (a process holds one bpy). Every version runs even
# when an earlier one fails; the script fails if any did. A hard timeout guards against
# the 4.5 exit hang (blender-api-notes.md section 8): conftest.py exits with the true
# pytest result before interpreter shutdown, so the timeout firing is itself a failure.
set -u
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"
status=0
summary=()
for v in "$@"; do
  py=".venvs/bpy-$v/bin/python"
  echo "=== Blender $v (bpy wheel) ==="
  timeout --kill-after=10 "${QFLIGHT_TEST_TIMEOUT:-900}" "$py" -m pytest ${PYTEST_OPTS:--q} tests/blender
  rc=$?
  case $rc in
    0) summary+=("Blender $v: passed") ;;
    124|137) summary+=("Blender $v: TIMED OUT (rc $rc)"); status=1 ;;
    *) summary+=("Blender $v: FAILED (rc $rc)"); status=1 ;;
  esac
done
echo "=== Blender test summary ==="
printf '%s\n' "${summary[@]}"
exit $status

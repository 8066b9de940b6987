#!/usr/bin/env bash
# make_venv.sh DIR REQUIREMENTS [EXTRA_PIP_ARGS...]
# Creates a pinned virtual environment. DIR/.ready is written only when every install
# succeeded, so an interrupted first run is retried from scratch instead of leaving a
# half-installed venv that looks done.
set -euo pipefail
dir=$1; req=$2; shift 2
py=${PYTHON:-python3.11}
command -v "$py" >/dev/null || py=python3
"$py" -c 'import sys; assert sys.version_info[:2] == (3, 11), "Python 3.11 is required (bpy wheels need it), found " + sys.version' 
rm -rf "$dir" "$dir.partial"
echo "Creating $dir (first run only; the bpy wheels are large, this takes a few minutes)" >&2
log=$(mktemp)
install() { "$dir/bin/python" -m pip install -q --disable-pip-version-check "$@" >>"$log" 2>&1; }
# venv scripts hard-code their own path, so the venv is built in place and only the
# .ready stamp (which the Makefile depends on) marks it complete.
if ! { "$py" -m venv "$dir" && install --upgrade pip==24.3.1 && install -r "$req" "$@"; }; then
  cat "$log" >&2
  echo "Creating $dir failed; the next make retries from scratch" >&2
  rm -f "$log"
  exit 1
fi
rm -f "$log"
touch "$dir/.ready"
echo "ready: $dir" >&2

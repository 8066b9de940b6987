#!/usr/bin/env bash
# make_venv.sh DIR REQUIREMENTS [EXTRA_PIP_ARGS...]
# Creates a pinned virtual environment atomically: it is built under DIR.partial and
# renamed to DIR only when every install succeeded, so an interrupted first run is
# retried from scratch instead of leaving a half-installed venv that looks done.
set -euo pipefail
dir=$1; req=$2; shift 2
py=${PYTHON:-python3.11}
command -v "$py" >/dev/null || py=python3
"$py" -c 'import sys; assert sys.version_info[:2] == (3, 11), "Python 3.11 is required (bpy wheels need it), found " + sys.version' 
rm -rf "$dir.partial"
echo "Creating $dir (first run only; the bpy wheels are large, this takes a few minutes)" >&2
"$py" -m venv "$dir.partial"
"$dir.partial/bin/python" -m pip install -q --disable-pip-version-check --upgrade pip==24.3.1 >&2
"$dir.partial/bin/python" -m pip install -q --disable-pip-version-check -r "$req" "$@" >&2
rm -rf "$dir"
mv "$dir.partial" "$dir"
# venv scripts hard-code their own path; the interpreter link is what the Makefile calls.
"$dir/bin/python" -c 'import sys; print("ready:", sys.prefix)' >&2

#!/usr/bin/env bash
# Installs the shared libraries the bpy wheels need, only where they are missing
# (../shared/blender-api-notes.md section 1): X11 client libraries to import bpy at
# all, and Mesa EGL for Workbench/EEVEE renders (without an EGL vendor the process
# aborts on the first GPU render with no Python exception), and Chromium, in which the
# tests open the HTML report headless.
set -euo pipefail
pkgs=(libx11-6 libxrender1 libxfixes3 libxi6 libxkbcommon0 libsm6 libxext6 libgl1
      libxxf86vm1 libgomp1 libegl1 libegl-mesa0 libgl1-mesa-dri chromium)
command -v dpkg-query >/dev/null || { echo "no dpkg: install the X11/EGL libraries listed in $0 yourself" >&2; exit 0; }
missing=()
for p in "${pkgs[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
[ ${#missing[@]} -eq 0 ] && exit 0
echo "Installing system libraries for bpy: ${missing[*]}" >&2
sudo=""; [ "$(id -u)" -ne 0 ] && sudo="sudo"
export DEBIAN_FRONTEND=noninteractive
$sudo apt-get update -qq >&2
$sudo apt-get install -y -qq --no-install-recommends "${missing[@]}" >&2

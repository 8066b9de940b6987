#!/usr/bin/env bash
# Install the pinned glTF test runtime (three.js, gltf-validator) into tools/gltf_runtime/node_modules.
set -euo pipefail
cd "$(dirname "$0")"
if ! command -v node >/dev/null || ! command -v npm >/dev/null; then
    echo "node/npm not found: the three.js and glTF Validator tests will skip (install Node.js to run them)"
    exit 0
fi
if [ -f node_modules/.ready ] && [ node_modules/.ready -nt package-lock.json ]; then
    exit 0
fi
npm ci --no-audit --no-fund --loglevel=error
touch node_modules/.ready

#!/usr/bin/env bash
# Installs the Khronos glTF-Validator (npm package gltf-validator, pinned) into the git-ignored
# build-tools/node/ of the checkout, where tests/tools/gltf_validate.mjs looks for it.
# Needs node and npm (Debian: nodejs npm, listed in scripts/install-deps.sh).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
version="2.0.0-dev.3.10"
prefix="$root/build-tools/node"
if [[ -f "$prefix/node_modules/gltf-validator/package.json" ]] &&
   grep -q "\"version\": \"$version\"" "$prefix/node_modules/gltf-validator/package.json"; then
  exit 0
fi
if ! command -v npm >/dev/null; then
  echo "shadowkit: npm is missing (apt-get install nodejs npm)" >&2
  exit 1
fi
mkdir -p "$prefix"
timeout 600 npm install --prefix "$prefix" --no-audit --no-fund --loglevel=error "gltf-validator@$version"

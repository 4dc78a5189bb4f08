#!/usr/bin/env bash
# Installs the npm packages check_mcap.mjs needs into DIR (a folder the test owns, e.g.
# build/tests/mcap/mcap-npm). Versions are pinned so CI checks against a known reader.
# Usage: install_npm_deps.sh DIR
set -euo pipefail
dir=${1:?usage: install_npm_deps.sh DIR}
packages=(
  @mcap/core@2.2.2
  @mcap/support@1.1.0
  @foxglove/omgidl-parser@1.1.0
  @foxglove/omgidl-serialization@1.0.3
  @foxglove/crc@0.0.3
)
mkdir -p "$dir"
cd "$dir"
stamp=".installed-$(printf '%s\n' "${packages[@]}" | sha1sum | cut -c1-12)"
if [[ -f "$stamp" && -d node_modules/@mcap/core ]]; then
  exit 0
fi
[[ -f package.json ]] || echo '{ "name": "vigor-mcap-check", "private": true }' > package.json
npm install --no-audit --no-fund --loglevel=error --save-exact "${packages[@]}"
rm -f .installed-*
touch "$stamp"

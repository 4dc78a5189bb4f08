#!/usr/bin/env bash
# The demo command of the README: installs what is missing, builds, runs the simulated cell.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$root/deploy/install-deps.sh"
"$root/deploy/build.sh"
fastdds shm clean >/dev/null 2>&1 || true
exec "$root/build/bin/vigor" launch "$root/deploy/demo.yaml" "$@"

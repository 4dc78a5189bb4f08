#!/usr/bin/env bash
# Configures and builds VIGOR-DDS into build/ (Release). Usage: deploy/build.sh [cmake args...]
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
jobs="${VIGOR_JOBS:-2}"
cmake -S "$root" -B "$root/build" -DCMAKE_BUILD_TYPE=Release "$@"
cmake --build "$root/build" -j"$jobs"

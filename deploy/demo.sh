#!/usr/bin/env bash
# The demo command of the README: installs what is missing, builds, then runs the simulated
# eye-in-hand cell (every process on this machine) through the paper's experiment: teach by
# showing, move away, arm, servo home; prints the final error; exit 0 on convergence.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$root/deploy/install-deps.sh"
"$root/deploy/build.sh"
fastdds shm clean >/dev/null 2>&1 || true
export VIGOR_RUN_DIR="${VIGOR_RUN_DIR:-$root/build/run/demo-$(date +%Y%m%d-%H%M%S)}"
mkdir -p "$VIGOR_RUN_DIR"
echo "demo: run folder $VIGOR_RUN_DIR"
exec "$root/build/bin/vigor" launch "$root/deploy/cell-eye-in-hand.yaml" \
  "$root/deploy/demo-eye-in-hand.yaml" "$@"

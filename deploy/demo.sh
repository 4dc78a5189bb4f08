#!/usr/bin/env bash
# The demo command of the README: installs what is missing, builds, then runs the simulated
# eye-in-hand cell (every process on this machine) through the paper's experiment: teach by
# showing, move away, arm, servo home; prints the final error; exit 0 on convergence.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"

usage() {
  cat <<'EOF'
Usage: deploy/demo.sh [--verbose] [vigor launch options...]

Installs what is missing, builds, then runs the simulated eye-in-hand cell through the paper's
experiment (teach by showing, move away, arm, servo home) and prints the final error. Exit 0 when
the servo converged within tolerance.

By default it prints the steps as they happen and the result; the build's log, each process's
log and the recording (demo.mcap) go to the run folder, whose path it prints first
($VIGOR_RUN_DIR, default build/run/demo-<date>-<time>).

  --verbose   print the build and every process's output here too
  --help      this text
EOF
}

verbose=0
launch_args=()
for arg in "$@"; do
  case "$arg" in
    --verbose | -v) verbose=1 ;;
    --help | -h) usage; exit 0 ;;
    *) launch_args+=("$arg") ;;
  esac
done

export VIGOR_RUN_DIR="${VIGOR_RUN_DIR:-$root/build/run/demo-$(date +%Y%m%d-%H%M%S)}"
mkdir -p "$VIGOR_RUN_DIR"
echo "demo: run folder $VIGOR_RUN_DIR"

# A step's output goes to the run folder; shown here only with --verbose or when it fails.
quietly() {
  local name="$1"
  shift
  if [ "$verbose" = 1 ]; then
    "$@"
  elif ! "$@" >"$VIGOR_RUN_DIR/$name.log" 2>&1; then
    tail -n 40 "$VIGOR_RUN_DIR/$name.log" >&2
    echo "demo: $name failed; its whole log: $VIGOR_RUN_DIR/$name.log" >&2
    exit 1
  fi
}
quietly install-deps "$root/deploy/install-deps.sh"
quietly build "$root/deploy/build.sh"
[ "$verbose" = 1 ] || echo "demo: built (log: $VIGOR_RUN_DIR/build.log)"

fastdds shm clean >/dev/null 2>&1 || true
summary=(--summary --show eye_in_hand_demo)
[ "$verbose" = 1 ] && summary=()
exec "$root/build/bin/vigor" launch --log-dir "$VIGOR_RUN_DIR" "${summary[@]}" \
  "$root/deploy/cell-eye-in-hand.yaml" "$root/deploy/demo-eye-in-hand.yaml" "${launch_args[@]}"

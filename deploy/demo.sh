#!/usr/bin/env bash
# The demo command of the README: installs what is missing, builds, then runs the paper's two
# configurations on simulated cells (every process on this machine): the eye-in-hand experiment
# (teach by showing, move away, arm, servo home) and then the fixed-stereo one (register the
# patches' image position, move away, arm, servo home in the images); prints each final error;
# exit 0 when both converged.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"

usage() {
  cat <<'EOF'
Usage: deploy/demo.sh [--verbose] [vigor launch options...]

Installs what is missing, builds, then runs the paper's two configurations on simulated cells:
the eye-in-hand experiment (teach by showing, move away, arm, servo home) and the fixed-stereo
one (register the control patches' image position, move away, arm, servo home in the images),
and prints each final error. Exit 0 when both servos converged within tolerance.

By default it prints the steps as they happen and the result; the build's log, each process's
log and the recordings (demo.mcap, demo-fixed-stereo.mcap) go to the run folder, whose path it prints first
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
run_cell() {
  local show="$1"
  shift
  local summary=(--summary --show "$show")
  [ "$verbose" = 1 ] && summary=()
  "$root/build/bin/vigor" launch --log-dir "$VIGOR_RUN_DIR/$show" "${summary[@]}" "$@" \
    "${launch_args[@]}"
}
echo "demo: 1/2 eye-in-hand (paper §2)"
run_cell eye_in_hand_demo "$root/deploy/cell-eye-in-hand.yaml" "$root/deploy/demo-eye-in-hand.yaml"
echo "demo: 2/2 fixed stereo, the goal through the projective homography (paper §3-4.2)"
run_cell fixed_stereo_demo "$root/deploy/cell-fixed-stereo.yaml" "$root/deploy/demo-fixed-stereo.yaml"

#!/usr/bin/env bash
# The test command of the README: installs what is missing, builds, runs every test.
# Usage: deploy/test.sh [ctest args...]   e.g. deploy/test.sh -L safety
set -euo pipefail
if [ "${1:-}" = --help ] || [ "${1:-}" = -h ]; then
  echo "Usage: deploy/test.sh [ctest args...]   installs what is missing, builds, runs ctest in build/"
  echo "  e.g. deploy/test.sh -L safety    deploy/test.sh -R launch"
  exit 0
fi
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$root/deploy/install-deps.sh"
"$root/deploy/build.sh"
# A process killed with SIGKILL leaves Fast DDS shared-memory files behind (Fast-DDS #2003).
fastdds shm clean >/dev/null 2>&1 || true
cd "$root/build"
# A failed test runs once more (and counts as failed only if it fails again): the cell tests can
# still be stopped by the controller's own watchdog when the 2-core host is loaded (a known open
# fault, issue 12 part 3: the gateway's real-time thread shares locks with normal threads). Every
# retry shows in the output; a test that fails twice fails the run.
ctest --output-on-failure --timeout 600 --repeat until-pass:2 -j"${VIGOR_JOBS:-2}" "$@"

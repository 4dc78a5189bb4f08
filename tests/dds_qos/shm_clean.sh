#!/bin/sh
# Removes the Fast DDS shared-memory files of processes that are gone (SIGKILL, crash), leaving
# those of live participants alone. Fast DDS 2.9's `fastdds shm clean` misses three kinds:
#  - ports opened shared (fastrtps_portN_sl: the discovery port of an SHM-only profile); its
#    regex '^fastrtps_port\d{,5}_el|_sl' never matches "_sl" at the start of a name;
#  - port files whose lock file is already gone;
#  - data-sharing segments (fast_datasharing_*: the pool of every ImageFrame writer, 30 MB),
#    which have no lock file at all.
# Run it when no participant is starting (a port exists for an instant before its lock file).
# Usage: shm_clean.sh [shm-dir, default /dev/shm]
set -eu
dir="${1:-/dev/shm}"

# Mapped or open by a live process.
in_use() {
  grep -qsF "$1" /proc/[0-9]*/maps ||
    [ -n "$(find /proc/[0-9]*/fd -maxdepth 1 -lname "$1" -print -quit 2>/dev/null)" ]
}
# Some live process holds a lock on it (what Fast DDS's lock files are for).
locked() { ! flock -n -x "$1" true 2>/dev/null; }

remove_port() {
  rm -f "$1" "$1_el" "$1_sl" "$dir/sem.$(basename "$1")_mutex"
}

fastdds shm clean

ports=0
for lock in "$dir"/fastrtps_port*_sl; do
  [ -e "$lock" ] || continue
  if ! locked "$lock"; then
    remove_port "${lock%_sl}"
    ports=$((ports + 1))
  fi
done
for port in "$dir"/fastrtps_port*; do
  case "$port" in *_el | *_sl) continue ;; esac
  [ -e "$port" ] && [ ! -e "${port}_el" ] && [ ! -e "${port}_sl" ] || continue
  if ! in_use "$port"; then
    remove_port "$port"
    ports=$((ports + 1))
  fi
done
echo "$ports zombie ports without an exclusive lock cleaned"

segments=0
for f in "$dir"/fast_datasharing_*; do
  [ -e "$f" ] || continue
  if ! in_use "$f"; then
    rm -f "$f"
    segments=$((segments + 1))
  fi
done
echo "$segments zombie data-sharing segments cleaned"

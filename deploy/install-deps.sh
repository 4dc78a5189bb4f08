#!/usr/bin/env bash
# Installs, from Debian 12's archive, whatever VIGOR-DDS needs to build, test and run that is not
# there yet. Needs root (apt-get); does nothing when everything is present.
set -euo pipefail

PACKAGES=(
  # toolchain
  build-essential cmake git pkg-config
  # middleware and code generation
  libfastrtps-dev libfastcdr-dev fastddsgen fastdds-tools
  # maths, vision, robotics
  libeigen3-dev libopencv-dev liborocos-kdl-dev
  # cameras: Aravis (its .pc needs libusb) and its tools
  libaravis-dev libusb-1.0-0-dev aravis-tools-cli aravis-tools
  # configuration, command line, logging, compression
  libyaml-cpp-dev libcli11-dev libspdlog-dev nlohmann-json3-dev libzstd-dev liblz4-dev zlib1g-dev
  # tests and benchmarks
  libgtest-dev libgmock-dev libbenchmark-dev
  # two-host tests (network namespaces, link cuts, loss; nsenter; a clock offset by faketime)
  iproute2 nftables procps util-linux faketime
  # another vendor's DDS reads the cell's topics (tests/interop)
  cyclonedds-dev cyclonedds-tools
)
# Opt-in: ViSP's model-based tracker for the tracker_vs_visp benchmark only (~38 MB with its
# dependencies). Debian's libvisp-mbt-dev has no VISPConfig.cmake; tests/experiments/visp finds
# the headers and libraries directly (libvisp-dev would add the config and ~125 MB more).
# With it ViSP's reference data (visp-images-data, ~225 MB): tracker_real_video and
# tracker_groundtruth run on its sequences.
if [ "${VIGOR_WITH_VISP:-0}" = 1 ]; then
  PACKAGES+=(libvisp-mbt-dev visp-images-data)
fi

missing=()
for p in "${PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done

# The MCAP cross-check needs node and npm: any install will do (a machine may carry another
# vendor's nodejs, which bundles npm and conflicts with Debian's npm package).
command -v node >/dev/null 2>&1 || missing+=(nodejs)
command -v npm >/dev/null 2>&1 || missing+=(npm)

if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#PACKAGES[@]} packages present"
  exit 0
fi

echo "install-deps: installing ${missing[*]}"
if [ "$(id -u)" -ne 0 ]; then
  echo "install-deps: needs root to run apt-get (missing: ${missing[*]})" >&2
  exit 1
fi
export DEBIAN_FRONTEND=noninteractive
apt-get update -q
apt-get install -y -q --no-install-recommends "${missing[@]}"

#!/usr/bin/env bash
# Installs every Debian 12 package the LAMA testbed needs. Idempotent: packages already present
# are not touched, and apt-get runs only when something is missing.
set -euo pipefail

# Each package and why it is here (the README lists the same).
PACKAGES=(
  build-essential     # g++ 12 and make
  cmake               # the build
  pkg-config          # finds bullet-float64 and osmesa
  libbullet-dev       # Bullet 3.24; the project uses its double-precision build (bullet-float64)
  libeigen3-dev       # rigid transforms and linear algebra
  libyaml-cpp-dev     # scene, robot and scenario files
  libosmesa6-dev      # offscreen OpenGL rendering (no X server, no GPU)
  libpng-dev          # PNG frames
  ffmpeg              # H.264 MP4 videos from the frames
  chromium            # headless browser test of report.html (tests/render/report_browser_test.cc)
  libgtest-dev        # GoogleTest unit, golden and end-to-end tests
  libgmock-dev        # GoogleMock (comes with GoogleTest)
  libbenchmark-dev    # Google Benchmark programs in bench/
  nlohmann-json3-dev  # JSON output and results files
  libfmt-dev          # text formatting in the CLI
  libcli11-dev        # command-line parsing for `lama`
  libsqlite3-dev      # durable trial store for Monte-Carlo runs
  clang               # libFuzzer targets (CI runs them briefly)
  clang-format        # style check
  clang-tidy          # static checks
)

missing=()
for p in "${PACKAGES[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "setup: all ${#PACKAGES[@]} packages present"
  exit 0
fi

SUDO=""
if [ "$(id -u)" -ne 0 ]; then
  if command -v sudo >/dev/null 2>&1; then SUDO="sudo"; else
    echo "setup: need root (or sudo) to install: ${missing[*]}" >&2
    exit 1
  fi
fi
echo "setup: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"

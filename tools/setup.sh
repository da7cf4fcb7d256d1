#!/usr/bin/env bash
# Copyright 2026 omniexec authors. SPDX-License-Identifier: Apache-2.0
#
# Install what is missing (Debian 12 packages, via apt-get; idempotent) and
# build omniexec into the folder tools/build-dir prints (beside the checkout,
# or $OMNIEXEC_BUILD_DIR). Run by run-demo
# and run-tests; can be run alone. `tools/setup.sh --packages` installs the
# packages only (tools/fuzz, which builds a folder of its own).
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
BUILD="$("$ROOT/tools/build-dir")"
BUILD_TYPE="${OMNIEXEC_BUILD_TYPE:-RelWithDebInfo}"

PACKAGES=(
  cmake ninja-build g++ pkg-config
  libeigen3-dev libyaml-cpp-dev libcli11-dev
  libsundials-dev libsimbody-dev
  cyclonedds-dev cyclonedds-tools
  libgtest-dev libbenchmark-dev
  gnuplot-nox rt-tests
  clang-14 libclang-rt-14-dev llvm-14
)

missing=()
for p in "${PACKAGES[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done
if ((${#missing[@]})); then
  echo "setup: installing ${missing[*]}"
  SUDO=""
  if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

if [ "${1:-}" = "--packages" ]; then
  exit 0
fi

if [ ! -f "$BUILD/build.ninja" ]; then
  cmake -S "$ROOT" -B "$BUILD" -G Ninja -DCMAKE_BUILD_TYPE="$BUILD_TYPE" ${OMNIEXEC_CMAKE_ARGS:-}
fi
cmake --build "$BUILD" --parallel "$(nproc)"

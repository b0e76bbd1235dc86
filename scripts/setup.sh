#!/usr/bin/env bash
# One-step set-up: installs the Debian packages scarasim needs (only those missing), then builds.
# Usage: scripts/setup.sh [BUILD_DIR] [extra cmake args...]   (default BUILD_DIR: build)
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${1:-$root/build}"; shift || true

packages=(build-essential cmake pkg-config
          libeigen3-dev libsundials-dev libgnuplot-iostream-dev libboost-iostreams-dev
          libboost-filesystem-dev libboost-system-dev libboost-dev
          libcli11-dev libyaml-cpp-dev libinih-dev gnuplot-nox
          libgtest-dev libgmock-dev libbenchmark-dev nlohmann-json3-dev
          lld             # the executable in the order of cmake/scarasim.symbol-order (scripts/order_symbols.sh also needs valgrind)
          slurmctld slurmd slurm-client munge   # Slurm: the test of scripts/slurm_submit.sh (slurm_local.sh)
          pybind11-dev python3-pybind11 python3-dev python3-numpy python3-pytest python3-matplotlib)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  echo "scarasim setup: installing ${missing[*]}" >&2
  sudo=""; [ "$(id -u)" -eq 0 ] || sudo="sudo"
  export DEBIAN_FRONTEND=noninteractive
  # No package's service is started (Slurm's and munge's daemons are started by scripts/slurm_local.sh).
  policy=/usr/sbin/policy-rc.d added_policy=0
  if [ ! -e "$policy" ]; then
    printf '#!/bin/sh\nexit 101\n' | $sudo tee "$policy" >/dev/null && $sudo chmod +x "$policy" && added_policy=1
  fi
  $sudo apt-get update -qq
  $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
  [ "$added_policy" -eq 0 ] || $sudo rm -f "$policy"
fi

cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE="${CMAKE_BUILD_TYPE:-Release}" "$@" >/dev/null
cmake --build "$build" -j "$(nproc)"

#!/usr/bin/env bash
# Set-up (packages, build) and the whole test suite. Usage: scripts/test.sh [--sanitize]
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
if [ "${1:-}" = "--sanitize" ]; then
  CMAKE_BUILD_TYPE=RelWithDebInfo "$root/scripts/setup.sh" "$root/build-asan" -DSCARASIM_SANITIZE=ON
  cd "$root/build-asan"
else
  "$root/scripts/setup.sh" "$root/build"
  cd "$root/build"
fi
ctest --output-on-failure -j "$(nproc)"

#!/usr/bin/env bash
# Builds scarasim against an installed SUNDIALS 7.x and runs the whole test suite there, in its own build
# folder (Debian 12's packages are SUNDIALS 6.4.1; src/sim/sundials_compat.hpp covers both). Not run by CI.
#
# Usage: scripts/check_sundials7.sh [PREFIX]
#   PREFIX (or $SUNDIALS7_DIR): where SUNDIALS 7 is installed, holding include/sundials/sundials_config.h
#   and lib/cmake/sundials/SUNDIALSConfig.cmake; default /tmp/sundials7, else the system's SUNDIALS if it
#   is 7.x. Only CVODE is needed, shared or static. Environment: BUILD_DIR (default build-sundials7/),
#   JOBS (default 2). Downloads nothing: without a SUNDIALS 7 it says so and exits 0 ("skipped").
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
prefix="${1:-${SUNDIALS7_DIR:-}}"
build="${BUILD_DIR:-$root/build-sundials7}"
jobs="${JOBS:-2}"

major_of() {  # the SUNDIALS_VERSION_MAJOR of a sundials_config.h, empty if none
  [ -f "$1" ] && sed -n 's/^#define SUNDIALS_VERSION_MAJOR \([0-9]*\).*/\1/p' "$1" || true
}

config_dir=""
if [ -z "$prefix" ] && [ "$(major_of /tmp/sundials7/include/sundials/sundials_config.h)" = 7 ]; then
  prefix=/tmp/sundials7
fi
if [ -n "$prefix" ]; then
  if [ ! -f "$prefix/include/sundials/sundials_config.h" ]; then
    echo "check_sundials7: no include/sundials/sundials_config.h under $prefix" >&2
    exit 1
  fi
  major="$(major_of "$prefix/include/sundials/sundials_config.h")"
  if [ "$major" != 7 ]; then
    echo "check_sundials7: $prefix/include/sundials/sundials_config.h is ${major:+SUNDIALS $major, }not SUNDIALS 7" >&2
    exit 1
  fi
  for d in "$prefix"/lib/cmake/sundials "$prefix"/lib64/cmake/sundials "$prefix"/lib/*/cmake/sundials; do
    if [ -f "$d/SUNDIALSConfig.cmake" ]; then config_dir="$d"; break; fi
  done
  if [ -z "$config_dir" ]; then
    echo "check_sundials7: no lib/cmake/sundials/SUNDIALSConfig.cmake under $prefix" >&2
    exit 1
  fi
elif [ "$(major_of /usr/include/sundials/sundials_config.h)" != 7 ]; then
  system="$(major_of /usr/include/sundials/sundials_config.h)"
  cat <<EOF
check_sundials7: skipped - no SUNDIALS 7 here (none in /tmp/sundials7; the system's SUNDIALS is ${system:-absent}${system:+.x}).
Provide a SUNDIALS 7.x installation with CVODE - a distribution's libsundials-dev 7.x, or one built
from a SUNDIALS 7 release into a prefix following its installation guide - then run
  scripts/check_sundials7.sh PREFIX        (or SUNDIALS7_DIR=PREFIX scripts/check_sundials7.sh)
EOF
  exit 0
fi

echo "check_sundials7: SUNDIALS 7 from ${config_dir:-the system}; build folder $build"
cmake_args=(-S "$root" -B "$build" -DSCARASIM_BUILD_BENCH=OFF)
[ -n "$config_dir" ] && cmake_args+=("-DSUNDIALS_DIR=$config_dir")
configure_log="$(mktemp)"
build_log="$(mktemp)"
trap 'rm -f "$configure_log" "$build_log"' EXIT
cmake "${cmake_args[@]}" >"$configure_log" || { cat "$configure_log"; exit 1; }
found="$(grep -o 'SUNDIALS [0-9][0-9.]* (.*)' "$configure_log" | head -n 1 || true)"
echo "check_sundials7: configured with $found"
case "$found" in
  "SUNDIALS 7."*) ;;
  *) echo "check_sundials7: CMake did not pick SUNDIALS 7 (remove $build/CMakeCache.txt?)" >&2; exit 1 ;;
esac
cmake --build "$build" -j "$jobs" 2>&1 | tee "$build_log"
warnings="$(grep -c 'warning:' "$build_log" || true)"
if [ "$warnings" != 0 ]; then
  echo "check_sundials7: the build against SUNDIALS 7 has $warnings compiler warning(s)" >&2
  exit 1
fi
cd "$build"
ctest -j "$jobs" --output-on-failure
echo "check_sundials7: passed with $found"

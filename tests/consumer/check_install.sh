#!/usr/bin/env bash
# Installs the build into a temporary prefix, builds tests/consumer against it with find_package(scarasim)
# and runs its programs. Usage: check_install.sh BUILD_DIR SOURCE_DIR
set -euo pipefail
build="$1"; source="$2"
prefix="$(mktemp -d)"; trap 'rm -rf "$prefix"' EXIT
cmake --install "$build" --prefix "$prefix/usr" >/dev/null
cmake -S "$source/tests/consumer" -B "$prefix/build" -DCMAKE_PREFIX_PATH="$prefix/usr" -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$prefix/build" -j 2 >/dev/null
"$prefix/build/kinematics_only"
"$prefix/build/plan_a_task" "$source/configs/demo.yaml"
set +e
"$prefix/build/plan_a_task" "$source/configs/unreachable.yaml"; [ $? -eq 1 ] || { echo "unreachable.yaml: expected exit 1"; exit 1; }
set -e
"$prefix/usr/bin/scarasim" --version

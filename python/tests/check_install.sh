#!/usr/bin/env bash
# `cmake --install` puts the Python package into the prefix's site-packages, and it imports from there
# (not from the build folder) and works.
# Usage: check_install.sh BUILD_DIR PYTHON SITE_DIR (SITE_DIR relative to the prefix)
set -euo pipefail
build="$1"; python="$2"; site="$3"
prefix="$(mktemp -d)"
trap 'rm -rf "$prefix"' EXIT
cmake --install "$build" --prefix "$prefix" --component python >/dev/null
for f in __init__.py __init__.pyi py.typed; do
  test -f "$prefix/$site/scarasim/$f" || { echo "not installed: $site/scarasim/$f" >&2; exit 1; }
done
cd "$prefix"
PYTHONPATH="$prefix/$site" "$python" - "$prefix" <<'PY'
import sys
import scarasim
prefix = sys.argv[1]
assert scarasim.__file__.startswith(prefix), scarasim.__file__
assert scarasim._scarasim.__file__.startswith(prefix), scarasim._scarasim.__file__
tip = scarasim.Robot.preset("irb910sc-0.55").fk([0.0, 0.0])
assert abs(tip[0] - 0.55) < 1e-15 and tip[1] == 0.0, tip
print("installed:", scarasim.__file__)
PY

#!/usr/bin/env bash
# Set-up (packages, build) and the default demo task. Usage: scripts/demo.sh [TASK]
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$root/scripts/setup.sh" "$root/build"
cd "$root"
task="${1:-configs/demo.yaml}"
"$root/build/scarasim" run "$task"

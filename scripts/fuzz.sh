#!/usr/bin/env bash
# Fuzzes the readers of untrusted text with libFuzzer (clang, ASan, UBSan): the YAML and INI task
# readers and the CSV reader of `scarasim compare`. Installs clang and its fuzzer runtime if missing,
# builds into build-fuzz/ and runs the targets one after the other.
#
# Usage: scripts/fuzz.sh [--keep-going] [SECONDS] [TARGET...]
#   SECONDS       fuzzing time per target (default 60)
#   TARGET        yaml, ini and/or csv (default: all three, in that order)
#   --keep-going  run libFuzzer in fork mode (-fork=1, still one fuzzing process at a time) and go on
#                 after a crash, timeout or out-of-memory, to collect several findings in one run
#
# Per target it prints executions, exec/s, coverage (cov, ft), corpus size and the files of any
# finding (build-fuzz/findings/<target>/<time>/crash-*, timeout-*, oom-*, leak-*, slow-unit-*). The
# corpus grows in build-fuzz/corpus/<target>/ (kept between runs), seeded from tests/fuzz/corpus/.
# Exit status: 0 when no target found anything, 1 when one did, 2 on a set-up or build error.
# Reproduce a finding: build-fuzz/tests/fuzz/fuzz_<target> FILE (SCARASIM_FUZZ_VERBOSE=1 prints the
# outcome of inputs that do not crash); minimise it: add -minimize_crash=1 -runs=10000.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="$root/build-fuzz"

keep_going=0
seconds=60
targets=()
for arg in "$@"; do
  case "$arg" in
    --keep-going) keep_going=1 ;;
    -h|--help) sed -n '2,18p' "${BASH_SOURCE[0]}" | sed 's/^# \{0,1\}//'; exit 0 ;;
    yaml|ini|csv) targets+=("$arg") ;;
    *[!0-9]*|'') echo "fuzz.sh: unknown argument '$arg' (see --help)" >&2; exit 2 ;;
    *) seconds="$arg" ;;
  esac
done
((${#targets[@]})) || targets=(yaml ini csv)

# ---------------------------------------------------------------- packages
installed() { dpkg-query -W -f='${Status}' "$1" 2>/dev/null | grep -q "install ok installed"; }
install_missing() {
  local missing=() p
  for p in "$@"; do installed "$p" || missing+=("$p"); done
  ((${#missing[@]})) || return 0
  echo "fuzz.sh: installing ${missing[*]}" >&2
  local sudo=""; [ "$(id -u)" -eq 0 ] || sudo="sudo"
  export DEBIAN_FRONTEND=noninteractive
  if [ -z "${apt_updated:-}" ]; then $sudo apt-get update -qq; apt_updated=1; fi
  $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
}
# What the library needs (as scripts/setup.sh, without the test and benchmark libraries), and clang.
install_missing build-essential cmake pkg-config clang \
  libeigen3-dev libsundials-dev libgnuplot-iostream-dev libboost-iostreams-dev \
  libboost-filesystem-dev libboost-system-dev libcli11-dev libyaml-cpp-dev libinih-dev
# libFuzzer and the sanitizer runtimes of that clang (Debian 12: clang 14, libclang-rt-14-dev).
clang_major="$(clang --version | sed -n 's/.*clang version \([0-9]*\).*/\1/p' | head -n1)"
[ -n "$clang_major" ] || { echo "fuzz.sh: cannot tell the version of clang" >&2; exit 2; }
install_missing "libclang-rt-$clang_major-dev"

# ---------------------------------------------------------------- build
# A build folder of its own: clang, everything instrumented, shared libraries (the static archives
# and the non-PIE CLI of the normal build are for start-up time, not for fuzzing), no tests.
jobs="${SCARASIM_FUZZ_BUILD_JOBS:-2}"
CC=clang CXX=clang++ cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DSCARASIM_FUZZ=ON \
  -DSCARASIM_STATIC_DEPS=OFF -DSCARASIM_BUILD_TESTS=OFF -DSCARASIM_BUILD_BENCH=OFF >/dev/null \
  || { echo "fuzz.sh: cmake configuration failed" >&2; exit 2; }
if ! grep -q '^CMAKE_CXX_COMPILER:.*clang' "$build/CMakeCache.txt"; then
  echo "fuzz.sh: $build was configured with another compiler than clang; remove it and run again" >&2; exit 2
fi
cmake --build "$build" -j "$jobs" --target fuzz_targets >/dev/null \
  || { echo "fuzz.sh: build failed (run: cmake --build $build --target fuzz_targets)" >&2; exit 2; }

# ---------------------------------------------------------------- run
# ASan's quarantine is kept small so that the RSS limit measures what an input costs, not freed memory.
export ASAN_OPTIONS="${ASAN_OPTIONS:-quarantine_size_mb=32:detect_leaks=1:allocator_may_return_null=0}"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}"
stamp="$(date +%Y%m%d-%H%M%S)"
status=0
summary=()
for t in "${targets[@]}"; do
  case "$t" in yaml) exe=fuzz_yaml_task ;; ini) exe=fuzz_ini_task ;; csv) exe=fuzz_csv ;; esac
  corpus="$build/corpus/$t"
  findings="$build/findings/$t/$stamp"
  log="$build/logs/$t-$stamp.log"
  mkdir -p "$corpus" "$findings" "$(dirname "$log")"
  args=(-max_total_time="$seconds" -max_len=65536 -timeout=2 -rss_limit_mb=512 -malloc_limit_mb=256
        -print_final_stats=1 -dict="$root/tests/fuzz/dict/$t.dict" -artifact_prefix="$findings/")
  ((keep_going)) && args+=(-fork=1 -ignore_crashes=1 -ignore_timeouts=1 -ignore_ooms=1)
  echo "== $exe: ${seconds} s, corpus $corpus (+ seeds tests/fuzz/corpus/$t), log $log"
  rc=0
  (cd "$findings" && "$build/tests/fuzz/$exe" "${args[@]}" "$corpus" "$root/tests/fuzz/corpus/$t") >"$log" 2>&1 || rc=$?

  # Figures: libFuzzer's final stats (normal mode) or its last status line (fork mode).
  execs="$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -n1)"
  rate="$(sed -n 's/^stat::average_exec_per_sec: *//p' "$log" | tail -n1)"
  rss="$(sed -n 's/^stat::peak_rss_mb: *//p' "$log" | tail -n1)"
  last="$(grep -E '^#[0-9]+.* cov: [0-9]+ ft: [0-9]+' "$log" | tail -n1 || true)"
  cov="$(sed -n 's/.* cov: \([0-9]*\).*/\1/p' <<<"$last")"
  ft="$(sed -n 's/.* ft: \([0-9]*\).*/\1/p' <<<"$last")"
  units="$(sed -n 's/.* corp: \([0-9]*\).*/\1/p' <<<"$last")"
  ubytes="$(sed -n 's/.* corp: [0-9]*\/\([0-9]*[a-zA-Z]*\).*/\1/p' <<<"$last")"
  if [ -z "$execs" ]; then execs="$(sed -n 's/^#\([0-9]*\).*/\1/p' <<<"$last")"; fi
  if [ -z "$rate" ]; then rate="$(sed -n 's/.*exec\/s:\{0,1\} \([0-9]*\).*/\1/p' <<<"$last")"; fi
  files="$(find "$corpus" -type f | wc -l)"
  bytes="$(du -sb "$corpus" | cut -f1)"
  mapfile -t found < <(find "$findings" -maxdepth 1 -type f \
                        \( -name 'crash-*' -o -name 'timeout-*' -o -name 'oom-*' -o -name 'leak-*' -o -name 'slow-unit-*' \) | sort)
  line="$t: executions ${execs:-?}, exec/s ${rate:-?}, cov ${cov:-?}, ft ${ft:-?}, corpus ${units:-?} units${ubytes:+ ($ubytes)}"
  line+=" (${files} files, ${bytes} B in build-fuzz/corpus/$t)${rss:+, peak RSS $rss MB}"
  echo "   $line"
  if ((${#found[@]})); then
    status=1
    echo "   FOUND ${#found[@]} file(s):"
    # What each one triggers: run it again alone (fork mode keeps the inner logs to itself).
    for f in "${found[@]}"; do
      what="$(cd "$findings" && "$build/tests/fuzz/$exe" -timeout=2 -rss_limit_mb=512 -malloc_limit_mb=256 "$f" 2>&1 \
              | grep -m1 -E '^==scarasim-fuzz== uncaught|runtime error:|^==[0-9]+==ERROR: (AddressSanitizer|LeakSanitizer|libFuzzer: (timeout|out-of-memory|fuzz target exited))|ALARM|^SUMMARY: AddressSanitizer' \
              | sed 's/^==[0-9]*== *//' | cut -c1-160 || true)"
      echo "     $(basename "$f"): ${what:-did not fail when run again}"
    done
    line+="; FOUND ${#found[@]}"
    ((keep_going)) || echo "   (libFuzzer stops at the first finding; --keep-going goes on past it)"
  elif [ "$rc" -ne 0 ]; then
    status=1
    echo "   libFuzzer exited with $rc and saved no input; see $log"
    line+="; exit $rc"
  else
    rmdir "$findings" 2>/dev/null || true
  fi
  summary+=("$line")
done
echo "== summary (${seconds} s per target)"
printf '   %s\n' "${summary[@]}"
exit "$status"

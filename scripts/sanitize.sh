#!/usr/bin/env bash
# Configures, builds and tests the AddressSanitizer + UndefinedBehaviorSanitizer build (CMake
# preset `asan`: RelWithDebInfo -O1 -g with NDEBUG, in build-asan/). Every ctest entry runs,
# including the Python tests (their interpreter gets the ASan runtime through LD_PRELOAD, see
# python/CMakeLists.txt); pass ctest arguments to narrow it, e.g. scripts/sanitize.sh -LE python.
# Any sanitizer report aborts the test that triggered it, so a finding fails the run.
#   scripts/sanitize.sh                  configure + build + full ctest
#   JOBS=1 scripts/sanitize.sh -R Hostile
set -euo pipefail
cd "$(dirname "$0")/.."
JOBS=${JOBS:-$(nproc)}
start=$(date +%s)
cmake --preset asan
cmake --build --preset asan -j "$JOBS"
built=$(date +%s)
echo "sanitize: build took $((built - start)) s"
ctest --preset asan -j "$JOBS" --timeout 1500 "$@"
echo "sanitize: tests took $(( $(date +%s) - built )) s (build + tests $(( $(date +%s) - start )) s)"

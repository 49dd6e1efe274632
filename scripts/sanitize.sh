#!/usr/bin/env bash
# Configures, builds and tests the AddressSanitizer + UndefinedBehaviorSanitizer build (CMake
# preset `asan`: RelWithDebInfo -O1 -g with NDEBUG, in build-asan/). Every ctest entry runs,
# including the Python tests (their interpreter gets the ASan runtime through LD_PRELOAD, see
# python/CMakeLists.txt); pass ctest arguments to narrow it, e.g. scripts/sanitize.sh -LE python.
# PRESET=tsan runs the ThreadSanitizer build instead (build-tsan/, every test but the Python
# module's, which is not built there: the fit helper thread and the parallel stages; nor those
# labelled "long", single-threaded work that TSan slows 50-fold).
# Any sanitizer report aborts the test that triggered it, so a finding fails the run.
#   scripts/sanitize.sh                  configure + build + full ctest
#   PRESET=tsan scripts/sanitize.sh
#   JOBS=1 scripts/sanitize.sh -R Hostile
set -euo pipefail
cd "$(dirname "$0")/.."
JOBS=${JOBS:-$(nproc)}
PRESET=${PRESET:-asan}
case $PRESET in
  asan | tsan) ;;
  *) echo "sanitize: PRESET must be asan or tsan, not '$PRESET'" >&2; exit 2 ;;
esac
start=$(date +%s)
cmake --preset "$PRESET"
cmake --build --preset "$PRESET" -j "$JOBS"
built=$(date +%s)
echo "sanitize: $PRESET build took $((built - start)) s"
skip=()
if [ "$PRESET" = tsan ]; then skip=(-LE long); fi
ctest --preset "$PRESET" -j "$JOBS" --timeout 1500 "${skip[@]}" "$@"
echo "sanitize: tests took $(( $(date +%s) - built )) s (build + tests $(( $(date +%s) - start )) s)"

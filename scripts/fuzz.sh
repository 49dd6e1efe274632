#!/usr/bin/env bash
# Builds the libFuzzer harnesses (fuzz/, clang + ASan + UBSan) in build-fuzz/ and runs each for a
# set time, two at a time (the machine has 2 cores).
#   scripts/fuzz.sh                 60 s per target, every target
#   scripts/fuzz.sh 600             10 minutes per target
#   scripts/fuzz.sh 60 reconstruct  one target (read_points read_ply read_result_json parse_svg
#                                   reconstruct)
# Seeds: fuzz/corpus/TARGET (committed: written for this, and corpora minimised from those) plus, for the readers, the shared data
# files (../shared/data, copied into build-fuzz/seeds/ at run time, never committed). New inputs
# go to build-fuzz/corpus/TARGET, crashes to build-fuzz/findings/, logs to build-fuzz/logs/.
# Exit code 1 if any target found something.
set -euo pipefail
cd "$(dirname "$0")/.."

SECONDS_PER_TARGET=${1:-60}
shift || true
TARGETS=("$@")
((${#TARGETS[@]})) || TARGETS=(read_points read_ply read_result_json parse_svg reconstruct)
PARALLEL=${PARALLEL:-2}
CXX_FUZZ=${CXX_FUZZ:-clang++-14}
DATA=${FITCONNECT_DATA_DIR:-$PWD/../shared/data}
B=build-fuzz

cmake -S . -B "$B" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo "-DCMAKE_CXX_COMPILER=$CXX_FUZZ" \
  -DFITCONNECT_BUILD_FUZZ=ON -DFITCONNECT_BUILD_TESTS=OFF -DFITCONNECT_BUILD_CLI=OFF \
  -DFITCONNECT_BUILD_BENCH=OFF -DFITCONNECT_BUILD_RENDER=OFF -DFITCONNECT_BUILD_PYTHON=OFF >/dev/null
cmake --build "$B" -j "$PARALLEL" --target fuzzers

mkdir -p "$B/logs" "$B/findings"
seed_dir() {  # shared-data seeds of one target, copied fresh on every run
  local t=$1 d="$B/seeds/$1"
  rm -rf "$d" && mkdir -p "$d"
  [[ -d "$DATA" ]] || { echo "fuzz: shared data not found at $DATA (only committed seeds used)" >&2; return; }
  case $t in
    read_points) cp "$DATA"/paper/*.txt "$DATA"/synthetic/*.txt "$d"/ 2>/dev/null || true ;;
    parse_svg) cp "$DATA"/svg/*.svg "$d"/ 2>/dev/null || true ;;
  esac
}
run_one() {
  local t=$1 max_len=131072
  [[ $t == reconstruct ]] && max_len=8002  # 2 header bytes + 2,000 points of 4 bytes
  seed_dir "$t"
  mkdir -p "$B/corpus/$t"
  "$B/fuzz/fuzz_$t" -max_total_time="$SECONDS_PER_TARGET" -max_len=$max_len -timeout=60 \
    -rss_limit_mb=2048 -print_final_stats=1 -artifact_prefix="$B/findings/$t-" \
    "$B/corpus/$t" "fuzz/corpus/$t" "$B/seeds/$t" >"$B/logs/$t.log" 2>&1
}

status=0
pids=() names=()
for t in "${TARGETS[@]}"; do
  [[ -x "$B/fuzz/fuzz_$t" ]] || { echo "fuzz: unknown target '$t'" >&2; exit 2; }
  while (( $(jobs -rp | wc -l) >= PARALLEL )); do wait -n || true; done
  echo "fuzz: $t for $SECONDS_PER_TARGET s (log $B/logs/$t.log)"
  run_one "$t" &
done
wait || true
for t in "${TARGETS[@]}"; do
  execs=$(grep -o 'stat::number_of_executed_units: [0-9]*' "$B/logs/$t.log" | awk '{print $2}' | tail -1)
  if grep -qE 'ERROR: (libFuzzer|AddressSanitizer|UndefinedBehaviorSanitizer)|SUMMARY: |runtime error:' "$B/logs/$t.log"; then
    echo "fuzz: $t: FINDING after ${execs:-?} executions, see $B/logs/$t.log and $B/findings/"
    status=1
  else
    echo "fuzz: $t: no finding in ${execs:-?} executions ($(ls "$B/corpus/$t" | wc -l) corpus inputs)"
  fi
done
exit $status

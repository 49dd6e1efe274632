#!/usr/bin/env bash
# Compares two revisions of fitconnect side by side in one run (docs/performance.md):
#   bench/compare.sh REV_A REV_B [--max N] [--repeat R] [--case LIST] [--threads T] [--budget S]
#                                [--timeout S] [--seed S] [--no-denoise] [--schedule S]
#                                [--schedule-a S] [--schedule-b S]
# Each revision's library is built once (Release, no tests/CLI/Python/render/bench) in a temporary
# git worktree under build/compare/, and this checkout's bench/scaling.cpp (public API only) is
# compiled against it, so both sides run the same driver on the same seeded inputs. The two
# binaries then run alternately, one size and one repeat at a time (A, B, A, B, ...), so machine
# load drifts hit both alike; the table gives each side's median time and peak RSS and B/A.
# --schedule S sets Options::schedule on both sides, --schedule-a/-b on one (tiled or reference;
# revisions before the tiled schedule accept only reference). E.g. the two schedules of one build:
#   bench/compare.sh HEAD HEAD --schedule-a reference
# Builds are cached by commit in build/compare/<sha>-native/ (or <sha>/ for NATIVE=0: both sides
# are compiled as this checkout's build/ is, -march=native unless it was configured without;
# redone when the bench drivers here change); delete that folder to rebuild.
#   bench/compare.sh REV_A REV_B --outputs [--n N] [--threads T]
# instead runs this checkout's bench/output_hash.cpp, compiled against each revision, on the
# shared data files and the three cases at N (default 10^5), and prints the lines that differ:
# exit 0 when every output, per-sample record and loop counter is the same, 1 when not; when
# they differ it also counts the inputs whose decisions (curves, classes, counters: everything
# but floating-point values and the line test of near-collinear fits) are the same: where only
# positions, fits and noise moved.
#   bench/compare.sh REV_A REV_B --files [--rounds N] [--reps R] [--threads T] [--only LIST] [--cold]
# times the shared data files warm instead (bench/file_times.cpp: best of R runs per file in one
# process, default 10), N rounds (default 5) with the two builds alternating and their order
# swapped every round; prints each side's best and B/A per file and the geometric mean. With
# --cold every run is a fresh process, as the CLI run once per file is (each round gives the
# median of its R runs, the table the median of the rounds).
# Timed runs (all but --outputs) print the state of the two CPUs before and after
# (build/bench/machine_state): compare only runs whose two lines agree.
set -euo pipefail
if (($# < 2)); then
  { sed -n '2,5p' "$0"; grep '^#   bench/compare.sh REV_A REV_B --' "$0"; } | sed 's/^# \{0,1\}//'
  exit 2
fi
REV_A=$1
REV_B=$2
shift 2
ROOT=$(git -C "$(dirname "$0")/.." rev-parse --show-toplevel)
OUT="$ROOT/build/compare"
CXX=${CXX:-c++}
JOBS=${JOBS:-2}
# Both sides are built as this checkout's build/ is (scripts/setup.sh: -march=native unless
# NATIVE=0), so the ratios are those of the binaries people run; NATIVE=0 or 1 overrides.
if [[ -z "${NATIVE:-}" ]]; then
  NATIVE=1
  grep -q '^FITCONNECT_NATIVE:BOOL=OFF' "$ROOT/build/CMakeCache.txt" 2>/dev/null && NATIVE=0
fi
ARCH_FLAGS=()
[[ "$NATIVE" == 0 ]] || ARCH_FLAGS=(-march=native)
mkdir -p "$OUT"

# build_rev REV: prints the path of a scaling binary for REV (progress goes to stderr).
build_rev() {
  local sha dir
  sha=$(git -C "$ROOT" rev-parse --verify "$1^{commit}") || { echo "compare: no revision '$1'" >&2; exit 2; }
  sha=${sha:0:12}
  dir="$OUT/$sha"
  [[ "$NATIVE" == 0 ]] || dir="$OUT/$sha-native"
  # The drivers are this checkout's: a cached build made from other driver sources is redone.
  local drivers
  drivers=$(cat "$ROOT"/bench/{scaling.cpp,output_hash.cpp,file_times.cpp,bench_inputs.h,shared_data.h} | cksum)
  if [[ ! -x "$dir/scaling" || ! -x "$dir/output_hash" || ! -x "$dir/file_times" ||
        "$(cat "$dir/drivers" 2>/dev/null)" != "$drivers" ]]; then
    echo "compare: building $1 ($sha) in $dir" >&2
    rm -rf "$dir/src"
    git -C "$ROOT" worktree prune
    git -C "$ROOT" worktree add --detach --force "$dir/src" "$sha" >/dev/null 2>&1
    cmake -S "$dir/src" -B "$dir/build" -G Ninja -DCMAKE_BUILD_TYPE=Release \
      -DFITCONNECT_BUILD_TESTS=OFF -DFITCONNECT_BUILD_CLI=OFF -DFITCONNECT_BUILD_PYTHON=OFF \
      -DFITCONNECT_BUILD_BENCH=OFF -DFITCONNECT_BUILD_RENDER=OFF \
      "-DFITCONNECT_NATIVE=$([[ "$NATIVE" == 0 ]] && echo OFF || echo ON)" "-DFITCONNECT_DATA_DIR=$ROOT/../shared/data" \
      >"$dir/cmake.log" 2>&1 || { echo "compare: configuring $1 failed, see $dir/cmake.log" >&2; exit 1; }
    cmake --build "$dir/build" --target fitconnect -j "$JOBS" >>"$dir/cmake.log" 2>&1 \
      || { echo "compare: building $1 failed, see $dir/cmake.log" >&2; exit 1; }
    # Same optimisation flags as CMake's Release build (and the library's -march); it is static.
    "$CXX" -std=c++20 -O3 -DNDEBUG "${ARCH_FLAGS[@]}" -I"$dir/src/include" -o "$dir/scaling.tmp" \
      "$ROOT/bench/scaling.cpp" "$dir/build/libfitconnect.a" -pthread \
      || { echo "compare: compiling bench/scaling.cpp against $1 failed" >&2; exit 1; }
    mv "$dir/scaling.tmp" "$dir/scaling"
    "$CXX" -std=c++20 -O3 -DNDEBUG "${ARCH_FLAGS[@]}" -I"$dir/src/include" "-DFITCONNECT_DATA_DIR=\"$ROOT/../shared/data\"" \
      -o "$dir/output_hash.tmp" "$ROOT/bench/output_hash.cpp" "$dir/build/libfitconnect.a" -pthread \
      || { echo "compare: compiling bench/output_hash.cpp against $1 failed" >&2; exit 1; }
    mv "$dir/output_hash.tmp" "$dir/output_hash"
    "$CXX" -std=c++20 -O3 -DNDEBUG "${ARCH_FLAGS[@]}" -I"$dir/src/include" "-DFITCONNECT_DATA_DIR=\"$ROOT/../shared/data\"" \
      -o "$dir/file_times.tmp" "$ROOT/bench/file_times.cpp" "$dir/build/libfitconnect.a" -pthread \
      || { echo "compare: compiling bench/file_times.cpp against $1 failed" >&2; exit 1; }
    mv "$dir/file_times.tmp" "$dir/file_times"
    echo "$drivers" >"$dir/drivers"
    # The source worktree is only needed for the build: remove it, keep the binary.
    git -C "$ROOT" worktree remove --force "$dir/src"
  fi
  echo "$dir/scaling"
}

BIN_A=$(build_rev "$REV_A")
BIN_B=$(build_rev "$REV_B")

# state WHEN: a line on how the two CPUs relate at the start and at the end of a timed run
# (bench/machine_state.cpp, from this checkout's build): on this VM the same pair of builds can
# run 25 % slower half an hour later, and a comparison that straddles a change is not one.
state() {
  local tool="$ROOT/build/bench/machine_state"
  if [[ -x "$tool" ]]; then echo "compare: $1: $("$tool")"
  else echo "compare: $1: (build/bench/machine_state not built: no machine state)"; fi
}

# --files: warm times of the shared data files, the two builds alternating.
if [[ " $* " == *" --files "* ]]; then
  ROUNDS=5
  TIME_ARGS=()
  while (($#)); do
    case $1 in
      --files) shift ;;
      --rounds) ROUNDS=${2:?compare: --rounds needs a value}; shift 2 ;;
      --reps | --threads | --only) TIME_ARGS+=("$1" "${2:?compare: $1 needs a value}"); shift 2 ;;
      --cold) TIME_ARGS+=("$1"); shift ;;
      *) echo "compare: --files takes only --rounds, --reps, --threads, --only and --cold, not '$1'" >&2; exit 2 ;;
    esac
  done
  state before
  python3 - "$REV_A" "$(dirname "$BIN_A")/file_times" "$REV_B" "$(dirname "$BIN_B")/file_times" \
    "$ROUNDS" "${TIME_ARGS[@]}" <<'PY'
import math, statistics, subprocess, sys
rev_a, bin_a, rev_b, bin_b, rounds, *args = sys.argv[1:]
cold = "--cold" in args
best = {"a": {}, "b": {}}
runs = {"a": {}, "b": {}}
order = []
for r in range(int(rounds)):
    for side, binary in ([("a", bin_a), ("b", bin_b)] if r % 2 == 0 else [("b", bin_b), ("a", bin_a)]):
        print(f"compare: round {r + 1} of {rounds}, {side.upper()} ...", file=sys.stderr, flush=True)
        out = subprocess.run([binary] + args, capture_output=True, text=True)
        if out.returncode != 0:
            sys.exit(f"compare: {binary} exited {out.returncode}: {out.stderr.strip()}")
        for line in out.stdout.splitlines():
            name, seconds = line.split()
            if name not in order: order.append(name)
            best[side][name] = min(best[side].get(name, math.inf), float(seconds))
            runs[side].setdefault(name, []).append(float(seconds))
if cold:
    best = {side: {name: statistics.median(v) for name, v in runs[side].items()} for side in runs}
    print(f"A = {rev_a}, B = {rev_b}; cold (a fresh process per run), median of {rounds} rounds (each the median of its runs); flags: {' '.join(args)}\n")
else:
    print(f"A = {rev_a}, B = {rev_b}; warm, best of {rounds} rounds (each the best of its runs); flags: {' '.join(args) or 'none'}\n")
print("| file | A (ms) | B (ms) | B/A |")
print("|---|---:|---:|---:|")
logs = []
for name in order:
    a, b = best["a"][name], best["b"][name]
    logs.append(math.log(b / a))
    print(f"| {name} | {a * 1e3:.4g} | {b * 1e3:.4g} | {b / a:.3f} |")
print(f"\ngeometric mean of B/A over {len(logs)} files: {math.exp(sum(logs) / len(logs)):.3f}")
PY
  state after
  exit 0
fi

# --outputs: the same results? (one run each; the fingerprints, not the times)
if [[ " $* " == *" --outputs "* ]]; then
  HASH_ARGS=()
  while (($#)); do
    case $1 in
      --outputs) shift ;;
      --n | --threads) HASH_ARGS+=("$1" "${2:?compare: $1 needs a value}"); shift 2 ;;
      *) echo "compare: --outputs takes only --n and --threads, not '$1'" >&2; exit 2 ;;
    esac
  done
  OUT_A=$("$(dirname "$BIN_A")/output_hash" "${HASH_ARGS[@]}") || { echo "compare: output_hash failed on $REV_A" >&2; exit 1; }
  OUT_B=$("$(dirname "$BIN_B")/output_hash" "${HASH_ARGS[@]}") || { echo "compare: output_hash failed on $REV_B" >&2; exit 1; }
  if [[ "$OUT_A" == "$OUT_B" ]]; then
    echo "$OUT_B"
    echo "compare: $REV_A and $REV_B give identical outputs on all $(grep -cvE '^(#|all )' <<<"$OUT_B") inputs"
    exit 0
  fi
  echo "compare: outputs differ (< $REV_A, > $REV_B):"
  diff <(echo "$OUT_A") <(echo "$OUT_B") || true
  # Everything before " hash " is the decisions (counts, counters and their hash).
  python3 - <(echo "$OUT_A") <(echo "$OUT_B") <<'PY'
import sys
path_a, path_b = sys.argv[1:]
def lines(path):
    return [l.rstrip("\n") for l in open(path) if l.strip() and not l.startswith(("#", "all "))]
a, b = lines(path_a), lines(path_b)
if len(a) != len(b) or any(x.split()[0] != y.split()[0] for x, y in zip(a, b)):
    print("compare: the two runs did not cover the same inputs")
    sys.exit(0)
if " decisions " not in a[0] or " decisions " not in b[0]:
    print("compare: no decisions hash in this output_hash (an older bench/output_hash.cpp)")
    sys.exit(0)
same = [x.split(" hash ")[0] == y.split(" hash ")[0] for x, y in zip(a, b)]
moved = [x.split()[0] for x, y, s in zip(a, b, same) if not s]
print(f"compare: the same decisions (curves, classes, counters) on {sum(same)} of {len(a)} inputs"
      + (f"; different on: {', '.join(moved)}" if moved else "; only floating-point values differ"))
PY
  exit 1
fi
state before
python3 - "$REV_A" "$BIN_A" "$REV_B" "$BIN_B" "$@" <<'EOF'
import json, math, subprocess, sys

rev_a, bin_a, rev_b, bin_b, *args = sys.argv[1:]
opts = {"--max": "1000000", "--repeat": None, "--case": "circle,noisy-circle,spiral-outliers",
        "--budget": "120"}
passthrough = []  # flags handed to every scaling run unchanged
side = {"a": [], "b": []}  # flags for one side only
i = 0
while i < len(args):
    a = args[i]
    if a in opts and i + 1 < len(args):
        opts[a] = args[i + 1]; i += 2
    elif a in ("--schedule-a", "--schedule-b") and i + 1 < len(args):
        side[a[-1]] = ["--schedule", args[i + 1]]; i += 2
    elif a in ("--threads", "--timeout", "--seed", "--schedule") and i + 1 < len(args):
        passthrough += [a, args[i + 1]]; i += 2
    elif a == "--no-denoise":
        passthrough.append(a); i += 1
    else:
        sys.exit(f"compare: unknown or incomplete argument '{a}'")
max_n, budget = int(float(opts["--max"])), float(opts["--budget"])
sizes = [n for n in (10**3, 10**4, 10**5, 10**6) if n <= max_n]

def run(binary, case, n, extra):
    cmd = [binary, "--json", "--case", case, "--n", str(n), "--repeat", "1",
           "--budget", str(budget)] + passthrough + extra
    out = subprocess.run(cmd, capture_output=True, text=True)
    if out.returncode != 0:
        sys.exit(f"compare: {' '.join(cmd)} exited {out.returncode}: {out.stderr.strip()}")
    return json.loads(out.stdout)["rows"][0]

def median(v):
    v = sorted(v); m = len(v) // 2
    return v[m] if len(v) % 2 else 0.5 * (v[m - 1] + v[m])

first = json.loads(subprocess.run([bin_a, "--json", "--n", "3", "--case", "circle", "--repeat", "1"],
                                  capture_output=True, text=True, check=True).stdout)["machine"]
print(f"machine: {first['cores']} cores (nproc), {first['cpu']}, {first['ram_gib']:.1f} GiB RAM, load average {first.get('load', '?')}")
print(f"A = {rev_a}, B = {rev_b}; runs alternate A, B per repeat; extra flags: {' '.join(passthrough) or 'none'}; A only: {' '.join(side['a']) or 'none'}; B only: {' '.join(side['b']) or 'none'}\n")
print("| case | N | A time (s) | B time (s) | B/A time | B/A CPU | A RSS (MB) | B RSS (MB) | A visits | B visits | A curves | B curves | runs |")
print("|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|")
for case in opts["--case"].split(","):
    skip = None
    for n in sizes:
        if skip:
            print(f"| {case} | {n} | {skip} |"); continue
        repeat = int(opts["--repeat"]) if opts["--repeat"] else (3 if n <= 10**5 else 1)
        ra, rb = [], []
        for _ in range(repeat):
            print(f"compare: {case} N={n} ...", file=sys.stderr, flush=True)
            ra.append(run(bin_a, case, n, side["a"]))
            rb.append(run(bin_b, case, n, side["b"]))
            if not (ra[-1]["ok"] and rb[-1]["ok"]) or max(ra[-1]["seconds"], rb[-1]["seconds"]) > budget:
                break
        a, b = ra[-1], rb[-1]
        if not (a["ok"] and b["ok"]):
            status = f"A: {a.get('status', 'ok')}; B: {b.get('status', 'ok')}"
            print(f"| {case} | {n} | {status} |")
            skip = "skipped (previous size failed)"
            continue
        ta, tb = median([r["seconds"] for r in ra]), median([r["seconds"] for r in rb])
        ca, cb = median([r["cpu_seconds"] for r in ra]), median([r["cpu_seconds"] for r in rb])
        ratio = tb / ta if ta > 0 else math.inf
        cpu_ratio = cb / ca if ca > 0 else math.inf
        print(f"| {case} | {n} | {ta:.4g} | {tb:.4g} | {ratio:.3g} | {cpu_ratio:.3g} | "
              f"{max(r['rss_mb'] for r in ra):.0f} | {max(r['rss_mb'] for r in rb):.0f} | "
              f"{a['visits']} | {b['visits']} | {a['curves']} ({a['closed']}) | "
              f"{b['curves']} ({b['closed']}) | {len(ra)} |", flush=True)
        if max(ta, tb) > budget:
            skip = f"skipped (previous size took {max(ta, tb):.0f} s)"
EOF
state after

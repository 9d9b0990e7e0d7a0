#!/usr/bin/env bash
# Builds the libFuzzer targets (tests/fuzz, clang + ASan + UBSan) in build-fuzz/, assembles the
# seed corpora in build-fuzz/corpus/<target>/, replays every regression input
# (tests/fuzz/regressions/<target>/), then fuzzes each target for a fixed time, one after the
# other (one fuzzer process at a time: the machine is shared). Exit 1 on any crash, leak, timeout
# or sanitizer report; the inputs that failed are in build-fuzz/artifacts/<target>/.
#
#   tools/fuzz.sh [--seconds N] [--only TARGET] [--no-build]
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
BUILD_DIR="${FUZZ_BUILD_DIR:-$ROOT/build-fuzz}"
SECONDS_PER_TARGET=20
ONLY=""
BUILD=1
while (($#)); do
  case "$1" in
    --seconds) SECONDS_PER_TARGET="$2"; shift 2 ;;
    --only) ONLY="$2"; shift 2 ;;
    --no-build) BUILD=0; shift ;;
    *) echo "usage: $0 [--seconds N] [--only TARGET] [--no-build]" >&2; exit 2 ;;
  esac
done

# Largest input per target: a little above the largest seed, so the fuzzer mutates whole
# documents without spending its time on megabyte inputs.
declare -A MAX_LEN=(
  [fuzz_can_frame]=32
  [fuzz_candump]=1024
  [fuzz_foxglove]=2048
  [fuzz_dbc]=12000
  [fuzz_json_bodies]=16384
  [fuzz_http_router]=16384
)
TARGETS=(fuzz_can_frame fuzz_candump fuzz_foxglove fuzz_dbc fuzz_json_bodies fuzz_http_router)
if [[ -n "$ONLY" ]]; then TARGETS=("$ONLY"); fi

if ((BUILD)); then
  LAUNCHER=()
  if command -v ccache >/dev/null; then
    LAUNCHER=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
    export CCACHE_BASEDIR="${CCACHE_BASEDIR:-$ROOT}" CCACHE_NOHASHDIR="${CCACHE_NOHASHDIR:-1}"
  fi
  t0=$(date +%s)
  nice -n 10 cmake -S "$ROOT" -B "$BUILD_DIR" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DCMAKE_CXX_COMPILER=clang++ -DDOCKPILOT_FUZZ=ON "${LAUNCHER[@]}" >/dev/null
  nice -n 10 cmake --build "$BUILD_DIR" -j"$(nproc)" --target "${TARGETS[@]}"
  echo "fuzz: build took $(($(date +%s) - t0)) s"
fi

python3 "$ROOT/tools/fuzz_seeds.py" "$BUILD_DIR/corpus"

# UBSan reports abort (compiled with -fno-sanitize-recover); ASan's leak check runs at exit.
export ASAN_OPTIONS="${ASAN_OPTIONS:-abort_on_error=1:detect_leaks=1}"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}"

failed=()
summary=()
for t in "${TARGETS[@]}"; do
  bin="$BUILD_DIR/tests/fuzz/$t"
  reg="$ROOT/tests/fuzz/regressions/$t"
  corpus="$BUILD_DIR/corpus/$t"
  art="$BUILD_DIR/artifacts/$t/"
  log="$BUILD_DIR/fuzz-$t.log"
  mkdir -p "$reg" "$corpus" "$art"
  # Regressions first: a once-found crash must stay fixed, whatever the fuzzer finds today.
  if ! nice -n 10 "$bin" -runs=0 "$reg" >"$BUILD_DIR/regress-$t.log" 2>&1; then
    echo "fuzz: $t: a regression input fails again (tests/fuzz/regressions/$t):" >&2
    tail -40 "$BUILD_DIR/regress-$t.log" >&2
    failed+=("$t(regression)")
    continue
  fi
  rc=0
  nice -n 10 "$bin" -max_total_time="$SECONDS_PER_TARGET" -max_len="${MAX_LEN[$t]}" \
    -timeout=25 -rss_limit_mb=2048 -print_final_stats=1 -artifact_prefix="$art" \
    "$corpus" "$reg" >"$log" 2>&1 || rc=$?
  execs=$(grep -o 'stat::number_of_executed_units: [0-9]*' "$log" | awk '{print $2}' | tail -1)
  eps=$(awk '/stat::average_exec_per_sec:/ {print $2}' "$log" | tail -1)
  cov=$(grep -Eo '(DONE|pulse|REDUCE|NEW) +cov: [0-9]+ ft: [0-9]+' "$log" | tail -1 |
        sed -E 's/.*cov: ([0-9]+) ft: ([0-9]+)/cov \1 ft \2/')
  line=$(printf '%-18s %12s execs %8s/s  %s  corpus %s' "$t" "${execs:-?}" "${eps:-?}" \
         "${cov:-}" "$(find "$corpus" -type f | wc -l)")
  if ((rc != 0)); then
    line+="  FAILED (exit $rc, log $log)"
    failed+=("$t")
    grep -E 'ERROR:|SUMMARY:|unexpected|runtime error|Test unit written' "$log" | head -20 >&2
  fi
  summary+=("$line")
  echo "fuzz: $line"
done

echo "fuzz: ${SECONDS_PER_TARGET} s per target"
printf '  %s\n' "${summary[@]}"
if ((${#failed[@]})); then
  echo "fuzz: FAILED: ${failed[*]} (inputs in $BUILD_DIR/artifacts/; once fixed, copy each into" \
       "tests/fuzz/regressions/<target>/)" >&2
  exit 1
fi

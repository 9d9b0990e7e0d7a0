#!/usr/bin/env bash
# Sanitizer builds and runs (docs/sanitizers.md). Configures and builds DockPilot with
# -DDOCKPILOT_SANITIZE=<mode> in its own tree, then runs the tests under it:
#
#   address  ASan + LeakSanitizer + UBSan (UB aborts), build-asan/: the whole ctest suite except
#            the slowest tests (SLOW_ADDRESS below; --full runs them too). --daemon: only the
#            daemon, CAN and integration tests, as under TSan (what CI runs, tools/test.sh).
#   thread   TSan, build-tsan/: the daemon, CAN and integration tests (ctest labels daemon, can,
#            integration: daemon_tests, can_tests, daemon_integration_tests and the harness).
#
#   tools/sanitize.sh address|thread [--daemon] [--full] [--no-build] [--exclude REGEX]
#                     [-- CTEST_ARGS...]
#
# Every ASan, LSan and TSan report, also those of the processes the tests start (dockpilotd,
# dockpilot-trucksim, the dockpilot CLI), is written to <build>/sanitizer-logs/; the run fails when
# a test fails or when any report was written, and prints the reports. The suppressions (each with
# its reason) are in tools/sanitizers/.
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
MODE="${1:-}"
case "$MODE" in
  address) DEFAULT_DIR="$ROOT/build-asan" ;;
  thread) DEFAULT_DIR="$ROOT/build-tsan" ;;
  *) echo "usage: $0 address|thread [--full] [--no-build] [--exclude REGEX] [-- CTEST_ARGS...]" >&2
     exit 2 ;;
esac
shift
BUILD_DIR="${SANITIZE_BUILD_DIR:-$DEFAULT_DIR}"
JOBS="${JOBS:-$(nproc)}"
BUILD=1
FULL=0
DAEMON_ONLY=0
[[ "$MODE" == thread ]] && DAEMON_ONLY=1
EXCLUDE=""
CTEST_EXTRA=()
while (($#)); do
  case "$1" in
    --full) FULL=1; shift ;;
    --daemon) DAEMON_ONLY=1; shift ;;
    --no-build) BUILD=0; shift ;;
    --exclude) EXCLUDE="$2"; shift 2 ;;
    --) shift; CTEST_EXTRA=("$@"); break ;;
    *) echo "$0: unknown argument $1 (see the header)" >&2; exit 2 ;;
  esac
done

# The slowest tests under ASan+UBSan, left out unless --full (docs/sanitizers.md has their
# times): each takes minutes there and exercises no code the rest of the suite does not run.
#  - OnlineParkingSimulation/DynamicSuite.*: ten online parking scenes per instance, CL-RRT
#    replanning against moving objects (the same planner and executor as OnlineClRrt.* and
#    OnlineReplanning.*, which do run).
#  - GenerateCli.CommittedHardSet*: regenerates the whole hard set and compares bytes (the
#    generator runs in ScenarioGenerator.* and the other GenerateCli tests).
SLOW_ADDRESS='^OnlineParkingSimulation/DynamicSuite\.|^GenerateCli\.CommittedHardSet'
# Not under a sanitizer at all (unless --full): ParkingThroughTheApi.* parks six scenes through
# the daemon within its wall-clock planning budget at 10x real time (sim.time_scale), minutes of
# planning and driving that a sanitizer slows past the budget and the ctest timeout; the same
# daemon paths (planning, the control loop, a run to the slot) run in Daemon.RunParks*.
SLOW_ALWAYS='^ParkingThroughTheApi\.'

# Tests that assert wall-clock figures of the 100 Hz loops (frame rates, period percentiles,
# stop latencies in milliseconds, a real-time waiter's delay), and the online replanning runs,
# whose outcome depends on the replanner thread delivering a verdict within 1 s of wall clock
# (max_verdict_age_s; a late one holds the truck, "stale", and the run never parks). A sanitizer
# slows every thread 2-15x and the machine is shared, so those figures say nothing about the
# code here; the normal suite holds them. They still run (their code paths are what TSan most
# needs to see) in a second ctest pass whose failed assertions are reported but do not fail the
# run; a sanitizer report from them does.
# The soak (daemon_soak_short) too: it asserts zero deadline misses not explained by the machine
# and a flat RSS, neither of which a sanitizer's slowdown and shadow memory leave meaningful.
WALLCLOCK='^TruckSimProcess\.FeedbackAt100Hz|^CanRun\.|^PiMutex\.ARealTimeWaiter|^OnlineReplanning\.|^daemon_soak_short$'

t0=$(date +%s)
if ((BUILD)); then
  LAUNCHER=()
  if command -v ccache >/dev/null; then
    LAUNCHER=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
    export CCACHE_BASEDIR="${CCACHE_BASEDIR:-$ROOT}" CCACHE_NOHASHDIR="${CCACHE_NOHASHDIR:-1}"
  fi
  # The benchmarks are not tests (ctest runs none of them): not built here. ASan builds as the
  # normal tree (RelWithDebInfo: -O2 -g); the TSan tree with -O1 -g1 (line tables, enough for the
  # reports' stacks) for a shorter build; TSan itself wants -O1 or more.
  FLAGS=()
  if [[ "$MODE" == thread ]]; then FLAGS=("-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O1 -g1 -DNDEBUG"); fi
  nice -n 10 cmake -S "$ROOT" -B "$BUILD_DIR" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DDOCKPILOT_SANITIZE="$MODE" -DDOCKPILOT_BUILD_BENCH=OFF "${FLAGS[@]}" "${LAUNCHER[@]}" \
    >/dev/null
  # The daemon, CAN and integration tests only (TSan, --daemon): their targets, not the tree.
  TARGETS=()
  if ((DAEMON_ONLY)); then
    TARGETS=(--target dockpilotd dockpilot-trucksim daemon_tests can_tests daemon_integration_tests)
  fi
  nice -n 10 cmake --build "$BUILD_DIR" -j"$JOBS" "${TARGETS[@]}"
fi
t1=$(date +%s)

LOGS="$BUILD_DIR/sanitizer-logs"
rm -rf "$LOGS"
mkdir -p "$LOGS"
SUPP="$ROOT/tools/sanitizers"
# log_path: one file per process that reported (<tool>.<pid>), so the reports of child processes
# are not lost in a test's captured output (a daemon stopped with SIGTERM by a test whose exit
# code nobody checks still leaves its report here). UBSan is the exception: built with
# -fno-sanitize-recover=undefined, GCC's runtime prints the first finding to the process's stderr
# (not log_path) and exits 1, so the test fails on the dead process or its exit status.
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1:log_path=$LOGS/ubsan:suppressions=$SUPP/ubsan.supp"
export ASAN_OPTIONS="detect_leaks=1:abort_on_error=0:halt_on_error=1:detect_stack_use_after_return=1:strict_init_order=1:check_initialization_order=1:log_path=$LOGS/asan:suppressions=$SUPP/asan.supp"
export LSAN_OPTIONS="suppressions=$SUPP/lsan.supp:print_suppressions=0"
export TSAN_OPTIONS="halt_on_error=0:second_deadlock_stack=1:history_size=4:log_path=$LOGS/tsan:suppressions=$SUPP/tsan.supp"

ARGS=(--output-on-failure -j"$JOBS")
if ((DAEMON_ONLY)); then
  ARGS+=(-L 'daemon|can|integration')
elif ((!FULL)); then
  EXCLUDE="${EXCLUDE:+$EXCLUDE|}$SLOW_ADDRESS"
fi
if ((!FULL)); then
  EXCLUDE="${EXCLUDE:+$EXCLUDE|}$SLOW_ALWAYS"
fi

rc=0
(cd "$BUILD_DIR" && nice -n 10 ctest "${ARGS[@]}" -E "${EXCLUDE:+$EXCLUDE|}$WALLCLOCK" \
   "${CTEST_EXTRA[@]}") || rc=$?
t2=$(date +%s)
# The wall-clock tests (see WALLCLOCK): run for their sanitizer reports only.
wrc=0
(cd "$BUILD_DIR" && nice -n 10 ctest "${ARGS[@]}" -R "$WALLCLOCK" ${EXCLUDE:+-E "$EXCLUDE"} \
   "${CTEST_EXTRA[@]}") >"$BUILD_DIR/sanitize-wallclock.log" 2>&1 || wrc=$?
t3=$(date +%s)
if ((wrc != 0)); then
  echo "sanitize($MODE): wall-clock tests with failed assertions (not counted, see" \
       "$BUILD_DIR/sanitize-wallclock.log):" >&2
  grep -E '\*\*\*(Failed|Timeout)|Failure$|Expected|actual' "$BUILD_DIR/sanitize-wallclock.log" |
    head -20 >&2 || true
fi
grep -E 'tests passed' "$BUILD_DIR/sanitize-wallclock.log" |
  sed "s/^/sanitize($MODE): wall-clock: /" || true
# UBSan writes to stderr, not log_path (above): its findings in these tests count all the same.
if grep -q 'runtime error:' "$BUILD_DIR/sanitize-wallclock.log"; then
  echo "sanitize($MODE): UBSan finding in a wall-clock test:" >&2
  grep -A12 'runtime error:' "$BUILD_DIR/sanitize-wallclock.log" | head -40 >&2
  rc=1
fi

reports=("$LOGS"/*)
if [[ -e "${reports[0]}" ]]; then
  echo "sanitize($MODE): ${#reports[@]} sanitizer report file(s) in $LOGS:" >&2
  for f in "${reports[@]}"; do
    echo "==== $f" >&2
    head -c 20000 "$f" >&2
  done
  rc=1
fi
echo "sanitize($MODE): build $((t1 - t0)) s, tests $((t2 - t1)) s, wall-clock tests $((t3 - t2)) s," \
     "exit $rc"
exit "$rc"

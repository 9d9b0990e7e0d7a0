#!/usr/bin/env bash
# The installed tree works on its own (issue 16 item 6; docs/install.md): installs the build into
# a temporary prefix, moves the prefix elsewhere (nothing may depend on where it was installed),
# checks that no binary contains the source or build directory's path, and then, with the source
# and build trees hidden behind empty tmpfs mounts when a private mount namespace is available
# (root, or unprivileged user namespaces), runs from an unrelated working directory:
#   dockpilot plan / dockpilot run on an installed scene, dockpilot bench park on the installed
#   default scene set (found through the prefix, no --scenes), and dockpilotd with the installed
#   example configuration answering /api/v1/health and serving the installed HMI at /; and a
#   project of its own (tests/install/consumer) built with find_package(dockpilot).
# usage: install_test.sh BUILD_DIR SOURCE_DIR
set -euo pipefail
if [[ "${1:-}" == --run ]]; then
  P="$2"; WORK="$3"; HIDDEN="$4"
  cd "$WORK"
  for d in $HIDDEN; do
    if [[ -n "$(ls -A "$d" 2>/dev/null)" ]]; then echo "FAIL: $d still visible"; exit 1; fi
  done
  SCENES="$P/share/dockpilot/tests/data/scenarios/standard"
  "$P/bin/dockpilot" plan "$SCENES/docking_s1_p1_e01_c1.json" --out plan.json
  python3 -c 'import json,sys; p=json.load(open("plan.json")); sys.exit(0 if p["status"]=="solved" else 1)' \
    || { echo "FAIL: dockpilot plan did not solve"; exit 1; }
  "$P/bin/dockpilot" run "$SCENES/docking_s1_p1_e01_c1.json" --out run.json \
    || { echo "FAIL: dockpilot run did not meet its success criteria"; exit 1; }
  "$P/bin/dockpilot" bench park --cases docking_s1_p1_e01_c1 --runs 1 --json park.json >/dev/null \
    || { echo "FAIL: dockpilot bench park on the installed default scenes"; exit 1; }
  "$P/bin/dockpilot-trucksim" --help >/dev/null
  # find_package(dockpilot) from a project of its own, against the moved prefix.
  cmake -S "$WORK/../consumer" -B consumer-build -DCMAKE_PREFIX_PATH="$P" >/dev/null
  cmake --build consumer-build >/dev/null
  ./consumer-build/consumer
  PORT=$(python3 -c 'import socket; s=socket.socket(); s.bind(("127.0.0.1",0)); print(s.getsockname()[1])')
  "$P/bin/dockpilotd" --config "$P/share/dockpilot/config/dockpilotd.example.json" \
    --listen "127.0.0.1:$PORT" --db "$WORK/dockpilot.db" >daemon.log 2>&1 &
  DAEMON=$!
  rc=0
  python3 - "$PORT" <<'PY' || rc=1
import sys, time, urllib.request
base = f"http://127.0.0.1:{sys.argv[1]}"
deadline = time.monotonic() + 30
while True:
    try:
        with urllib.request.urlopen(base + "/api/v1/health", timeout=2) as r:
            assert r.status == 200, r.status
            break
    except OSError:
        if time.monotonic() > deadline:
            sys.exit("FAIL: no /api/v1/health answer")
        time.sleep(0.2)
with urllib.request.urlopen(base + "/", timeout=5) as r:
    page = r.read().decode()
    if r.status != 200 or "<script" not in page:
        sys.exit("FAIL: / does not serve the installed HMI")
print("install test: daemon healthy, HMI served")
PY
  kill "$DAEMON"; wait "$DAEMON" || true
  if ((rc)); then cat daemon.log; exit 1; fi
  echo "install test: passed"
  exit 0
fi

BUILD="$(cd "$1" && pwd)"; SRC="$(cd "$2" && pwd)"
TMP="$(mktemp -d /tmp/dockpilot-install-test.XXXXXX)"
trap 'rm -rf "$TMP"' EXIT
cmake --install "$BUILD" --prefix "$TMP/staged" --strip >/dev/null
mv "$TMP/staged" "$TMP/moved"
P="$TMP/moved"
for b in dockpilot dockpilotd dockpilot-trucksim; do
  for dir in "$SRC" "$BUILD"; do
    if grep -qF "$dir" "$P/bin/$b"; then echo "FAIL: $P/bin/$b contains $dir"; exit 1; fi
  done
done
mkdir "$TMP/work"
# Hide the source and build trees: the script itself is copied out of them first.
cp "${BASH_SOURCE[0]}" "$TMP/install_test.sh"
cp -r "$(dirname "${BASH_SOURCE[0]}")/consumer" "$TMP/consumer"
HIDE='set -e; for d in '"\"$BUILD\" \"$SRC\""'; do [ -d "$d" ] && mount -t tmpfs tmpfs "$d"; done; exec bash "$0" --run "$@"'
echo "install test: prefix moved to $P; no binary contains $SRC or $BUILD"
if unshare --mount true 2>/dev/null; then
  echo "install test: source and build trees hidden (private mount namespace)"
  unshare --mount --propagation private bash -c "$HIDE" "$TMP/install_test.sh" "$P" "$TMP/work" "$SRC $BUILD"
elif unshare --user --map-root-user --mount true 2>/dev/null; then
  echo "install test: source and build trees hidden (user + mount namespace)"
  unshare --user --map-root-user --mount bash -c "$HIDE" "$TMP/install_test.sh" "$P" "$TMP/work" "$SRC $BUILD"
else
  echo "install test: no private mount namespace here; the trees stay visible (the binaries were checked for their paths)"
  bash "$TMP/install_test.sh" --run "$P" "$TMP/work" ""
fi

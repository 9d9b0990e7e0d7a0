#!/usr/bin/env bash
# Installs every Debian package DockPilot needs to build, test and run. Idempotent: packages that
# are already installed are skipped, and apt-get is only called when something is missing.
set -euo pipefail

PACKAGES=(
  cmake ninja-build g++ ccache pkg-config clang-format
  libeigen3-dev nlohmann-json3-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  libspdlog-dev libsqlite3-dev libsqlitecpp-dev libvalijson-dev
  libboost-dev libboost-system-dev libboost-program-options-dev
  libompl-dev
  libexpat1-dev
  libssl-dev openssl  # HTTPS/WSS and hashed tokens (docs/daemon.md "Security"); the CLI for certs
  chromium fonts-liberation
  python3  # the scenario harness and the load benchmark (tools/harness, tools/bench)
  clang libclang-rt-14-dev  # the libFuzzer targets (tools/fuzz.sh, docs/fuzzing.md)
)
# The HMI's build tools come from npm; Debian's nodejs/npm only when no npm is installed yet (a
# newer Node from elsewhere is kept). Node 18 (Debian 12) is enough to build the HMI; the API lint
# (tools/api_check.sh, @redocly/cli 2) needs Node >= 20.19.
if ! command -v npm >/dev/null; then PACKAGES+=(nodejs npm); fi

missing=()
for p in "${PACKAGES[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if ((${#missing[@]})); then
  echo "bootstrap: installing ${missing[*]}"
  SUDO=""
  if [[ $(id -u) -ne 0 ]]; then SUDO="sudo"; fi
  export DEBIAN_FRONTEND=noninteractive
  $SUDO apt-get update -qq
  $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
else
  echo "bootstrap: all packages present"
fi

# npm packages of the HMI (web/package-lock.json; skipped when already installed).
"$(dirname "${BASH_SOURCE[0]}")/build_hmi.sh" --deps
